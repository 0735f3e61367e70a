// Linear Cosserat shear layer against the closed form of docs/continuum.md
// (Eqs. (S1)-(S8)): convergence rates, plate forces, classical limits.
#include "continuum/closed_form_shear_layer.hpp"
#include "continuum/shear_layer.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

using namespace gouge::continuum;

namespace {
ShearLayerParameters elastic_layer(unsigned int cells_y, unsigned int degree) {
  ShearLayerParameters p;
  p.length = 0.5;
  p.height = 1.0;
  p.cells_x = 2;
  p.cells_y = cells_y;
  p.displacement_degree = p.rotation_degree = degree;
  p.elasticity = {1.0, 0.25, 0.5, 0.1};  // 1/k = 0.1 sqrt(1.5/1) = 0.122
  p.normal_pressure = 0.002;
  p.final_top_displacement = 0.01;
  p.load_steps = 1;
  p.relative_tolerance = 1e-12;
  return p;
}

bool root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

void convergence(unsigned int degree, double l2_rate, double h1_rate) {
  std::vector<ErrorNorms> e;
  std::vector<unsigned int> n = {4, 8, 16, 32, 64};
  if (root())
    std::printf("degree %u\n  cells_y  L2(u)       rate   H1(u)       rate   L2(w)       rate   H1(w)       rate\n",
                degree);
  for (unsigned int k = 0; k < n.size(); ++k) {
    const auto p = elastic_layer(n[k], degree);
    ShearLayer layer(p, MPI_COMM_WORLD);
    const auto s = layer.run(false);
    ASSERT_TRUE(s.completed) << s.message;
    const ClosedFormShearLayer exact(p.elasticity, p.height, p.final_top_displacement, p.normal_pressure, true);
    e.push_back(layer.errors(exact));
    auto rate = [&](double ErrorNorms::*f) { return k == 0 ? 0.0 : std::log2(e[k - 1].*f / e[k].*f); };
    if (root())
      std::printf("  %6u  %.3e  %5.2f  %.3e  %5.2f  %.3e  %5.2f  %.3e  %5.2f\n", n[k], e[k].l2_displacement,
                  rate(&ErrorNorms::l2_displacement), e[k].h1_displacement, rate(&ErrorNorms::h1_displacement),
                  e[k].l2_rotation, rate(&ErrorNorms::l2_rotation), e[k].h1_rotation, rate(&ErrorNorms::h1_rotation));
    // Plate forces: x reaction = tau L (uniform traction), y = -p0 L.
    const auto r = layer.history().back();
    EXPECT_NEAR(r.force_y, -p.normal_pressure * p.length, 1e-12);
    if (k + 1 == n.size()) {
      // reaction error converges like the energy error squared, O(h^(2p))
      EXPECT_NEAR(r.force_x / (exact.shear_stress() * p.length), 1.0, degree == 1 ? 2e-4 : 1e-6);
    }
  }
  // Asymptotic rates from the last two meshes: p+1 in L2, p in H1 (tolerance 0.15).
  const auto last = [&](double ErrorNorms::*f) { return std::log2(e[e.size() - 2].*f / e.back().*f); };
  EXPECT_NEAR(last(&ErrorNorms::l2_displacement), l2_rate, 0.15);
  EXPECT_NEAR(last(&ErrorNorms::h1_displacement), h1_rate, 0.15);
  EXPECT_NEAR(last(&ErrorNorms::l2_rotation), l2_rate, 0.15);
  EXPECT_NEAR(last(&ErrorNorms::h1_rotation), h1_rate, 0.15);
}
}  // namespace

TEST(ElasticShearLayer, QuadraticConvergenceRates) { convergence(2, 3.0, 2.0); }

TEST(ElasticShearLayer, LinearConvergenceRates) { convergence(1, 2.0, 1.0); }

TEST(ElasticShearLayer, VanishingCouplingModulusIsClassicalSimpleShear) {
  auto p = elastic_layer(16, 2);
  p.elasticity.coupling_modulus = 1e-9;
  ShearLayer layer(p, MPI_COMM_WORLD);
  ASSERT_TRUE(layer.run(false).completed);
  const auto prof = layer.profiles();
  const auto& ux = prof.get("displacement_x");
  const double tau = p.elasticity.shear_modulus * p.final_top_displacement / p.height;
  for (std::size_t j = 0; j < ux.size(); ++j)
    EXPECT_NEAR(ux[j], p.final_top_displacement * prof.y[j] / p.height, 1e-9 * p.final_top_displacement);
  EXPECT_NEAR(layer.history().back().force_x / (tau * p.length), 1.0, 1e-7);
}

TEST(ElasticShearLayer, FreeRotationIsClassicalSimpleShear) {
  // Free omega: omega = continuum rotation = -delta/(2H), no boundary layer;
  // the exact solution is linear, so Q2 reproduces it to round-off.
  auto p = elastic_layer(4, 2);
  p.rotation_fixed = false;
  ShearLayer layer(p, MPI_COMM_WORLD);
  ASSERT_TRUE(layer.run(false).completed);
  const ClosedFormShearLayer exact(p.elasticity, p.height, p.final_top_displacement, p.normal_pressure, false);
  const auto e = layer.errors(exact);
  EXPECT_LT(e.l2_displacement, 1e-12);
  EXPECT_LT(e.l2_rotation, 1e-12);
  const auto prof = layer.profiles();
  for (double c : prof.get("cosserat_rotation")) EXPECT_NEAR(c, 0.0, 1e-12);
  for (double s : prof.get("stress_xy"))
    EXPECT_NEAR(s, p.elasticity.shear_modulus * p.final_top_displacement / p.height, 1e-12);
}
