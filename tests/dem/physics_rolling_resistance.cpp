// Verification of the rolling-resistance law (dem/rolling_resistance_law.hpp): a disk
// rolling on a flat plate stops in the closed-form distance, the energy audit closes with
// rolling resistance on, and μ_r = 0 is the paper's law in the engine.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <span>

#include "dem/critical_state.hpp"
#include "dem/protocol.hpp"
#include "dem/rolling_resistance_law.hpp"
#include "same_state.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;
using test_scenes::small_scene;

// A disk (R = 1, ρ = 1) rolls without slip on a flat, fixed plate (a disk of radius 10⁶)
// under a constant normal load F_n = kn δ (the overlap held fixed), with the law in the
// engine's velocity-Verlet loop (opening half kick, drift, forces from the half-step
// velocities, closing half kick). Once the rolling spring is at its limit the moment on
// the disk is M = μ_r R_r F_n against its rolling; with f = m a, I α = -R f_t + M and no
// slip a = -α R:
//     (m + I/R²) a = -M / R,   so it stops after   d = v0² (m + I/R²) R / (2 M).
// The tolerance, 0.5 %, covers what the closed form leaves out: the rolling the spring
// takes to reach its limit (R θ_y = R M / k_r, 4e-4 of d here), the compliance of the
// tangential spring (f_t / kt, 3e-4 of d) and the step (v0 dt / d, 2e-3).
TEST(RollingResistance, ADiskRollingOnAPlateStopsInTheClosedFormDistance) {
  ContactParameters contact;
  contact.normal_stiffness = 1.0;
  contact.tangential_stiffness = 10.0;
  contact.normal_damping = 0;
  contact.tangential_damping = 0;
  contact.friction = 0.5;
  const RollingResistanceParameters rolling{0.1, 100.0, 0.3};
  const RollingResistanceLaw law(contact, rolling);

  const double radius = 1, mass = disk_mass(1.0, radius), inertia = disk_inertia(mass, radius);
  const double plate_radius = 1e6, overlap = 0.01, dt = 0.05, v0 = 0.01;
  ContactPair c;
  c.overlap = overlap;
  c.radius_i = radius;
  c.radius_j = plate_radius;
  c.mass_i = mass;
  c.mass_j = 1e30;  // fixed
  c.effective_mass = mass;
  // n from the disk (i) down to the plate (j): n = (0, -1), t = z × n = (1, 0).
  double x = 0, v = v0, spin = -v0 / radius;  // rolling to +x without slip: v_t = ω R + v = 0
  double fx = 0, torque = 0;
  std::array<double, 2> history{0, 0};
  double stopped_at = -1;
  for (int step = 0; step < 200000 && stopped_at < 0; ++step) {
    v += 0.5 * dt * fx / mass;
    spin += 0.5 * dt * torque / inertia;
    x += v * dt;
    c.spin_i = spin;
    c.tangential_velocity = spin * radius + v;
    const ContactResponse f = law.evaluate(c, dt, std::span<double, 2>(history));
    fx = -f.tangential;                          // -(f_n n + f_t t)·x
    torque = -radius * f.tangential + f.moment;  // τ_i = -R_i f_t + M
    v += 0.5 * dt * fx / mass;
    spin += 0.5 * dt * torque / inertia;
    if (v <= 0) stopped_at = x;
  }
  const double rr = radius * plate_radius / (radius + plate_radius);
  const double moment = rolling.friction * rr * contact.normal_stiffness * overlap;
  const double expected = v0 * v0 * (mass + inertia / (radius * radius)) * radius / (2 * moment);
  std::printf("stopped after %.6f, closed form %.6f (relative %.2e)\n", stopped_at, expected,
              stopped_at / expected - 1);
  ASSERT_GT(stopped_at, 0);
  EXPECT_NEAR(stopped_at, expected, 5e-3 * expected);
}

Protocol prepared_for_shear(const SceneParameters& scene) {
  Protocol run(scene);
  while (run.stage() != Stage::shear) run.advance(1);
  return run;
}

// Plate work = frictional + rolling + viscous dissipation + Δ(elastic + kinetic), over the
// shear stage of the small scene with μ_r = 0.2: |residual| < 2e-3 of the plate work
// (measured -1.7e-4; the paper's law gives 6e-5 here, EnergyAudit.*). The rolling
// dissipation must be well above the bound (measured 35 % of the plate work), so that an
// audit that dropped it, or the rolling spring's energy, would fail.
TEST(RollingResistance, EnergyAuditClosesWithRollingResistance) {
  SceneParameters scene = small_scene(0.1, true);
  scene.material.rolling.friction = 0.2;
  Protocol run = prepared_for_shear(scene);
  while (!run.finished()) run.advance(100000);
  const CriticalState cs = critical_state(run.series(), scene.loading.shear_velocity);
  // The audit's window: from the first sample of the shear stage (critical_state.cpp).
  std::size_t first = 0;
  while (run.series()[first].stage < static_cast<double>(Stage::shear)) ++first;
  const double rolling_share = run.series().back().rolling_dissipation - run.series()[first].rolling_dissipation;
  std::printf("energy residual %.3e of plate work %.4e; rolling dissipation %.3e of it\n", cs.energy_residual,
              cs.plate_work, rolling_share / cs.plate_work);
  ASSERT_GT(cs.plate_work, 0);
  EXPECT_LT(std::abs(cs.energy_residual), 2e-3);
  EXPECT_GT(rolling_share / cs.plate_work, 0.05);
}

// With 'Rolling friction' = 0 the engine runs the paper's law with one value of history,
// whatever the other rolling parameters say: bit for bit the state of the default scene.
// And the rolling law at a vanishing μ_r differs from it only by its vanishing moments.
TEST(RollingResistance, ZeroRollingFrictionIsThePapersLawInTheEngine) {
  const SceneParameters plain = small_scene(0.05, true);
  const Protocol prepared = prepared_for_shear(plain);
  const std::int64_t steps = 3000;
  SceneParameters other = plain;
  other.material.rolling.stiffness_factor = 5;
  other.material.rolling.damping_ratio = 0.9;
  ShearCell a(plain, prepared.cell().state()), b(other, prepared.cell().state());
  a.advance(steps, Recording::statistics);
  b.advance(steps, Recording::statistics);
  EXPECT_EQ(a.state().list.history_size, 1u);
  test_scenes::expect_same_state(a.state(), b.state(), "mu_r = 0 with other rolling parameters");

  SceneParameters tiny = plain;
  tiny.material.rolling.friction = 1e-300;
  CellState start = prepared.cell().state();
  // The same pairs with the history widened to the rolling law's {Δx_t, θ_r = 0}.
  std::vector<double> widened;
  for (double h : start.list.history) {
    widened.push_back(h);
    widened.push_back(0.0);
  }
  start.list.history = widened;
  start.list.history_size = 2;
  ShearCell t(tiny, start);
  t.advance(steps, Recording::statistics);
  const Particles& p = a.state().particles;
  const Particles& q = t.state().particles;
  double worst = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    worst = std::max({worst, std::abs(p.x[i] - q.x[i]), std::abs(p.y[i] - q.y[i])});
  EXPECT_LT(worst, 1e-9);
  EXPECT_NEAR(t.state().totals.frictional_dissipation, a.state().totals.frictional_dissipation,
              1e-9 * a.state().totals.frictional_dissipation);
}

// A state kept with one law's history cannot go on with another law.
TEST(RollingResistance, AStateWithAnotherLawsHistoryIsRefused) {
  const SceneParameters plain = small_scene(0.05, true);
  const Protocol prepared = prepared_for_shear(plain);
  SceneParameters rolling = plain;
  rolling.material.rolling.friction = 0.1;
  try {
    ShearCell cell(rolling, prepared.cell().state());
    FAIL() << "a history of 1 value per pair was taken by a law that keeps 2";
  } catch (const ParameterError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("1 value(s) per pair"), std::string::npos) << what;
    EXPECT_NE(what.find("keeps 2"), std::string::npos) << what;
  }
}

}  // namespace
