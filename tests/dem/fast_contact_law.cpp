// Unit tests of the contact law alone (dem/contact_law.hpp): paper Eq. "contact force",
// the tangential predictor and the Coulomb correction "dxt".
// Every expected value is the closed form written out from the paper; the tolerance
// is a few ulps of the quantities involved (1e-14 relative), as the law is a handful
// of flops.
#include <gtest/gtest.h>

#include <cmath>

#include "dem/contact_law.hpp"

namespace {

using gouge::dem::ContactForce;
using gouge::dem::ContactParameters;
using gouge::dem::evaluate_contact;

constexpr double tol = 1e-14;

ContactParameters law() {
  ContactParameters p;
  p.normal_stiffness = 2.0;
  p.tangential_stiffness = 0.5;
  p.normal_damping = 0.3;
  p.tangential_damping = 0.2;
  p.friction = 0.4;
  p.mean_radius = 1.5;
  return p;
}

TEST(ContactLaw, NormalForceIsElasticPlusDeltaScaledViscous) {
  const ContactParameters p = law();
  const double overlap = 0.06, vn = 0.02, m = 0.7, dt = 0.05;
  double dxt = 0;
  const ContactForce f = evaluate_contact(p, overlap, vn, 0.0, m, dt, dxt);
  const double delta0 = overlap / p.mean_radius;
  EXPECT_NEAR(f.normal, p.normal_stiffness * overlap + delta0 * m * p.normal_damping * vn, tol);
  EXPECT_GT(f.normal, 0);  // approaching (vn > 0): elastic and viscous both repulsive
  // Separating fast enough, the viscous part is attractive: it opposes the motion.
  double dxt2 = 0;
  const ContactForce g = evaluate_contact(p, overlap, -1e3, 0.0, m, dt, dxt2);
  EXPECT_NEAR(g.normal, p.normal_stiffness * overlap - delta0 * m * p.normal_damping * 1e3, 1e-12);
  EXPECT_LT(g.normal, 0);
  EXPECT_EQ(f.tangential, 0);
  EXPECT_EQ(dxt, 0);
}

TEST(ContactLaw, StickBelowCoulombLimitGrowsHistoryByVtDt) {
  const ContactParameters p = law();
  const double overlap = 0.1, m = 1.3, dt = 0.05, vt = -0.03;
  const double limit = p.friction * p.normal_stiffness * overlap / p.tangential_stiffness;  // 0.16
  double dxt = -0.05;  // |dxt + vt dt| = 0.0515 < limit
  const double before = dxt;
  const ContactForce f = evaluate_contact(p, overlap, 0.0, vt, m, dt, dxt);
  EXPECT_NEAR(dxt, before + vt * dt, tol);
  EXPECT_LT(std::abs(dxt), limit);
  EXPECT_FALSE(f.sliding);
  EXPECT_EQ(f.slip, 0);
  EXPECT_EQ(f.frictional_work, 0);
  const double delta0 = overlap / p.mean_radius;
  EXPECT_NEAR(f.elastic_tangential, p.tangential_stiffness * dxt, tol);
  EXPECT_NEAR(f.tangential, p.tangential_stiffness * dxt + delta0 * m * p.tangential_damping * vt, tol);
}

TEST(ContactLaw, SlipAtCoulombLimitKeepsSignAndCountsWork) {
  const ContactParameters p = law();
  const double overlap = 0.1, m = 1.3, dt = 0.05;
  const double limit = p.friction * p.normal_stiffness * overlap / p.tangential_stiffness;  // 0.16
  for (const double sign : {1.0, -1.0}) {
    double dxt = sign * 0.15;
    const double before = dxt;
    const double vt = sign * 0.5;  // predicted = ±0.175 > limit
    const double predicted = before + vt * dt;
    const ContactForce f = evaluate_contact(p, overlap, 0.0, vt, m, dt, dxt);
    EXPECT_TRUE(f.sliding);
    EXPECT_NEAR(dxt, sign * limit, tol);
    EXPECT_NEAR(f.slip, predicted - sign * limit, tol);
    EXPECT_GT(f.slip * sign, 0);  // sliding displacement has the sign of Δx_t
    EXPECT_NEAR(f.elastic_tangential, sign * p.tangential_stiffness * limit, tol);
    // |kt Δx_t| = μ kn Δx_n: the elastic tangential force is at the Coulomb limit.
    EXPECT_NEAR(std::abs(f.elastic_tangential), p.friction * p.normal_stiffness * overlap, tol);
    EXPECT_NEAR(f.frictional_work, p.tangential_stiffness * f.slip * 0.5 * (before + dxt), tol);
    EXPECT_GT(f.frictional_work, 0);
  }
}

TEST(ContactLaw, SlipReversingHistoryClampsToTheOtherSide) {
  // A large reversal: the predictor changes sign, the correction keeps the new sign.
  const ContactParameters p = law();
  const double overlap = 0.1, dt = 0.05;
  const double limit = p.friction * p.normal_stiffness * overlap / p.tangential_stiffness;
  double dxt = 0.1;
  const ContactForce f = evaluate_contact(p, overlap, 0.0, -10.0, 1.0, dt, dxt);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(dxt, -limit, tol);
  EXPECT_NEAR(f.slip, (0.1 - 0.5) + limit, tol);
}

TEST(ContactLaw, ShrinkingLimitSlidesWithoutTangentialVelocity) {
  // The overlap shrinks, so does the Coulomb limit: the history is cut back (sliding).
  const ContactParameters p = law();
  double dxt = 0.16;  // at the limit for overlap 0.1
  const ContactForce f = evaluate_contact(p, 0.05, 0.0, 0.0, 1.0, 0.05, dxt);
  EXPECT_TRUE(f.sliding);
  EXPECT_NEAR(dxt, 0.08, tol);
  EXPECT_NEAR(f.frictional_work, p.tangential_stiffness * 0.08 * 0.5 * (0.16 + 0.08), tol);
}

TEST(ContactLaw, ViscousPowerIsNonNegativeAndMatchesClosedForm) {
  const ContactParameters p = law();
  const double overlap = 0.08, m = 0.9;
  const double delta0 = overlap / p.mean_radius;
  for (const double vn : {-0.3, 0.0, 0.2})
    for (const double vt : {-0.4, 0.0, 0.1}) {
      double dxt = 0.01;
      const ContactForce f = evaluate_contact(p, overlap, vn, vt, m, 0.05, dxt);
      EXPECT_GE(f.viscous_power, 0);
      EXPECT_NEAR(f.viscous_power, delta0 * m * (p.normal_damping * vn * vn + p.tangential_damping * vt * vt), tol);
    }
}

TEST(ContactLaw, SlidingFlagOnlyBeyondTheLimit) {
  ContactParameters p = law();
  p.friction = 0.5;
  p.normal_stiffness = 1.0;
  p.tangential_stiffness = 0.5;  // limit = overlap
  double dxt = 0.0;
  // Exactly at the limit (0.25 = 0.25, both exact in binary): not sliding.
  EXPECT_FALSE(evaluate_contact(p, 0.25, 0, 4.0, 1.0, 0.0625, dxt).sliding);
  EXPECT_EQ(dxt, 0.25);
  EXPECT_TRUE(evaluate_contact(p, 0.25, 0, 4.0, 1.0, 0.0625, dxt).sliding);
  EXPECT_EQ(dxt, 0.25);
}

}  // namespace
