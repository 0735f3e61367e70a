// The one-dimensional column (continuum/cosserat_column.hpp) against the 2D deal.II
// model on the same layer: the column is the exact reduction of the x-periodic layer,
// so with the same element, mesh in y and load steps it must give the same solution up
// to round-off and the Newton tolerance. The calibration asks for 1e-6 relative in the
// elastic case and 1e-3 in the softening elastoplastic band of
// examples/shear_layer_fe_small.prm; measured 3e-13 and 2e-10, asserted 1e-10 and 1e-7.
#include "continuum/cosserat_column.hpp"
#include "continuum/void_ratio_profile.hpp"
#include "continuum/shear_layer.hpp"
#include "example_scene.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

using namespace gouge::continuum;

namespace {
ColumnSettings column_of(const ShearLayerParameters& p) {
  ColumnSettings c;
  c.height = p.height;
  c.cells = p.cells_y * (1u << p.refinements);
  c.displacement_degree = p.displacement_degree;
  c.rotation_degree = p.rotation_degree;
  c.normal_pressure = p.normal_pressure;
  c.rotation_fixed = p.rotation_fixed;
  c.strength = [p](double y) { return p.imperfection_strength(y); };
  c.initial_void_ratio = [p](double y) { return p.initial_void_ratio(y); };
  c.max_newton_iterations = p.max_newton_iterations;
  c.relative_tolerance = p.relative_tolerance;
  c.absolute_tolerance = p.absolute_tolerance;
  return c;
}

// max |a - b| / max |b| over the profile.
double relative_difference(const std::vector<double>& a, const std::vector<double>& b) {
  double d = 0, m = 0;
  for (std::size_t i = 0; i < b.size(); ++i) {
    d = std::max(d, std::abs(a[i] - b[i]));
    m = std::max(m, std::abs(b[i]));
  }
  return m > 0 ? d / m : d;
}

// Runs the column through the 2D run's converged top displacements (the same steps,
// cuts included) and compares every step's plate forces and the last profiles.
void expect_column_equals_layer(const ShearLayerParameters& p, double tolerance) {
  ShearLayer layer(p, MPI_COMM_WORLD);
  const RunSummary s = layer.run(RunOptions{});
  ASSERT_TRUE(s.completed) << s.message;
  CosseratColumn column(p.material(), column_of(p));
  unsigned int its = 0;
  if (p.material().is_plastic()) {
    ASSERT_TRUE(column.solve_step(0.0, Response::elastic, its));
  }
  const auto& history = layer.history();
  for (const LoadStepRecord& r : history) {
    ASSERT_TRUE(column.solve_step(r.top_displacement, Response::elastoplastic, its)) << "step " << r.step;
    const double scale = std::max(std::abs(r.force_x), 1e-3 * std::abs(r.force_y));
    EXPECT_NEAR(column.force_x() * p.length, r.force_x, tolerance * scale) << "step " << r.step;
    EXPECT_NEAR(column.force_y() * p.length, r.force_y, tolerance * std::abs(r.force_y)) << "step " << r.step;
  }
  const Profiles a = column.profiles(), b = layer.profiles();
  ASSERT_EQ(a.y.size(), b.y.size());
  for (std::size_t k = 0; k < a.y.size(); ++k) ASSERT_NEAR(a.y[k], b.y[k], 1e-12 * p.height);
  double largest = 0;
  for (const Profile f : {Profile::displacement_x, Profile::displacement_y, Profile::rotation, Profile::shear_strain,
                          Profile::stress_xy, Profile::stress_yy, Profile::couple_stress, Profile::plastic_strain}) {
    EXPECT_LE(relative_difference(a[f], b[f]), tolerance) << profile_table[profile_index(f)].name;
    largest = std::max(largest, relative_difference(a[f], b[f]));
  }
  std::printf("column against the 2D model: largest relative difference of a profile %.2e over %zu steps\n", largest,
              history.size());
}
}  // namespace

TEST(CosseratColumn, EqualsTheTwoDimensionalModelElastically) {
  ShearLayerParameters p;
  p.cells_x = 2;
  p.cells_y = 16;
  p.load_steps = 2;
  p.final_top_displacement = 0.01;
  p.plasticity_enabled = false;
  expect_column_equals_layer(p, 1e-10);  // measured 3e-13
}

TEST(CosseratColumn, EqualsTheTwoDimensionalModelThroughASofteningBand) {
  ShearLayerParameters p = example_parameters("shear_layer_fe_small.prm");
  p.cells_x = 2;                        // the fields do not depend on x: two cells hold them
  expect_column_equals_layer(p, 1e-7);  // measured 2e-10 (the Newton tolerance is 1e-9)
}

namespace {
// A layer of the critical-state law (docs/continuum.md, section 4b): 20 high, no
// imperfection, sheared to strain 0.5 in 30 steps.
ShearLayerParameters critical_state_layer(double initial_void_ratio) {
  ShearLayerParameters p;
  p.length = 10;
  p.height = 20;
  p.cells_x = 2;
  p.cells_y = 8;
  p.elasticity = {0.05, 0.25, 0.05, 1.0};
  p.plasticity_enabled = true;
  p.plasticity.friction_coefficient = std::sin(20 * M_PI / 180);
  p.plasticity.critical_state.enabled = true;
  p.plasticity.critical_state.critical_void_ratio = 0.25;
  p.plasticity.critical_state.initial_void_ratio = initial_void_ratio;
  p.plasticity.critical_state.dilatancy_rate = 2.0;
  p.plasticity.critical_state.strength_rate = 2.0;
  p.final_top_displacement = 0.5 * p.height;
  p.load_steps = 30;
  p.vtu_interval = 0;
  p.write_hdf5 = false;
  return p;
}
}  // namespace

TEST(CosseratColumn, EqualsTheTwoDimensionalModelWithTheCriticalStateLaw) {
  const ShearLayerParameters p = critical_state_layer(0.20);  // dense: dilates through a peak
  expect_column_equals_layer(p, 1e-7);
  ShearLayer layer(p, MPI_COMM_WORLD);
  ASSERT_TRUE(layer.run(RunOptions{}).completed);
  const Profiles f = layer.profiles();
  const auto& e = f[Profile::void_ratio];
  EXPECT_GT(*std::max_element(e.begin(), e.end()), 0.20 + 0.01);  // the state moved toward e_c ...
  EXPECT_LE(*std::max_element(e.begin(), e.end()), 0.25);         // ... and not past it
}

// A dense layer whose packing is not uniform (the DEM's relaxed packing as calibrate
// writes it): the column with the same profile equals the 2D model, and the band forms
// at the loosest level, where the state strength μ (1 − k_μ (e − e_c)) is lowest. The
// loosest point sits at y/H = 0.7, away from the centre where the plates' fixed rotation
// puts the band of a uniform layer (docs/coupling.md, "Transfer test").
TEST(CosseratColumn, EqualsTheTwoDimensionalModelWithAnInitialVoidRatioProfileAndBandsAtItsLoosest) {
  ShearLayerParameters p = critical_state_layer(0.20);
  p.initial_void_ratio_profile = {{0.0, 0.19}, {0.5, 0.19}, {0.7, 0.23}, {0.9, 0.19}, {1.0, 0.19}};
  p.validate();
  expect_column_equals_layer(p, 1e-7);
  CosseratColumn column(p.material(), column_of(p));
  unsigned int its = 0;
  ASSERT_TRUE(column.solve_step(0.0, Response::elastic, its));
  for (unsigned int k = 1; k <= p.load_steps; ++k)
    ASSERT_TRUE(column.solve_step(k * p.final_top_displacement / p.load_steps, Response::elastoplastic, its)) << k;
  const Profiles f = column.profiles();
  const auto& gp = f[Profile::plastic_strain];
  const std::size_t most = std::max_element(gp.begin(), gp.end()) - gp.begin();
  EXPECT_NEAR(f.y[most] / p.height, 0.7, 0.1) << "the band's centre";
  // Without the profile the same layer's band is at the centre (the plates' symmetry).
  ShearLayerParameters uniform = p;
  uniform.initial_void_ratio_profile.clear();
  uniform.plasticity.critical_state.initial_void_ratio = mean_void_ratio(p.initial_void_ratio_profile);
  CosseratColumn plain(uniform.material(), column_of(uniform));
  ASSERT_TRUE(plain.solve_step(0.0, Response::elastic, its));
  for (unsigned int k = 1; k <= uniform.load_steps; ++k)
    ASSERT_TRUE(
        plain.solve_step(k * uniform.final_top_displacement / uniform.load_steps, Response::elastoplastic, its));
  const Profiles g = plain.profiles();
  const auto& gp0 = g[Profile::plastic_strain];
  const std::size_t centre = std::max_element(gp0.begin(), gp0.end()) - gp0.begin();
  EXPECT_NEAR(g.y[centre] / p.height, 0.5, 0.1);
}

// The zero-stiffness mode: a perfectly plastic layer without dilatancy (the constant law
// at psi = 0), and a loose one of the critical-state law, whose compaction unloads the
// confined sigma_xx and sigma_zz and softens it. The column refuses the first plastic
// step: its tangent is singular (pivots ~1e-84 of the largest). The 2D model is its exact
// reduction, so its Jacobian has the same null mode in the x-uniform fields, but its
// direct solver (MUMPS) does not report it: the run completes, and the solution it
// returns is one of many, the same on every run (an imperfection of 1e-6 moves it by
// about 1e-6, as in the dense, unique layer). This test records that gap (docs/continuum.md,
// section 4b): when the 2D model learns to detect the mode, its expectation flips.
TEST(CosseratColumn, TheTwoDimensionalModelDoesNotDetectTheColumnsZeroStiffnessMode) {
  const auto plastic_strain = [](ShearLayerParameters p, double imperfection, RunSummary& s) {
    p.imperfection_amplitude = imperfection;
    p.imperfection_position = 0.3;
    p.imperfection_width = 0.1;
    ShearLayer layer(p, MPI_COMM_WORLD);
    s = layer.run(RunOptions{});
    const Profiles f = layer.profiles();
    return f[Profile::plastic_strain];
  };
  ShearLayerParameters no_dilatancy = critical_state_layer(0.25);
  no_dilatancy.plasticity.critical_state.enabled = false;
  struct Case {
    const char* name;
    ShearLayerParameters p;
    bool unique;
  };
  for (const Case& c :
       {Case{"dense, critical state", critical_state_layer(0.20), true}, Case{"psi = 0", no_dilatancy, false},
        Case{"loose, critical state", critical_state_layer(0.30), false}}) {
    CosseratColumn column(c.p.material(), column_of(c.p));
    unsigned int its = 0, failed_at = 0;
    ASSERT_TRUE(column.solve_step(0.0, Response::elastic, its));
    for (unsigned int k = 1; k <= c.p.load_steps && !failed_at; ++k)
      if (!column.solve_step(c.p.final_top_displacement * k / c.p.load_steps, Response::elastoplastic, its))
        failed_at = k;
    RunSummary perturbed, plain;
    const double moved = relative_difference(plastic_strain(c.p, 1e-6, perturbed), plastic_strain(c.p, 0.0, plain));
    std::printf(
        "%s: the column %s; the 2D model completes (%u cuts), its plastic strain moved by %.1e by an "
        "imperfection of 1e-6\n",
        c.name, failed_at ? ("refuses step " + std::to_string(failed_at)).c_str() : "follows it", plain.total_cuts,
        moved);
    EXPECT_EQ(failed_at == 0, c.unique);
    if (!c.unique) {
      EXPECT_EQ(column.last_failure(), StepFailure::singular_tangent);
    }
    EXPECT_TRUE(plain.completed && perturbed.completed) << plain.message << perturbed.message;
    EXPECT_LT(moved, 1e-4);
  }
}
