// Two-disk head-on collisions through the whole engine (ShearCell: contact loop +
// velocity Verlet), compared with the exact undamped result and with an independent
// high-accuracy RK4 integration of the paper's damped normal law
//   m_eff ẍ = -kn x - (x / R0) m_eff γn ẋ     (x = overlap, paper Eq. "contact force").
//
// Measurement (exact in the engine's free flight, so only the contact is timed): the
// contact begins at t_in = gap / v_in (the disks fly freely before), and after the
// separation the relative coordinate s = x_j - x_i - (R_i + R_j) is again linear, so
// the exit time is t_out = t - s(t) / v_out for any t after the separation; the
// restitution coefficient is e = v_out / v_in.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <numbers>

#include "dem/shear_cell.hpp"

namespace {

using namespace gouge::dem;

constexpr double pi = std::numbers::pi;

struct Collision {
  double duration = 0, restitution = 0, m_eff = 0;
};

SceneParameters collision_scene(double dt, double gamma_n) {
  SceneParameters s;
  s.cell.length = 40;
  s.material.contact.normal_stiffness = 1.0;
  s.material.contact.tangential_stiffness = 0.1;
  s.material.contact.normal_damping = gamma_n;
  s.material.contact.tangential_damping = 0.3;  // no tangential motion: must not matter
  s.material.contact.friction = 0.5;
  s.material.contact.mean_radius = 1.0;
  s.material.body_viscosity = 0;
  s.integration.time_step = dt;
  return s;
}

Collision engine_collision(double ri, double rj, double v_in, double dt, double gamma_n) {
  const SceneParameters scene = collision_scene(dt, gamma_n);
  const double gap = 0.0123;
  CellState st;
  st.particles.add(10.0, 5.0, ri, 1.0, DiskKind::free);
  st.particles.add(10.0 + ri + rj + gap, 5.0, rj, 1.0, DiskKind::free);
  st.particles.free_count = 2;
  st.particles.bottom_count = 0;
  st.walls.bottom_y = -100;
  st.walls.top_y = 100;
  st.walls.top_mass = 1;
  st.walls.load = 0;
  Particles& p0 = st.particles;
  const double mi = p0.mass[0], mj = p0.mass[1];
  // Centre of mass at rest: v_i - v_j = v_in.
  p0.vx[0] = v_in * mj / (mi + mj);
  p0.vx[1] = -v_in * mi / (mi + mj);
  ShearCell cell(scene, std::move(st));
  cell.set_body_viscosity(0);
  cell.compute_forces();
  const Particles& p = cell.state().particles;
  auto separation = [&] { return p.x[1] - p.x[0] - (ri + rj); };
  bool touched = false;
  int free_steps = 0;
  for (int k = 0; k < 100000 && free_steps < 5; ++k) {
    cell.step();
    if (separation() < 0) touched = true;
    if (touched && separation() > 0 && p.fx[0] == 0) ++free_steps;
  }
  EXPECT_TRUE(touched);
  EXPECT_EQ(free_steps, 5);
  EXPECT_EQ(p.vy[0], 0.0);
  EXPECT_EQ(p.spin[0], 0.0);  // head-on: no tangential force at all
  EXPECT_EQ(p.spin[1], 0.0);
  Collision c;
  const double v_out = p.vx[1] - p.vx[0];
  const double t = cell.state().totals.time;
  c.duration = (t - separation() / v_out) - gap / v_in;
  c.restitution = v_out / v_in;
  c.m_eff = mi * mj / (mi + mj);
  return c;
}

// RK4 of ẍ = -(kn/m) x - (γn/R0) x ẋ from x = 0, ẋ = v_in until x returns to 0.
Collision rk4_collision(double m_eff, double v_in, double gamma_n) {
  const double kn = 1.0, R0 = 1.0;
  auto acc = [&](double x, double v) { return -(kn / m_eff) * x - (gamma_n / R0) * x * v; };
  const double h = 1e-4 * std::sqrt(m_eff / kn);
  double x = 0, v = v_in, t = 0;
  for (;;) {
    const double k1x = v, k1v = acc(x, v);
    const double k2x = v + 0.5 * h * k1v, k2v = acc(x + 0.5 * h * k1x, v + 0.5 * h * k1v);
    const double k3x = v + 0.5 * h * k2v, k3v = acc(x + 0.5 * h * k2x, v + 0.5 * h * k2v);
    const double k4x = v + h * k3v, k4v = acc(x + h * k3x, v + h * k3v);
    const double xn = x + h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x);
    const double vn = v + h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    if (t > 0 && xn <= 0) {
      // Exit inside this step: the force vanishes at x = 0, so x is locally
      // linear; interpolate the crossing (error O(h²) ≈ 1e-8 of the duration).
      const double f = x / (x - xn);
      Collision c;
      c.duration = t + f * h;
      c.restitution = -(v + f * (vn - v)) / v_in;
      c.m_eff = m_eff;
      return c;
    }
    x = xn;
    v = vn;
    t += h;
  }
}

// Undamped: T = π sqrt(m_eff / kn), e = 1. Velocity Verlet integrates the harmonic
// contact with the discrete frequency ω_h = (2/dt) asin(ω dt / 2) = ω (1 + (ω dt)²/24 + ...),
// ω = sqrt(kn / m_eff), so the duration comes out short by (ω dt)²/24 (measured: exactly
// that, 6.6e-5 for the equal unit disks at dt = 0.05). Tolerances: duration within
// (ω dt)²/12 of the exact value (twice the Verlet phase error) and within 0.01 (ω dt)²
// of Verlet's own π/ω_h; restitution within (ω dt)²/8 of 1 (the bound on the velocity
// amplitude error of Verlet's shadow energy). The duration error must shrink ~4x with dt/2.
TEST(HeadOnCollision, UndampedDurationIsHalfAPeriodAndRestitutionOne) {
  for (const auto& [ri, rj] : {std::pair{1.0, 1.0}, std::pair{1.2, 0.6}, std::pair{0.5, 1.5}}) {
    double err_t[2];
    for (int level = 0; level < 2; ++level) {
      const double dt = level == 0 ? 0.05 : 0.025;
      const Collision c = engine_collision(ri, rj, 0.1, dt, 0.0);
      const double omega = 1 / std::sqrt(c.m_eff);
      const double exact = pi / omega;
      const double verlet = pi * dt / (2 * std::asin(omega * dt / 2));
      const double w2 = omega * dt * omega * dt;
      err_t[level] = std::abs(c.duration / exact - 1);
      EXPECT_LT(err_t[level], w2 / 12) << ri << " " << rj << " dt " << dt;
      EXPECT_NEAR(c.duration / verlet, 1.0, 0.01 * w2) << ri << " " << rj << " dt " << dt;
      EXPECT_NEAR(c.restitution, 1.0, w2 / 8) << ri << " " << rj << " dt " << dt;
      std::printf(
          "undamped R %.2f %.2f dt %.3f: duration %.8f exact %.8f rel err %.2e ((w dt)^2/24 = %.2e), |e-1| %.2e\n", ri,
          rj, dt, c.duration, exact, err_t[level], w2 / 24, std::abs(c.restitution - 1));
    }
    EXPECT_GT(err_t[0] / err_t[1], 3.5) << "duration error not second order";
  }
}

// Damped with the δ0-scaled viscosity. The engine evaluates the viscous force with the
// half-step velocity (shear_cell.cpp: forces at x(t+dt) with v(t+dt/2)), a lag of dt/2
// in a force that is itself small: the loss 1 - e is first order in dt (measured:
// its relative error halves with dt, 0.2-1 % at dt = 0.05). Tolerances: ω dt × (1 - e_RK4)
// on 1 - e, and (ω dt)²/12 + ω dt (1 - e_RK4) on the duration. γn = 0.5 and 0.2 make
// 1 - e 1-5 %, so that dropping the δ0 factor (loss ten times larger), the m_eff factor
// or the damping altogether fails.
TEST(HeadOnCollision, DampedMatchesIndependentRk4) {
  for (const auto& [ri, rj] : {std::pair{1.0, 1.0}, std::pair{1.2, 0.6}}) {
    for (const double gamma_n : {0.5, 0.2}) {
      const double mi = pi * ri * ri, mj = pi * rj * rj;
      const Collision ref = rk4_collision(mi * mj / (mi + mj), 0.1, gamma_n);
      ASSERT_LT(ref.restitution, 0.995);  // the damping matters
      for (const double dt : {0.05, 0.025}) {
        const Collision c = engine_collision(ri, rj, 0.1, dt, gamma_n);
        const double omega_dt = dt / std::sqrt(c.m_eff);
        const double loss = 1 - ref.restitution;
        std::printf("damped R %.2f %.2f gn %.2f dt %.3f: e %.6f rk4 %.6f (1-e rel err %.2e), T %.6f rk4 %.6f\n", ri, rj,
                    gamma_n, dt, c.restitution, ref.restitution, std::abs((1 - c.restitution) / loss - 1), c.duration,
                    ref.duration);
        EXPECT_NEAR(1 - c.restitution, loss, omega_dt * loss) << ri << " " << rj << " gn " << gamma_n << " dt " << dt;
        EXPECT_NEAR(c.duration / ref.duration, 1.0, omega_dt * omega_dt / 12 + omega_dt * loss);
      }
    }
  }
}

// The RK4 reference itself: undamped it reproduces π sqrt(m/kn) and e = 1 to 1e-7.
TEST(HeadOnCollision, Rk4ReferenceIsAccurate) {
  const Collision c = rk4_collision(pi / 2, 0.1, 0.0);
  EXPECT_NEAR(c.duration / (pi * std::sqrt(pi / 2)), 1.0, 1e-7);
  EXPECT_NEAR(c.restitution, 1.0, 1e-7);
}

}  // namespace
