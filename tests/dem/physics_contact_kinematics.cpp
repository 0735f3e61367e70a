// The contact-kinematics aggregates of short protocol runs (packing → compression →
// relaxation → shear to γ = 0.05 on a 200-disk scene): what the time series and the
// critical state report, checked against the recorded contacts; non-rotating disks;
// kinematics switched off; and the frictional power Σ f_t V_slid step by step in a
// sheared packing.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <limits>
#include <map>
#include <utility>
#include <vector>

#include "dem/critical_state.hpp"
#include "dem/protocol.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

constexpr double eps = std::numeric_limits<double>::epsilon();

SceneParameters small_scene(bool rotation, bool kinematics) {
  return test_scenes::small_scene(0.05, rotation, kinematics);
}

struct ProtocolRun {
  TimeSeries series;
  CriticalState critical;
  CellState final_state;
  std::size_t samples_with_contacts = 0;  // samples whose contacts were listed and checked
  std::size_t records = 0, antithetic_records = 0;
};

// Runs the protocol step by step. At every sample whose contacts were listed, the
// sample's kinematics means are recomputed from cell.contacts() (relative tolerance
// 1e-13: the same sums in the same order, then one division).
ProtocolRun run_protocol(const SceneParameters& scene) {
  ProtocolRun r;
  Protocol run(scene);
  while (!run.finished()) {
    const bool sample = run.cell().state().totals.steps + 1 == run.state().next_sample_step;
    const bool listed = sample && run.state().record_contacts_next;
    run.advance(1);
    if (!listed) continue;
    const auto& contacts = run.cell().contacts();
    if (contacts.empty()) continue;
    ++r.samples_with_contacts;
    double roll = 0, dis = 0, slid = 0, rb = 0;
    std::size_t anti = 0;
    for (const ContactRecord& c : contacts) {
      roll += std::abs(c.kinematics.rolling);
      dis += std::abs(c.kinematics.dislocation);
      slid += std::abs(c.kinematics.sliding);
      rb += std::abs(c.kinematics.rigid_body);
      anti += c.kinematics.antithetic ? 1 : 0;
      if (!scene.material.rotation) {
        EXPECT_FALSE(c.kinematics.antithetic) << "time " << run.cell().state().totals.time;
        EXPECT_EQ(c.kinematics.rolling, 0.0);
      }
    }
    r.records += contacts.size();
    r.antithetic_records += anti;
    const Sample& s = run.series().back();
    const double n = static_cast<double>(contacts.size());
    if (scene.output.contact_kinematics) {
      EXPECT_NEAR(s.mean_abs_rolling, roll / n, 1e-13 * roll / n);
      EXPECT_NEAR(s.mean_abs_dislocation, dis / n, 1e-13 * dis / n);
      EXPECT_NEAR(s.mean_abs_sliding, slid / n, 1e-13 * slid / n);
      EXPECT_NEAR(s.mean_abs_rigid_body, rb / n, 1e-13 * rb / n);
      EXPECT_NEAR(s.antithetic_fraction, static_cast<double>(anti) / n, 1e-15);
    }
  }
  r.series = run.series();
  r.critical = critical_state(r.series, scene.loading.shear_velocity);
  r.final_state = run.cell().state();
  return r;
}

// Each run once per process (each test case is its own CTest process).
const ProtocolRun& rotating_run() {
  static const ProtocolRun r = run_protocol(small_scene(true, true));
  return r;
}

std::vector<const Sample*> shear_samples(const TimeSeries& series) {
  std::vector<const Sample*> out;
  for (const Sample& s : series)
    if (s.stage == 2) out.push_back(&s);
  return out;
}

// Mean of a column over the critical state's samples, computed here.
double window_mean(const ProtocolRun& r, double Sample::*member) {
  double sum = 0;
  for (std::size_t i = r.critical.first_sample; i < r.series.size(); ++i) sum += r.series[i].*member;
  return sum / static_cast<double>(r.series.size() - r.critical.first_sample);
}

TEST(ContactKinematicsRun, RotatingShearRunWritesTheAggregates) {
  const ProtocolRun& r = rotating_run();
  const auto shear = shear_samples(r.series);
  ASSERT_GT(shear.size(), 50u);  // 2000 samples per unit strain × 0.05
  EXPECT_GT(r.samples_with_contacts, 10u);
  EXPECT_GT(r.antithetic_records, r.records / 20);
  for (const Sample* s : shear) {
    for (double v : {s->mean_abs_rolling, s->mean_abs_dislocation, s->mean_abs_sliding, s->mean_abs_rigid_body,
                     s->homothetic_fraction, s->antithetic_fraction}) {
      ASSERT_TRUE(std::isfinite(v)) << "strain " << s->shear_strain;
      ASSERT_GE(v, 0.0) << "strain " << s->shear_strain;
    }
    EXPECT_GT(s->mean_abs_rolling, 0.0) << "strain " << s->shear_strain;
    EXPECT_GT(s->mean_abs_dislocation, 0.0) << "strain " << s->shear_strain;
    EXPECT_GT(s->mean_abs_rigid_body, 0.0) << "strain " << s->shear_strain;
    EXPECT_GT(s->antithetic_fraction, 0.0) << "strain " << s->shear_strain;
    EXPECT_LT(s->antithetic_fraction, 1.0) << "strain " << s->shear_strain;
    EXPECT_NEAR(s->homothetic_fraction + s->antithetic_fraction, 1.0, 2 * eps);
  }
  // The plates drive the packing: the mean |V_rb| is of the order of the plate speed
  // v0 = 1e-3 (between 0.01 v0 and 10 v0).
  const double v0 = 1e-3;
  const Sample& last = *shear.back();
  EXPECT_GT(last.mean_abs_rigid_body, 0.01 * v0);
  EXPECT_LT(last.mean_abs_rigid_body, 10 * v0);

  const CriticalState& cs = r.critical;
  ASSERT_GT(cs.samples, 20u);
  for (const MeanWithError* m : {&cs.mean_abs_rolling, &cs.mean_abs_dislocation, &cs.mean_abs_sliding,
                                 &cs.mean_abs_rigid_body, &cs.antithetic_fraction}) {
    EXPECT_TRUE(std::isfinite(m->mean));
    EXPECT_TRUE(std::isfinite(m->error));
    EXPECT_GE(m->error, 0.0);
  }
  // The critical-state means are the means of the columns over its samples.
  EXPECT_NEAR(cs.mean_abs_rolling.mean, window_mean(r, &Sample::mean_abs_rolling), 1e-12 * cs.mean_abs_rolling.mean);
  EXPECT_NEAR(cs.mean_abs_dislocation.mean, window_mean(r, &Sample::mean_abs_dislocation),
              1e-12 * cs.mean_abs_dislocation.mean);
  EXPECT_NEAR(cs.mean_abs_sliding.mean, window_mean(r, &Sample::mean_abs_sliding), 1e-12 * cs.mean_abs_sliding.mean);
  EXPECT_NEAR(cs.mean_abs_rigid_body.mean, window_mean(r, &Sample::mean_abs_rigid_body),
              1e-12 * cs.mean_abs_rigid_body.mean);
  EXPECT_NEAR(cs.antithetic_fraction.mean, window_mean(r, &Sample::antithetic_fraction), 1e-12);
  EXPECT_GT(cs.mean_abs_rolling.mean, 0.0);
  EXPECT_GT(cs.antithetic_fraction.mean, 0.0);
}

TEST(ContactKinematicsRun, NonRotatingShearRunHasNoRolling) {
  // run_protocol() checks every listed contact: homothetic, V_roll = 0.
  const ProtocolRun r = run_protocol(small_scene(false, true));
  const auto shear = shear_samples(r.series);
  ASSERT_GT(shear.size(), 50u);
  EXPECT_GT(r.samples_with_contacts, 10u);
  EXPECT_GT(r.records, 1000u);
  EXPECT_EQ(r.antithetic_records, 0u);
  for (const Sample& s : r.series) {
    ASSERT_EQ(s.mean_abs_rolling, 0.0) << "time " << s.time;
    ASSERT_EQ(s.antithetic_fraction, 0.0) << "time " << s.time;
  }
  for (const Sample* s : shear) {
    EXPECT_EQ(s->homothetic_fraction, 1.0);
    EXPECT_GT(s->mean_abs_dislocation, 0.0);  // the kinematics were measured
    EXPECT_GT(s->mean_abs_rigid_body, 0.0);
  }
  ASSERT_GT(r.critical.samples, 20u);
  EXPECT_EQ(r.critical.mean_abs_rolling.mean, 0.0);
  EXPECT_EQ(r.critical.antithetic_fraction.mean, 0.0);
  EXPECT_GT(r.critical.mean_abs_dislocation.mean, 0.0);
}

// Off: every kinematics column and critical-state mean stays 0, and the rest of the
// run is bit for bit the run with the kinematics on (they only observe).
TEST(ContactKinematicsRun, SwitchedOffLeavesTheAggregatesAtZero) {
  const ProtocolRun off = run_protocol(small_scene(true, false));
  const ProtocolRun& on = rotating_run();
  ASSERT_GT(shear_samples(off.series).size(), 50u);
  ASSERT_EQ(off.series.size(), on.series.size());
  for (std::size_t n = 0; n < off.series.size(); ++n) {
    const Sample& a = off.series[n];
    const Sample& b = on.series[n];
    for (const SeriesField& f : series_fields) {
      if (f.kinematics) {
        ASSERT_EQ(a.*f.member, 0.0) << f.name << " sample " << n;
      } else {
        ASSERT_EQ(a.*f.member, b.*f.member) << f.name << " sample " << n;
      }
    }
  }
  const CriticalState& cs = off.critical;
  ASSERT_GT(cs.samples, 20u);
  for (const MeanWithError* m : {&cs.mean_abs_rolling, &cs.mean_abs_dislocation, &cs.mean_abs_sliding,
                                 &cs.mean_abs_rigid_body, &cs.antithetic_fraction}) {
    EXPECT_EQ(m->mean, 0.0);
    EXPECT_EQ(m->error, 0.0);
  }
  EXPECT_EQ(cs.mu_s.mean, on.critical.mu_s.mean);
}

// Frictional power: the sheared packing at γ = 0.05 continued by hand with every step
// recorded. Per step, the increment of the total frictional dissipation equals
// Σ_contacts ½ kt (Δx_t before + after) V_slid dt (Δx_t before: the same pair's record
// on the previous step, 0 for a new contact) + Σ ½ kt Δx_t² over the pairs recorded on
// the previous step and open now. Tolerance 1e-12 of the increment, plus 4 ε × the
// total (the round-off of the difference of two totals).
TEST(ContactKinematicsRun, FrictionalPowerIsTangentialForceTimesSlidingVelocity) {
  const SceneParameters scene = small_scene(true, true);
  ShearCell cell(scene, rotating_run().final_state);
  const double kt = scene.material.contact.tangential_stiffness;
  const double dt = scene.integration.time_step;
  using Key = std::pair<std::uint32_t, std::uint32_t>;
  cell.step(Recording::contacts);
  std::map<Key, double> previous;
  for (const ContactRecord& c : cell.contacts()) previous[{c.i, c.j}] = c.tangential_displacement;
  std::size_t steps_with_heat = 0, sliding = 0, released = 0;
  for (int s = 0; s < 3000; ++s) {
    const double heat_before = cell.state().totals.frictional_dissipation;
    cell.step(Recording::contacts);
    const double increment = cell.state().totals.frictional_dissipation - heat_before;
    double expected = 0;
    std::map<Key, double> now;
    for (const ContactRecord& c : cell.contacts()) {
      const auto it = previous.find({c.i, c.j});
      const double h0 = it == previous.end() ? 0.0 : it->second;
      expected += 0.5 * kt * (h0 + c.tangential_displacement) * c.kinematics.sliding * dt;
      now[{c.i, c.j}] = c.tangential_displacement;
      sliding += c.sliding ? 1 : 0;
    }
    for (const auto& [key, h] : previous)
      if (!now.count(key) && h != 0) {
        expected += 0.5 * kt * h * h;
        ++released;
      }
    ASSERT_NEAR(increment, expected, 1e-12 * std::abs(expected) + 4 * eps * cell.state().totals.frictional_dissipation)
        << "step " << s;
    if (expected > 0) ++steps_with_heat;
    previous = std::move(now);
  }
  std::printf("frictional power: %zu of 3000 steps with heat, %zu sliding records, %zu released springs\n",
              steps_with_heat, sliding, released);
  EXPECT_GT(steps_with_heat, 1000u);
  EXPECT_GT(sliding, 1000u);
}

}  // namespace
