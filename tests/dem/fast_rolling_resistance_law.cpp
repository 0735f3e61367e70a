// Unit tests of the rolling-resistance law alone (dem/rolling_resistance_law.hpp, Ai et
// al. 2011 type C) against closed-form values: the elastic regime, the limit moment,
// unloading from the limit, the damping (off at the limit), the energy bookkeeping, and
// that μ_r = 0 leaves the paper's law unchanged.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <span>

#include "dem/contact_law.hpp"
#include "dem/contact_laws.hpp"
#include "dem/rolling_resistance_law.hpp"

namespace {

using namespace gouge::dem;

constexpr double kn = 1.0, kt = 0.1, mu_r = 0.1, beta = 2.0, eta = 0.3;

ContactParameters contact() {
  ContactParameters p;
  p.normal_stiffness = kn;
  p.tangential_stiffness = kt;
  p.normal_damping = 0;
  p.tangential_damping = 0;
  p.friction = 0.5;
  return p;
}

RollingResistanceParameters rolling(double damping = 0) { return {mu_r, beta, damping}; }

// Two disks R = 1 and 0.5 (R_r = 1/3), touching, at rest but for their spins.
ContactPair pair(double spin_i, double spin_j, double overlap = 0.01) {
  ContactPair c;
  c.overlap = overlap;
  c.radius_i = 1.0;
  c.radius_j = 0.5;
  c.mass_i = pi;
  c.mass_j = pi * 0.25;
  c.effective_mass = c.mass_i * c.mass_j / (c.mass_i + c.mass_j);
  c.spin_i = spin_i;
  c.spin_j = spin_j;
  c.tangential_velocity = spin_i * c.radius_i + spin_j * c.radius_j;
  return c;
}

constexpr double rr = 1.0 / 3.0;  // R_i R_j / (R_i + R_j)
constexpr double kr = beta * kt * rr * rr;

TEST(RollingResistanceLaw, ElasticMomentIsMinusKrTimesTheRelativeRotation) {
  const RollingResistanceLaw law(contact(), rolling());
  std::array<double, 2> h{0, 0};
  const double dt = 0.01, wi = 0.3, wj = -0.1;
  const ContactResponse f = law.evaluate(pair(wi, wj), dt, std::span<double, 2>(h));
  const double theta = (wi - wj) * dt;  // below the limit μ_r R_r kn δ / k_r
  ASSERT_LT(theta, mu_r * rr * kn * 0.01 / kr);
  EXPECT_DOUBLE_EQ(h[1], theta);
  EXPECT_DOUBLE_EQ(f.moment, -kr * theta);
  EXPECT_FALSE(f.rolling_limit);
  EXPECT_EQ(f.rolling_work, 0.0);
  EXPECT_DOUBLE_EQ(law.elastic_energy(pair(wi, wj), std::span<const double, 2>(h)),
                   0.5 * kn * 0.01 * 0.01 + 0.5 * kt * h[0] * h[0] + 0.5 * kr * theta * theta);
}

TEST(RollingResistanceLaw, ARigidRotationBuildsNoMoment) {
  const RollingResistanceLaw law(contact(), rolling(eta));
  std::array<double, 2> h{0, 0};
  const ContactResponse f = law.evaluate(pair(0.7, 0.7), 0.05, std::span<double, 2>(h));
  EXPECT_EQ(h[1], 0.0);
  EXPECT_EQ(f.moment, 0.0);
}

TEST(RollingResistanceLaw, TheMomentStopsAtMuRRrFnAndTheExcessIsPlasticWork) {
  const RollingResistanceLaw law(contact(), rolling());
  const double overlap = 0.01, limit_moment = mu_r * rr * kn * overlap;
  std::array<double, 2> h{0, 0};
  const double dt = 0.05, w = 0.2;  // θ_r grows by 0.01 a step; the limit θ_y = M_max / k_r = 0.015
  double plastic = 0, before = 0;
  for (int n = 0; n < 10; ++n) {
    const ContactResponse f = law.evaluate(pair(w, 0.0), dt, std::span<double, 2>(h));
    const double predicted = before + w * dt;
    if (predicted > limit_moment / kr) {
      EXPECT_TRUE(f.rolling_limit) << n;
      EXPECT_DOUBLE_EQ(f.moment, -limit_moment) << n;
      EXPECT_NEAR(f.rolling_work, 0.5 * kr * (predicted - h[1]) * (before + h[1]), 1e-18) << n;
    }
    EXPECT_GE(f.rolling_work, 0.0);
    plastic += f.rolling_work;
    before = h[1];
  }
  // Elastic up to θ_y; the step that crosses it (the n*-th) removes its excess at the
  // centred moment, every later step removes w dt at M_max.
  const double theta_y = limit_moment / kr, step = w * dt, total = 10 * step;
  const double crossing = std::ceil(theta_y / step);
  const double expected = 0.5 * kr * (crossing * step - theta_y) * ((crossing - 1) * step + theta_y) +
                          limit_moment * (total - crossing * step);
  EXPECT_NEAR(plastic, expected, 1e-15);
  EXPECT_NEAR(law.elastic_energy(pair(w, 0), std::span<const double, 2>(h)) - 0.5 * kn * overlap * overlap -
                  0.5 * kt * h[0] * h[0],
              0.5 * limit_moment * theta_y, 1e-15);
}

TEST(RollingResistanceLaw, UnloadingFromTheLimitIsElastic) {
  const RollingResistanceLaw law(contact(), rolling());
  const double overlap = 0.01, limit_moment = mu_r * rr * kn * overlap, theta_y = limit_moment / kr;
  std::array<double, 2> h{0, theta_y};  // at the limit
  const double dt = 0.05, w = -0.05;    // back by 0.0025 < 2 θ_y
  const ContactResponse f = law.evaluate(pair(w, 0.0), dt, std::span<double, 2>(h));
  EXPECT_FALSE(f.rolling_limit);
  EXPECT_DOUBLE_EQ(h[1], theta_y + w * dt);
  EXPECT_NEAR(f.moment, -limit_moment - kr * w * dt, 1e-18);
  EXPECT_EQ(f.rolling_work, 0.0);
  // On the other side: the moment reverses and is bounded by -(-M_max).
  std::array<double, 2> g{0, theta_y};
  const ContactResponse back = law.evaluate(pair(-2.0, 0.0), dt, std::span<double, 2>(g));
  EXPECT_TRUE(back.rolling_limit);
  EXPECT_DOUBLE_EQ(back.moment, limit_moment);
}

TEST(RollingResistanceLaw, DampingIsEtaTimesCriticalBelowTheLimitAndOffAtIt) {
  const RollingResistanceLaw law(contact(), rolling(eta));
  const ContactPair c = pair(0.01, -0.01);
  const double ii = 1.5 * c.mass_i * 1.0, ij = 1.5 * c.mass_j * 0.25, inertia = ii * ij / (ii + ij);
  const double cr = eta * 2 * std::sqrt(inertia * kr), rate = 0.02, dt = 0.05;
  std::array<double, 2> h{0, 0};
  const ContactResponse f = law.evaluate(c, dt, std::span<double, 2>(h));
  ASSERT_FALSE(f.rolling_limit);
  EXPECT_NEAR(f.moment, -kr * rate * dt - cr * rate, 1e-15);
  EXPECT_NEAR(f.viscous_power, cr * rate * rate, 1e-16);  // the contact's dampers are 0
  std::array<double, 2> g{0, 0};
  const ContactResponse at = law.evaluate(pair(5.0, 0.0), dt, std::span<double, 2>(g));
  ASSERT_TRUE(at.rolling_limit);
  EXPECT_DOUBLE_EQ(at.moment, -mu_r * rr * kn * 0.01);
  EXPECT_EQ(at.viscous_power, 0.0);
}

TEST(RollingResistanceLaw, AnOpeningPairReleasesBothSprings) {
  const RollingResistanceLaw law(contact(), rolling());
  const std::array<double, 2> h{0.002, 0.01};
  const ReleasedEnergy e = law.released_on_opening(pair(0, 0), std::span<const double, 2>(h));
  EXPECT_DOUBLE_EQ(e.frictional, 0.5 * kt * 0.002 * 0.002);
  EXPECT_DOUBLE_EQ(e.rolling, 0.5 * kr * 0.01 * 0.01);
}

// The force and the tangential history are the paper's law's, bit for bit, whatever the
// rolling part does.
TEST(RollingResistanceLaw, ForceAndTangentialHistoryAreThePapersLaw) {
  ContactParameters p = contact();
  p.normal_damping = 0.001;
  p.tangential_damping = 0.0001;
  const ContactLaw plain(p);
  const RollingResistanceLaw law(p, rolling(eta));
  std::mt19937_64 g(3);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int n = 0; n < 1000; ++n) {
    ContactPair c = pair(u(g), u(g), 0.02 * (1 + u(g)));
    c.normal_velocity = 0.01 * u(g);
    c.tangential_velocity = 0.05 * u(g);
    std::array<double, 1> a{0.01 * u(g)};
    std::array<double, 2> b{a[0], 0.01 * u(g)};
    const ContactResponse fa = plain.evaluate(c, 0.05, std::span<double, 1>(a));
    const ContactResponse fb = law.evaluate(c, 0.05, std::span<double, 2>(b));
    ASSERT_EQ(fa.normal, fb.normal);
    ASSERT_EQ(fa.tangential, fb.tangential);
    ASSERT_EQ(fa.frictional_work, fb.frictional_work);
    ASSERT_EQ(a[0], b[0]);
  }
}

TEST(ContactLaws, ZeroRollingFrictionRunsThePapersLawWithOneValueOfHistory) {
  MaterialParameters m;
  m.rolling.friction = 0;
  m.rolling.stiffness_factor = 7;
  EXPECT_EQ(contact_history_size(m), 1u);
  EXPECT_EQ(contact_law_name(m), ContactLaw::name);
  m.rolling.friction = 0.05;
  EXPECT_EQ(contact_history_size(m), 2u);
  EXPECT_EQ(contact_law_name(m), RollingResistanceLaw::name);
}

}  // namespace
