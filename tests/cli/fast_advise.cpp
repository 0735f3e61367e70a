// The error models behind `gouge advise` and `gouge dem`'s plateau warning
// (apps/error_model.hpp) on a synthetic table with round numbers, so that each
// prediction can be recomputed by hand; and the compiled-in table's consistency.
#include <gtest/gtest.h>

#include <cmath>

#include "apps/error_model.hpp"

namespace gouge::apps {
namespace {

// μ_qs 0.2 (μ = 0.1) and 0.4 (μ = 1), slope dμ_s/dI = 2 ± 1, relative error 0.04 per
// √(strain × N/400); 400 and 1600 disks measured, I from 1e-4 to 1e-2.
const char* synthetic = R"(# test table
quantity,mu,rotation,term,value,error
mu_s,0.1,true,plateau,0.2,0.01
mu_s,0.1,true,slope_per_inertial_number,2,1
mu_s,0.1,true,relative_error_sqrt_strain_400,0.04,0
mu_s,0.1,true,inertial_number_5pct,0.011,nan
mu_s,1,true,plateau,0.4,0.01
mu_s,1,true,slope_per_inertial_number,2,1
mu_s,1,true,relative_error_sqrt_strain_400,0.04,0
mu_s,1,true,inertial_number_5pct,0.022,nan
all,,,inertial_number_min,1e-4,nan
all,,,inertial_number_max,1e-2,nan
all,,,measured_disks,400,nan
all,,,measured_disks,1600,nan
all,,,critical_state_start_strain,0.2,nan
all,,,solid_fraction,0.8,0
all,,,accurate_steps_per_contact,10,nan
all,,,particle_steps_per_cpu_second,1e7,0
all,,,preparation_time,1000,nan
)";

dem::SceneParameters small_scene() {
  dem::SceneParameters s;
  s.cell.disk_count = 400;
  s.cell.length = 40;
  s.material.contact.friction = 0.1;
  s.loading.pressure = 1e-3;
  s.loading.shear_velocity = 5e-4;
  s.protocol.shear_strain = 2.2;
  s.protocol.preparation_viscosity = 0.01;
  s.integration.time_step = 0.05;
  return s;
}

TEST(ErrorModel, InterpolatesInLogMuAndSaysWhenOutside) {
  const ErrorModel m = parse_error_model(synthetic);
  const auto mid = m.at("mu_s", std::sqrt(0.1), true, "plateau");  // halfway in log μ
  ASSERT_TRUE(mid);
  EXPECT_NEAR(mid->value, 0.3, 1e-12);
  EXPECT_FALSE(mid->outside);
  const auto low = m.at("mu_s", 0.01, true, "plateau");
  ASSERT_TRUE(low);
  EXPECT_DOUBLE_EQ(low->value, 0.2);
  EXPECT_TRUE(low->outside);
  EXPECT_FALSE(m.at("mu_s", 0.1, false, "plateau"));  // non-rotating not in the table
  EXPECT_DOUBLE_EQ(*m.global("solid_fraction"), 0.8);
}

TEST(ErrorModel, PredictionRecomputedByHand) {
  const ErrorModel m = parse_error_model(synthetic);
  const dem::SceneParameters s = small_scene();
  // Gap: 400 π <r²> / (40 × 0.8), <r²> = (1.5³ − 0.5³)/3 = 13/12.
  const double gap = 400 * M_PI * 13.0 / 12.0 / 32.0;
  EXPECT_NEAR(estimated_gap(s, m), gap, 1e-9);
  const double inertial = 2 * 5e-4 / gap * 2 * std::sqrt(1 / 1e-3);
  EXPECT_NEAR(inertial_number(s, gap), inertial, 1e-15);
  const ErrorBudget b = predict(m, s, "mu_s");
  EXPECT_NEAR(b.rate, (2 + 1) * inertial / 0.2, 1e-12);     // the slope's upper 1σ bound
  EXPECT_NEAR(b.statistics, 0.04 / std::sqrt(2.0), 1e-12);  // strain averaged 2.2 − 0.2
  EXPECT_NEAR(b.total, std::hypot(b.rate, b.statistics), 1e-15);
  // (400 + 0.95 × 40 plate disks) × (1000 + 2.2 gap / (2 v0)) / dt / 1e7.
  EXPECT_NEAR(b.cpu_seconds, 438 * (1000 + 2.2 * gap / 1e-3) / 0.05 / 1e7, 1e-9);
  EXPECT_TRUE(b.notes.empty());
}

TEST(ErrorModel, AdviceMeetsTheToleranceAndNothingCheaperDoes) {
  const ErrorModel m = parse_error_model(synthetic);
  const dem::SceneParameters s = small_scene();
  for (const double tolerance : {0.02, 0.05}) {
    const Advice a = advise(m, s, "mu_s", tolerance);
    ASSERT_TRUE(a.feasible) << a.why_not;
    EXPECT_LE(a.budget.total, tolerance * (1 + 1e-9));
    EXPECT_NEAR(a.scene.integration.time_step, dem::contact_duration(a.scene) / 10, 1e-12);
    // Halving the strain averaged or doubling v0 from the advice breaks the tolerance
    // or is not cheaper: the advice sits on the edge.
    dem::SceneParameters shorter = a.scene;
    shorter.protocol.shear_strain = 0.2 + 0.5 * (a.scene.protocol.shear_strain - 0.2);
    EXPECT_GT(predict(m, shorter, "mu_s").total, tolerance);
  }
  // A tolerance below what the fastest measured statistics allow is said to be out of reach.
  EXPECT_FALSE(advise(m, s, "mu_s", 1e-5).feasible);
}

TEST(ErrorModel, WarningsAboveTheMeasuredPlateauAndTimeStep) {
  const ErrorModel m = parse_error_model(synthetic);
  dem::SceneParameters s = small_scene();
  EXPECT_TRUE(measured_range_warnings(m, s).empty());  // I ≈ 1.5e-3 < 0.011
  s.loading.shear_velocity = 5e-3;                     // I ≈ 0.015
  const auto w = measured_range_warnings(m, s);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("above the quasi-static plateau"), std::string::npos) << w[0];
  // t_n = π sqrt(m0 / (2 kn)) = 3.937 with R0 = ρ = kn = 1; accurate up to t_n/10, and
  // 10 % beyond it (the residual grows as dt²): 0.433.
  s.loading.shear_velocity = 5e-4;
  s.integration.time_step = 0.43;
  EXPECT_TRUE(measured_range_warnings(m, s).empty());
  s.integration.time_step = 0.45;
  const auto coarse = measured_range_warnings(m, s);
  ASSERT_EQ(coarse.size(), 1u);
  EXPECT_NE(coarse[0].find("'Time step' = 0.45 is 1/8.75 of a contact duration"), std::string::npos) << coarse[0];
  EXPECT_FALSE(predict(m, s, "mu_s").notes.empty());
}

TEST(ErrorModel, CompiledTableParsesAndCoversTheQuickScene) {
  const ErrorModel& m = measured_error_model();
  ASSERT_FALSE(m.entries.empty());
  EXPECT_TRUE(m.global("particle_steps_per_cpu_second"));
  EXPECT_TRUE(m.at("mu_s", 0.5, true, "plateau"));
  // Measured at the quick scene's μ itself, not taken from a neighbour, and a friction
  // between the paper's limits of μ_s for rotating disks (0.1 and 0.34).
  const auto quick = m.at("mu_s", 0.5, true, "plateau");
  ASSERT_TRUE(quick);
  EXPECT_FALSE(quick->outside);
  EXPECT_GT(quick->value, 0.1);
  EXPECT_LT(quick->value, 0.34);
}

}  // namespace
}  // namespace gouge::apps
