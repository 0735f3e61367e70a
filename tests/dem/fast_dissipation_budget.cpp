// The dissipation budget (dem/dissipation_budget.hpp) on hand-built states with closed
// forms: the Coulomb work by contact class, the energy released when a pair opens, the
// paper's sampled estimator of P for a sticking and a sliding contact; then on a shear
// cell: the budget changes no bit of the trajectory and its terms add up to the
// engine's totals. And the experimental rebuild that drops the tangential history.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dem/protocol.hpp"
#include "dem/shear_cell.hpp"
#include "same_state.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

using test_scenes::bare_scene;
using test_scenes::free_state;
using test_scenes::history;

SceneParameters budget_scene(double friction) {
  SceneParameters s = bare_scene();
  s.material.contact.friction = friction;
  s.output.dissipation_budget = true;
  return s;
}

// Disk 1 above disk 0 with overlap 0.1, both so heavy (ρ = 1e15) that the contact does
// not change their velocities; disk 0 moves to +x at u, so v_t = -u (t = (-1, 0)).
ShearCell heavy_pair(const SceneParameters& scene, double u, double x0 = 10.0) {
  CellState st = free_state({{x0, 5.0, 1.0}, {10.0, 6.9, 1.0}}, 1e15);
  st.particles.vx[0] = u;
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  return cell;
}

double overlap_of(const Particles& p) { return 2.0 - std::hypot(p.x[1] - p.x[0], p.y[1] - p.y[0]); }

// A sticking contact stores all of v_t dt in its spring: v_t - dΔx_t/dt = 0, so the
// estimator over any interval vanishes (to the turn of t as disk 0 moves), while f_t v_t
// does not. No Coulomb work is done.
TEST(DissipationBudget, SampledPowerOfAStickingContactVanishes) {
  const double u = 1e-3;
  ShearCell cell = heavy_pair(budget_scene(1e3), u);
  for (int s = 0; s < 10; ++s) cell.step();
  cell.step(Recording::statistics);  // the estimator's intervals start here
  for (int interval = 0; interval < 3; ++interval) {
    for (int s = 0; s < 9; ++s) cell.step();
    cell.step(Recording::statistics);
    const double h = history(cell.state().list, 0, 1);
    const double ft_vt = cell.scene().material.contact.tangential_stiffness * std::abs(h) * u;
    // |P_s| relative to f_t v_t: the direction t turns by u t / 1.9 = 1e-4 rad here.
    EXPECT_LT(std::abs(cell.state().budget.sampled_power), 1e-3 * ft_vt) << "interval " << interval;
  }
  EXPECT_EQ(cell.state().totals.frictional_dissipation, 0.0);
  EXPECT_EQ(cell.state().budget.friction_free_free, 0.0);
}

// A contact sliding at the Coulomb limit: Δx_t stays at μ kn Δx_n / kt, so P_s = f_t v_t =
// μ kn Δx_n u, and the Coulomb work per step is μ kn Δx_n u dt; all of it between free disks.
// Disk 0 starts 0.01625 to the left, so that it passes under disk 1 halfway through the
// measured steps, where the overlap is stationary (it changes by 4e-6 relative in them).
TEST(DissipationBudget, SlidingContactDissipatesMuFnU) {
  const double u = 1e-3, mu = 0.01;
  const SceneParameters scene = budget_scene(mu);
  const auto& law = scene.material.contact;
  const double dt = scene.integration.time_step;
  ShearCell cell = heavy_pair(scene, u, 10.0 - 325 * u * dt);
  // Sticks until kt u t = μ kn Δx_n: 200 steps.
  for (int s = 0; s < 299; ++s) cell.step();
  cell.step(Recording::statistics);  // the estimator's interval starts here
  const double before = cell.state().budget.friction_free_free;
  const int steps = 50;
  for (int s = 0; s < steps; ++s) cell.step(s + 1 == steps ? Recording::statistics : Recording::none);
  const double fn = law.normal_stiffness * overlap_of(cell.state().particles);
  // The overlap falls by 1e-6 relative over these steps as disk 0 moves.
  EXPECT_NEAR((cell.state().budget.friction_free_free - before) / (steps * mu * fn * u * dt), 1.0, 1e-4);
  EXPECT_NEAR(cell.state().budget.sampled_power / (mu * fn * u), 1.0, 1e-4);
  EXPECT_NEAR(cell.state().budget.elastic_normal,
              0.5 * law.normal_stiffness * std::pow(overlap_of(cell.state().particles), 2), 1e-15);
  const double h = history(cell.state().list, 0, 1);
  EXPECT_NEAR(cell.state().budget.elastic_tangential, 0.5 * law.tangential_stiffness * h * h, 1e-15);
  const DissipationBudget& b = cell.state().budget;
  EXPECT_EQ(b.friction_bottom_plate + b.friction_top_plate + b.released_on_opening, 0.0);
  EXPECT_NEAR(b.friction_free_free / cell.state().totals.frictional_dissipation, 1.0, 1e-13);
}

// The spring of a pair that opens holds ½ kt Δx_t² of its last step: the budget counts it
// as released, and friction plus release is the engine's frictional dissipation.
TEST(DissipationBudget, OpeningPairReleasesItsSpring) {
  const SceneParameters scene = budget_scene(1e3);
  CellState st = free_state({{10.0, 5.0, 1.0}, {10.0, 6.9, 1.0}}, 1e15);
  st.particles.vx[0] = 1e-3;
  st.particles.vy[1] = 0.05;  // opens after 0.1 / (0.05 dt) = 40 steps
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  double last = 0;
  for (int s = 0; s < 60; ++s) {
    const double h = history(cell.state().list, 0, 1);
    if (h != 0) last = h;
    cell.step();
  }
  ASSERT_NE(last, 0.0);
  EXPECT_EQ(history(cell.state().list, 0, 1), 0.0);
  const DissipationBudget& b = cell.state().budget;
  EXPECT_NEAR(b.released_on_opening / (0.5 * scene.material.contact.tangential_stiffness * last * last), 1.0, 1e-12);
  EXPECT_NEAR((b.friction_free_free + b.released_on_opening) / cell.state().totals.frictional_dissipation, 1.0, 1e-13);
}

// A free disk on a bottom-plate disk (overlap 0.1) and another under a top-plate disk
// (overlap 0.05), the plates driven at -u and +u, all disks too heavy to move otherwise:
// once both slide, each class gains μ kn Δx_n u dt per step of its own contact.
TEST(DissipationBudget, FrictionByContactClass) {
  const double mu = 1e-3, u = 1e-3;
  SceneParameters scene = budget_scene(mu);
  CellState st;
  Particles& p = st.particles;
  const double rho = 1e15;
  p.add(5.0, 2.9, 1.0, rho, DiskKind::free);
  p.add(20.0, 7.05, 1.0, rho, DiskKind::free);
  p.add(5.0, 1.0, 1.0, rho, DiskKind::bottom_plate);
  p.add(20.0, 9.0, 1.0, rho, DiskKind::top_plate);
  p.free_count = 2;
  p.bottom_count = 1;
  st.walls.bottom_y = 0;
  st.walls.top_y = 10;
  st.walls.top_mass = 1e15;
  ShearCell cell(scene, std::move(st));
  cell.set_drive_velocity(u);
  cell.compute_forces();
  for (int s = 0; s < 50; ++s) cell.step();  // sticks 20 and 10 steps, then slides
  const DissipationBudget& b = cell.state().budget;
  const double bottom = b.friction_bottom_plate, top = b.friction_top_plate;
  const int steps = 50;
  for (int s = 0; s < steps; ++s) cell.step();
  const double per_step = mu * scene.material.contact.normal_stiffness * u * scene.integration.time_step;
  // The plate disks move 2.5e-3 off centre: the overlaps change by 2e-5 relative.
  EXPECT_NEAR((b.friction_bottom_plate - bottom) / (steps * per_step * 0.1), 1.0, 1e-3);
  EXPECT_NEAR((b.friction_top_plate - top) / (steps * per_step * 0.05), 1.0, 1e-3);
  EXPECT_EQ(b.friction_free_free, 0.0);
  EXPECT_NEAR((b.friction_bottom_plate + b.friction_top_plate) / cell.state().totals.frictional_dissipation, 1.0,
              1e-13);
}

// On a sheared cell: with the budget on, every array of the state is the run's without
// it, bit for bit; the budget's terms add up to the engine's totals. The body terms are
// powers at the half-step velocity times dt, against the engine's half kicks: they agree
// to O(dt), measured 8e-6 relative on this cell.
TEST(DissipationBudget, ChangesNoBitAndAddsUp) {
  SceneParameters off = test_scenes::small_scene(0.05, true);
  SceneParameters on = off;
  on.output.dissipation_budget = true;
  Protocol a(off), b(on);
  while (!a.finished()) a.advance(5000);
  while (!b.finished()) b.advance(5000);
  test_scenes::expect_same_state(a.cell().state(), b.cell().state(), "budget on against off");
  const CellState& st = b.cell().state();
  const DissipationBudget& d = st.budget;
  const double friction = d.friction_free_free + d.friction_bottom_plate + d.friction_top_plate + d.released_on_opening;
  EXPECT_NEAR(friction / st.totals.frictional_dissipation, 1.0, 1e-12);
  EXPECT_GT(d.friction_bottom_plate, 0.0);
  EXPECT_GT(d.friction_top_plate, 0.0);
  const double viscous =
      d.viscous_normal + d.viscous_tangential + d.viscous_coupling + d.viscous_body_translation + d.viscous_body_spin;
  EXPECT_NEAR(viscous / st.totals.viscous_dissipation, 1.0, 1e-4);
  const Sample& last = b.series().back();
  EXPECT_LT(last.budget_elastic_normal + last.budget_elastic_tangential, last.elastic_energy);
  EXPECT_GT(last.budget_elastic_normal + last.budget_elastic_tangential, 0.5 * last.elastic_energy);
  EXPECT_EQ(last.budget_friction_free_free, d.friction_free_free);
}

// The experimental switch: a rebuild resets every history, where the default carries it.
TEST(DropHistoryOnRebuild, ResetsEveryPairAtARebuild) {
  for (const bool drop : {false, true}) {
    SceneParameters scene = budget_scene(1e3);
    scene.integration.drop_history_on_rebuild = drop;
    ShearCell cell = heavy_pair(scene, 1e-3);
    for (int s = 0; s < 10; ++s) cell.step();
    const double h = history(cell.state().list, 0, 1);
    ASSERT_NE(h, 0.0);
    NeighborList& list = cell.state().list;
    list.build(cell.state().particles, cell.cell());
    EXPECT_EQ(history(list, 0, 1), drop ? 0.0 : h) << "drop " << drop;
  }
}

}  // namespace
