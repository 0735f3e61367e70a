// The closed-form shear layer satisfies its differential equations and
// boundary conditions (checked by finite differences, independent of the
// derivation's algebra).
#include "continuum/closed_form_shear_layer.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge::continuum;

namespace {
const CosseratElasticity material{1.0, 0.25, 0.5, 0.1};
const double H = 1.0, delta = 0.01, p0 = 0.002;
}  // namespace

TEST(ClosedFormShearLayer, SatisfiesEquilibriumAndBoundaryConditions) {
  const ClosedFormShearLayer s(material, H, delta, p0, true);
  const double G = material.shear_modulus, Gc = material.coupling_modulus, B = material.bending_modulus();
  EXPECT_NEAR(s.displacement_x(0.0), 0.0, 1e-16);
  EXPECT_NEAR(s.displacement_x(H), delta, 1e-15);
  EXPECT_NEAR(s.rotation(0.0), 0.0, 1e-16);
  EXPECT_NEAR(s.rotation(H), 0.0, 1e-16);
  const double h = 1e-4;
  for (double y = 0.05; y < 0.96; y += 0.05) {
    const double du = (s.displacement_x(y + h) - s.displacement_x(y - h)) / (2 * h);
    const double dw = (s.rotation(y + h) - s.rotation(y - h)) / (2 * h);
    const double d2w = (s.rotation(y + h) - 2 * s.rotation(y) + s.rotation(y - h)) / (h * h);
    EXPECT_NEAR(du, s.displacement_x_derivative(y), 1e-9);
    EXPECT_NEAR(dw, s.rotation_derivative(y), 1e-8);
    // sigma_yx = (G + Gc) u' + 2 Gc omega is uniform and equals tau (Eq. (S2)).
    EXPECT_NEAR((G + Gc) * du + 2 * Gc * s.rotation(y), s.shear_stress(), 1e-9);
    // moment balance B omega'' + sigma_xy - sigma_yx = 0 with
    // sigma_xy - sigma_yx = -2 Gc u' - 4 Gc omega (Eq. (S4)).
    EXPECT_NEAR(B * d2w - 2 * Gc * du - 4 * Gc * s.rotation(y), 0.0, 1e-7);
  }
  EXPECT_NEAR(s.displacement_y(H), -p0 * H / (material.lame_lambda() + 2 * G), 1e-16);
}

TEST(ClosedFormShearLayer, InteriorRotationFollowsContinuumRotation) {
  // Far from the plates (kH >> 1) omega -> -u'/2, the continuum rotation.
  const CosseratElasticity thin{1.0, 0.25, 0.5, 0.01};
  const ClosedFormShearLayer s(thin, H, delta, p0, true);
  EXPECT_NEAR(s.rotation(0.5), -0.5 * s.displacement_x_derivative(0.5), 1e-12);
  EXPECT_GT(s.decay_rate() * H, 50.0);
}

TEST(ClosedFormShearLayer, ClassicalLimits) {
  // G_c -> 0 and free omega: simple shear u_x = delta y / H, tau = G delta / H.
  CosseratElasticity weak = material;
  weak.coupling_modulus = 1e-10;
  const ClosedFormShearLayer a(weak, H, delta, p0, true);
  EXPECT_NEAR(a.shear_stress(), delta * weak.shear_modulus / H, 1e-9 * delta);  // O(G_c/G)
  const ClosedFormShearLayer b(material, H, delta, p0, false);
  EXPECT_NEAR(b.displacement_x(0.3), 0.3 * delta, 1e-16);
  EXPECT_NEAR(b.rotation(0.3), -0.5 * delta / H, 1e-16);
  // The Cosserat layer with fixed omega is stiffer than the classical one.
  const ClosedFormShearLayer c(material, H, delta, p0, true);
  EXPECT_GT(c.shear_stress(), b.shear_stress());
}
