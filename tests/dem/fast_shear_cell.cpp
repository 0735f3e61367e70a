// Unit tests of the engine's contact loop and integrator on hand-built states
// (dem/shear_cell.cpp): the tangential spring with history (stick, slip, reset), the
// torque signs, the periodic seam, non-rotating disks, the wrap of x into [0, L).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "dem/contact_law.hpp"
#include "dem/shear_cell.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

using test_scenes::bare_scene;
using test_scenes::free_state;
using test_scenes::history;

// --- Tangential spring in the engine -------------------------------------------------
// Disk 1 sits above disk 0 with overlap 0.1; both are so heavy (ρ = 1e15) that the
// contact forces do not change their velocities: disk 0 slides to +x at u. A shadow
// computation from the closed forms (n, t from the positions, v_t = (v_0 - v_1)·t,
// predictor, Coulomb correction) gives the history and the force at every step.
struct SlideResult {
  int steps_sticking = 0, steps_sliding = 0;
};

SlideResult check_sliding_pair(double friction, int steps) {
  SceneParameters scene = bare_scene();
  scene.material.contact.friction = friction;
  const double rho = 1e15;
  CellState st = free_state({{10.0, 5.0, 1.0}, {10.0, 6.9, 1.0}}, rho);
  const double u = 1e-3;
  st.particles.vx[0] = u;
  ShearCell cell(scene, std::move(st));
  const auto& law = scene.material.contact;
  const double dt = scene.integration.time_step;
  double shadow = 0;
  SlideResult r;
  cell.compute_forces();  // evaluates the contact once at t = 0 (velocities given)
  {
    const double vt = u * -1.0;  // n = (0, 1), t = (-1, 0)
    shadow = vt * dt;
  }
  for (int s = 0; s < steps; ++s) {
    cell.step();
    const Particles& p = cell.state().particles;
    const double dx = p.x[1] - p.x[0], dy = p.y[1] - p.y[0];
    const double rr = std::sqrt(dx * dx + dy * dy);
    const double nx = dx / rr, ny = dy / rr, tx = -ny, ty = nx;
    const double overlap = 2.0 - rr;
    const double vt = (p.vx[0] - p.vx[1]) * tx + (p.vy[0] - p.vy[1]) * ty + p.spin[0] + p.spin[1];
    const double predicted = shadow + vt * dt;
    const double limit = friction * law.normal_stiffness * overlap / law.tangential_stiffness;
    shadow = std::copysign(std::min(limit, std::abs(predicted)), predicted);
    const bool sliding = std::abs(predicted) > limit;
    sliding ? ++r.steps_sliding : ++r.steps_sticking;
    const double h = history(cell.state().list, 0, 1);
    EXPECT_NEAR(h, shadow, 1e-13) << "step " << s;
    if (sliding) {
      EXPECT_NEAR(std::abs(h), limit, 1e-13) << "step " << s;
    }
    const double fn = law.normal_stiffness * overlap, ft = law.tangential_stiffness * shadow;
    EXPECT_NEAR(p.fx[0], -(fn * nx + ft * tx), 1e-13) << "step " << s;
    EXPECT_NEAR(p.fy[0], -(fn * ny + ft * ty), 1e-13) << "step " << s;
    EXPECT_NEAR(p.fx[1], fn * nx + ft * tx, 1e-13);
    EXPECT_NEAR(p.torque[0], -1.0 * ft, 1e-13);
    EXPECT_NEAR(p.torque[1], -1.0 * ft, 1e-13);
  }
  return r;
}

TEST(TangentialSpring, SticksBelowTheCoulombLimit) {
  // μ = 0.5: limit 0.5 ≫ 100 steps × u dt = 5e-3.
  const SlideResult r = check_sliding_pair(0.5, 100);
  EXPECT_EQ(r.steps_sliding, 0);
  EXPECT_EQ(r.steps_sticking, 100);
}

TEST(TangentialSpring, SlipsAtTheCoulombLimit) {
  // μ = 0.005: limit ≈ 5e-3 is reached after about 100 steps of u dt = 5e-5.
  const SlideResult r = check_sliding_pair(0.005, 300);
  EXPECT_GT(r.steps_sliding, 150);
  EXPECT_GT(r.steps_sticking, 50);
}

TEST(TangentialSpring, SpinEntersTheTangentialVelocity) {
  // v_t = ω_0 R_0 + ω_1 R_1 with no translation: heavy disks, fixed spins.
  SceneParameters scene = bare_scene();
  CellState st = free_state({{10.0, 5.0, 1.0}, {10.0, 6.4, 0.5}}, 1e15);  // overlap 0.1
  st.particles.spin[0] = 2e-3;
  st.particles.spin[1] = -1e-3;
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  const double dt = scene.integration.time_step;
  const double vt = 2e-3 * 1.0 + (-1e-3) * 0.5;
  EXPECT_NEAR(history(cell.state().list, 0, 1), vt * dt, 1e-16);
  cell.step();
  EXPECT_NEAR(history(cell.state().list, 0, 1), 2 * vt * dt, 1e-15);
}

TEST(TangentialSpring, HistoryResetsWhenTheContactOpens) {
  SceneParameters scene = bare_scene();
  CellState st = free_state({{10.0, 5.0, 1.0}, {10.0, 6.9, 1.0}}, 1e15);
  st.particles.vx[0] = 1e-3;
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  for (int s = 0; s < 50; ++s) cell.step();
  const double h = history(cell.state().list, 0, 1);
  ASSERT_LT(h, -1e-3);  // t = (-1, 0): sliding to +x gives Δx_t < 0
  const double heat_before = cell.state().totals.frictional_dissipation;
  // Separate the disks (still within the list's reach 2 + skin).
  cell.state().particles.vx[0] = 0;
  cell.state().particles.y[1] += 0.15;
  cell.step();
  EXPECT_EQ(history(cell.state().list, 0, 1), 0.0);
  EXPECT_EQ(cell.state().particles.fx[0], 0.0);
  // The spring's stored energy ½ kt Δx_t² is released as heat.
  EXPECT_NEAR(cell.state().totals.frictional_dissipation - heat_before,
              0.5 * scene.material.contact.tangential_stiffness * h * h, 1e-18);
  // Touching again starts from Δx_t = 0.
  cell.state().particles.y[1] -= 0.15;
  cell.state().particles.vx[0] = 1e-3;
  cell.step();
  // (n has turned by about 1e-3 rad while disk 0 slid: v_t = -u n_y to 1e-6.)
  EXPECT_NEAR(history(cell.state().list, 0, 1), -1e-3 * scene.integration.time_step, 1e-10);
}

TEST(TangentialSpring, TorqueSignsForDiskAboveMovingLeftRelative) {
  // Disk j above disk i, i moving to +x relative to j. n = (0,1), t = z×n = (-1,0),
  // v_t = (v_i - v_j)·t = -u < 0, so Δx_t = -u dt and f_t = kt Δx_t < 0.
  // Formulas: τ_i = -R_i f_t > 0, τ_j = -R_j f_t > 0, force on i -(f_n n + f_t t) has
  // x-component f_t < 0: friction resists i's motion. Geometry agrees: the friction on
  // i acts at i's top in -x (counter-clockwise about i), on j at j's bottom in +x
  // (counter-clockwise about j).
  SceneParameters scene = bare_scene();
  const double ri = 1.0, rj = 0.7;
  CellState st = free_state({{10.0, 5.0, ri}, {10.0, 5.0 + ri + rj - 0.05, rj}}, 1.0);
  const double u = 0.02;
  st.particles.vx[0] = u / 2;
  st.particles.vx[1] = -u / 2;
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  const Particles& p = cell.state().particles;
  const double ft = scene.material.contact.tangential_stiffness * (-u * scene.integration.time_step);
  EXPECT_GT(p.torque[0], 0);
  EXPECT_GT(p.torque[1], 0);
  EXPECT_NEAR(p.torque[0], -ri * ft, 1e-15);
  EXPECT_NEAR(p.torque[1], -rj * ft, 1e-15);
  EXPECT_LT(p.fx[0], 0);
  EXPECT_GT(p.fx[1], 0);
  EXPECT_LT(p.fy[0], 0);  // repelled downward
  EXPECT_GT(p.fy[1], 0);
  // After a step both disks have gained counter-clockwise spin.
  cell.step();
  EXPECT_GT(p.spin[0], 0);
  EXPECT_GT(p.spin[1], 0);
}

// --- Periodic seam ----------------------------------------------------------------------
// The same oblique frictional collision once across the seam and once in the middle of
// the cell (translated by a constant): forces, torques and history agree to round-off
// at every step, through the wrap and through list rebuilds.
// mirror = false: disk 0 left of the seam (x_j - x_i < -L/2 before the wrap);
// mirror = true: the mirror image in x (x_j - x_i > L/2), so both branches of the
// minimum image are exercised.
void check_seam_pair(bool mirror) {
  SceneParameters scene = bare_scene(30);
  scene.material.contact.normal_damping = 0.3;
  scene.material.contact.tangential_damping = 0.1;
  scene.integration.verlet_skin = 0.05;  // rebuilds every few steps
  scene.integration.adaptive_skin = false;
  const double L = scene.cell.length;
  const double shift = 0.5 * L;
  auto make = [&](double x0, double x1) {
    // r = 1.885 > 1.8 at the start; the pair drifts to +x at about 0.1 so that the
    // contact (about 70 steps) lasts while disk 0 crosses the seam (about step 60).
    const double sx = mirror ? -1.0 : 1.0;
    CellState st = free_state({{x0, 5.0, 1.0}, {x1, 6.75, 0.8}}, 1.0);
    st.particles.vx[0] = sx * 0.13;
    st.particles.vy[0] = 0.01;
    st.particles.vx[1] = sx * 0.08;
    st.particles.vy[1] = -0.015;
    st.particles.spin[0] = sx * 0.01;
    return ShearCell(scene, std::move(st));
  };
  const double xa = mirror ? 0.4 : L - 0.4, xb = mirror ? L - 0.3 : 0.3;
  const double sa = mirror ? shift : -shift;  // translation of each disk to the middle
  ShearCell seam = make(xa, xb);
  ShearCell middle = make(xa + sa, xb - sa);
  seam.compute_forces();
  middle.compute_forces();
  bool wrapped_in_contact = false;
  int rebuilds_in_contact = 0, steps_in_contact = 0;
  std::uint64_t builds = seam.state().list.builds;
  for (int s = 0; s < 600; ++s) {
    const auto images = seam.state().particles.image;
    seam.step();
    middle.step();
    const Particles& a = seam.state().particles;
    const Particles& b = middle.state().particles;
    const double ha = history(seam.state().list, 0, 1);
    const double hb = history(middle.state().list, 0, 1);
    for (std::size_t i = 0; i < 2; ++i) {
      EXPECT_NEAR(a.fx[i], b.fx[i], 1e-12) << "step " << s;
      EXPECT_NEAR(a.fy[i], b.fy[i], 1e-12) << "step " << s;
      EXPECT_NEAR(a.torque[i], b.torque[i], 1e-12) << "step " << s;
      EXPECT_NEAR(a.spin[i], b.spin[i], 1e-12);
      const double ua = a.x[i] + a.image[i] * L, ub = b.x[i] + b.image[i] * L;
      EXPECT_NEAR(ua, ub - (i == 0 ? sa : -sa), 1e-10) << "disk " << i << " step " << s;
      EXPECT_GE(a.x[i], 0);
      EXPECT_LT(a.x[i], L);
    }
    if (std::isnan(ha) || std::isnan(hb)) {
      EXPECT_EQ(std::isnan(ha), std::isnan(hb));
    } else {
      EXPECT_NEAR(ha, hb, 1e-12) << "step " << s;
    }
    if (ha != 0 && !std::isnan(ha)) {
      ++steps_in_contact;
      if (a.image != images) wrapped_in_contact = true;
      if (seam.state().list.builds != builds) ++rebuilds_in_contact;
    }
    builds = seam.state().list.builds;
  }
  // The scenario must exercise what it claims to.
  EXPECT_GT(steps_in_contact, 20);
  EXPECT_TRUE(wrapped_in_contact);
  EXPECT_GT(rebuilds_in_contact, 2);
}

TEST(PeriodicSeam, PairAcrossTheSeamEqualsThePairInTheMiddle) { check_seam_pair(false); }
TEST(PeriodicSeam, MirroredPairAcrossTheSeamEqualsThePairInTheMiddle) { check_seam_pair(true); }

// --- Non-rotating free disks ------------------------------------------------------------
TEST(NonRotating, FreeDisksNeverRotate) {
  SceneParameters scene = bare_scene(20);
  scene.material.rotation = false;
  scene.material.contact.normal_damping = 0.1;
  scene.material.contact.tangential_damping = 0.05;
  std::vector<std::array<double, 3>> disks;
  for (int k = 0; k < 5; ++k)
    for (int l = 0; l < 4; ++l) disks.push_back({2.0 + 3.8 * k + 0.3 * (l % 2), 2.0 + 2.2 * l, 1.0});
  CellState st = free_state(disks, 1.0);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> v(-0.05, 0.05);
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    st.particles.vx[i] = v(rng);
    st.particles.vy[i] = v(rng);
  }
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  double max_tangential = 0;
  for (int s = 0; s < 1500; ++s) {
    cell.step(Recording::contacts);
    const Particles& p = cell.state().particles;
    for (std::size_t i = 0; i < p.size(); ++i) {
      ASSERT_EQ(p.spin[i], 0.0) << "disk " << i << " step " << s;
      ASSERT_EQ(p.torque[i], 0.0) << "disk " << i << " step " << s;  // not even computed
    }
    for (const ContactRecord& c : cell.contacts())
      max_tangential = std::max(max_tangential, std::abs(c.tangential_force));
  }
  EXPECT_GT(max_tangential, 1e-6);  // there were frictional contacts that would make them spin
}

// --- Wrap into [0, L) ---------------------------------------------------------------------
// particles.hpp: "x wrapped into [0, L)". A disk a hair left of 0 wraps to x + L,
// which rounds to exactly L unless the drift catches it.
TEST(PeriodicSeam, DriftKeepsXInsideZeroToL) {
  SceneParameters scene = bare_scene(30);
  CellState st = free_state({{1e-17, 5.0, 1.0}}, 1.0);
  st.particles.vx[0] = -4e-16;  // moves by -2e-17 in one step
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  cell.step();
  const Particles& p = cell.state().particles;
  EXPECT_GE(p.x[0], 0);
  EXPECT_LT(p.x[0], scene.cell.length);
  EXPECT_EQ(p.image[0], -1);
}

// --- Body viscosity and its energy account -------------------------------------------------
// One free disk, no contacts, body viscosity γ: force -γ m v, torque -γ m R² ω.
// The engine evaluates the force with the half-step velocity, so v_{n+1/2} =
// (1 - γ dt) v_{n-1/2} exactly (a first-order decay: rate γ(1 + γ dt/2 + ...)).
ShearCell viscous_disk(double gamma, double dt) {
  SceneParameters scene = bare_scene();
  scene.material.body_viscosity = gamma;
  scene.integration.time_step = dt;
  CellState st = free_state({{10.0, 5.0, 1.0}}, 1.0);
  st.particles.vx[0] = 0.1;
  st.particles.spin[0] = 0.05;
  ShearCell cell(scene, std::move(st));
  cell.set_body_viscosity(gamma);
  return cell;
}

TEST(BodyViscosity, DecaysTranslationAndSpin) {
  const double gamma = 0.01, dt = 0.05;
  ShearCell cell = viscous_disk(gamma, dt);
  cell.compute_forces();
  const Particles& p = cell.state().particles;
  EXPECT_NEAR(p.fx[0], -gamma * p.mass[0] * 0.1, 1e-17);
  EXPECT_NEAR(p.torque[0], -gamma * p.mass[0] * 1.0 * 0.05, 1e-17);
  const int n = 2000;  // t = 100 = 1/γ
  for (int s = 0; s < n; ++s) cell.step();
  // Closed forms: v = v0 exp(-γ t); I = m R²/2 so ω̇ = -2γ ω and ω = ω0 exp(-2γ t).
  // Tolerance: twice the first-order lag, relative (rate × dt/2) × (rate × t):
  // 2.5e-4 for the translation, 1e-3 for the spin.
  EXPECT_NEAR(p.vx[0] / (0.1 * std::exp(-1.0)), 1.0, 2 * (0.5 * gamma * dt) * 1.0);
  EXPECT_NEAR(p.spin[0] / (0.05 * std::exp(-2.0)), 1.0, 2 * (gamma * dt) * 2.0);
  EXPECT_EQ(p.vy[0], 0.0);
}

// The energy audit's viscous term for this disk. Each half kick changes the kinetic
// energy by exactly (dt/2) F·(v_before + v_after)/2, i.e. dt F_n·v_n per force
// evaluation (v_n the full-step velocity); the engine counts the body viscosity's work
// kick by kick (ShearCell::half_kick), so the account closes but for the very first
// half kick, whose force used v_0 rather than a half-step velocity: a relative error
// (γ dt/2)·(dt/2)/T = 6e-8 here.
TEST(BodyViscosity, DissipationEqualsKineticEnergyLossToRoundOff) {
  ShearCell cell = viscous_disk(0.01, 0.05);
  cell.compute_forces();
  const double ke0 = cell.kinetic_energy();
  const double d0 = cell.state().totals.viscous_dissipation;
  for (int s = 0; s < 2000; ++s) cell.step();
  const double lost = ke0 - cell.kinetic_energy();
  const double dissipated = cell.state().totals.viscous_dissipation - d0;
  EXPECT_NEAR(dissipated / lost, 1.0, 2e-7);
}

}  // namespace
