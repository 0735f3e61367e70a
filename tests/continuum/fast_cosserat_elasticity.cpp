// Linear Cosserat elasticity kernel against hand-derived components.
#include "continuum/cosserat_elasticity.hpp"
#include "io/input_error.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge::continuum;

namespace {
const CosseratElasticity material{2.0, 0.3, 0.7, 0.4};
}

TEST(CosseratElasticity, ModuliFromGAndNu) {
  // K = 2G(1+nu)/(3(1-2nu)), lambda = 2G nu/(1-2nu), B = 2 G l^2.
  EXPECT_NEAR(material.bulk_modulus(), 2 * 2.0 * 1.3 / (3 * 0.4), 1e-14);
  EXPECT_NEAR(material.lame_lambda(), 2 * 2.0 * 0.3 / 0.4, 1e-13);
  EXPECT_NEAR(material.bending_modulus(), 2 * 2.0 * 0.16, 1e-14);
}

TEST(CosseratElasticity, StressComponentsOfTheDocumentedLaw) {
  // sigma_ij = lambda eps_kk delta_ij + (G + Gc) eps_ij + (G - Gc) eps_ji, m_i = 2 G l^2 kappa_i
  const double grad_u[2][2] = {{0.01, -0.03}, {0.02, -0.005}};  // grad_u[i][j] = d_i u_j
  const double omega = 0.004, grad_omega[2] = {0.2, -0.1};
  const auto E = generalised_strain(grad_u, omega, grad_omega, material.internal_length);
  const auto S = material.stress(E);
  const double G = 2.0, Gc = 0.7, lam = material.lame_lambda(), l = 0.4;
  const double e12 = -0.03 - omega, e21 = 0.02 + omega, ev = 0.01 - 0.005;
  EXPECT_NEAR(S[xx], lam * ev + 2 * G * 0.01, 1e-14);
  EXPECT_NEAR(S[yy], lam * ev + 2 * G * -0.005, 1e-14);
  EXPECT_NEAR(S[zz], lam * ev, 1e-14);
  EXPECT_NEAR(S[xy], (G + Gc) * e12 + (G - Gc) * e21, 1e-14);
  EXPECT_NEAR(S[yx], (G + Gc) * e21 + (G - Gc) * e12, 1e-14);
  EXPECT_NEAR(S[mx] * l, 2 * G * l * l * 0.2, 1e-14);
  EXPECT_NEAR(S[my] * l, 2 * G * l * l * -0.1, 1e-14);
}

TEST(CosseratElasticity, ProjectorsAreOrthogonalAndComplete) {
  const GeneralisedMatrix P[4] = {projector_volumetric(), projector_deviatoric(), projector_skew(), projector_couple()};
  for (unsigned int a = 0; a < 4; ++a)
    for (unsigned int b = 0; b < 4; ++b) {
      const auto AB = multiply(P[a], P[b]);
      for (unsigned int i = 0; i < n_generalised; ++i)
        for (unsigned int j = 0; j < n_generalised; ++j) EXPECT_NEAR(AB[i][j], a == b ? P[a][i][j] : 0.0, 1e-15);
    }
  for (unsigned int i = 0; i < n_generalised; ++i)
    for (unsigned int j = 0; j < n_generalised; ++j)
      EXPECT_NEAR(P[0][i][j] + P[1][i][j] + P[2][i][j] + P[3][i][j], i == j ? 1.0 : 0.0, 1e-15);
}

TEST(CosseratElasticity, RigidRotationIsStressFree) {
  // u = theta z x r: d_x u_y = theta, d_y u_x = -theta, omega = theta.
  const double theta = 0.01, grad_u[2][2] = {{0.0, theta}, {-theta, 0.0}}, grad_omega[2] = {0.0, 0.0};
  const auto S = material.stress(generalised_strain(grad_u, theta, grad_omega, 1.0));
  for (double s : S) EXPECT_NEAR(s, 0.0, 1e-16);
}

TEST(CosseratElasticity, ValidationNamesParameterValueAndRange) {
  CosseratElasticity e = material;
  e.poisson_ratio = 0.5;
  try {
    validate(e);
    FAIL() << "nu = 0.5 accepted";
  } catch (const gouge::io::InputError& x) {
    EXPECT_NE(std::string(x.what()).find("Poisson ratio"), std::string::npos);
    EXPECT_NE(std::string(x.what()).find("(-1, 0.4999]"), std::string::npos);
  }
  e = material;
  e.shear_modulus = 0.0;
  EXPECT_THROW(validate(e), gouge::io::InputError);
  e = material;
  e.coupling_modulus = -1.0;
  EXPECT_THROW(validate(e), gouge::io::InputError);
  e = material;
  e.internal_length = 0.0;
  EXPECT_THROW(validate(e), gouge::io::InputError);
  EXPECT_NO_THROW(validate(material));
}
