// Which law the data choose (docs/coupling.md, "Which law"): a dense truth of the
// critical-state law with a state-dependent strength, made by the finer column with
// DEM-like noise (the round trips' truth, tests/coupling/round_trip.hpp), calibrated under
// the three laws by calibrate_laws(). Its void ratios are measured as a run's are: e0 at
// the start, e_c the mean of the noisy e(γ) over the second half of the shear, which the
// transient has not quite finished (no inverse crime: the fit holds a biased e_c, as it
// does on a DEM run). And a loose state, which the critical-state laws refuse with the
// diagnosis of docs/continuum.md, section 4b.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "coupling/calibration.hpp"
#include "io/input_error.hpp"
#include "round_trip.hpp"

namespace gouge::coupling {
namespace {

constexpr double dense_void_ratio = 0.19, critical_void_ratio = 0.23;

MaterialParameters dense_truth() {
  MaterialParameters m;
  m.shear_modulus = m.coupling_modulus = 0.05;
  m.poisson_ratio = 0.25;
  m.internal_length = 1.5;
  m.friction_angle = m.residual_friction_angle = 17;
  m.critical_state = true;
  m.critical_void_ratio = critical_void_ratio;
  m.dilatancy_rate = 6;
  m.strength_rate = 4;
  return m;
}

ForwardSettings truth_settings() {
  ForwardSettings f = round_trip::truth_settings(4, 8);
  f.initial_void_ratio = dense_void_ratio;
  return f;
}

// The data's void ratios as calibration_data() takes them from a run's series.
void measure_void_ratios(CalibrationData& d) {
  d.initial_void_ratio = dense_void_ratio;
  double sum = 0, square = 0;
  int n = 0;
  for (std::size_t i = 0; i < d.dilation.strain.size(); ++i) {
    if (d.dilation.strain[i] < 0.5 * d.strain_max) continue;
    const double e = (1 + d.initial_void_ratio) * (1 + d.dilation.value[i] / d.initial_gap) - 1;
    sum += e;
    square += e * e;
    ++n;
  }
  d.critical_void_ratio = sum / n;
  d.critical_void_ratio_err = std::sqrt(std::max(0.0, square / n - d.critical_void_ratio * d.critical_void_ratio) / n);
}

// G held at the truth's, as a DEM run's elastic probe gives it (every run of the studies
// has one): what is tested is the choice of the law, not G from the loading curve.
CalibrationSettings probed_settings(const MaterialParameters& m) {
  CalibrationSettings s = round_trip::fit_settings(m.poisson_ratio);
  s.hold.emplace_back(Parameter::shear_modulus, m.shear_modulus);
  return s;
}

TEST(LawChoice, ADenseCriticalStateTruthChoosesAStateLawAndItsIntervalsHoldTheTruth) {
  const MaterialParameters m = dense_truth();
  const ForwardResult truth = simulate(m, truth_settings());
  ASSERT_TRUE(truth.converged) << truth.failure;
  // The truth dilates toward e_c (the dense state) and has a peak above its steady μ*.
  ASSERT_GT(truth.dilation.back(), 0.0);
  const int draws = round_trip::draws_from_environment(1);
  int chosen_softening = 0, cases = 0, within_three = 0, covered = 0;
  for (int k = 0; k < draws; ++k) {
    std::mt19937_64 random(5026 + static_cast<unsigned int>(k));
    CalibrationData d = round_trip::observed(truth, round_trip::Noise::correlated_estimated, random);
    measure_void_ratios(d);
    const CalibrationResult r = calibrate_laws(d, probed_settings(m), {all_laws.begin(), all_laws.end()});
    ASSERT_EQ(r.laws.size(), 3u);
    std::cout << "law choice, draw " << k << ": e_c measured " << d.critical_void_ratio << " ± "
              << d.critical_void_ratio_err << " (truth " << critical_void_ratio << ")";
    for (const LawFit& f : r.laws)
      std::cout << "; " << law_name(f.law) << " chi2 " << f.chi2 << " k " << f.fitted << " dAIC " << f.delta_aic
                << (f.failure.empty() ? "" : " (" + f.failure + ")");
    std::cout << "; chosen " << law_name(r.law) << std::endl;
    // The constant dilatancy cannot follow a dilation that stops: far behind.
    EXPECT_GT(r.laws[0].delta_aic, 10.0) << "draw " << k;
    EXPECT_TRUE(r.law != Law::constant) << "draw " << k;
    // ... and the chosen one explains the data to their noise (measured: 0.93 to 1.0).
    EXPECT_LT(r.birge_ratio, 1.5) << "draw " << k;
    chosen_softening += r.law == Law::critical_state_softening ? 1 : 0;
    // The parameters whose meaning the chosen law shares with the truth: k_d under either
    // state law; φ (the critical state's friction) and k_μ under the truth's own law only,
    // since with plastic-strain softening φ is the peak's angle.
    std::vector<Parameter> shared = {Parameter::dilatancy_rate, Parameter::critical_void_ratio};
    if (r.law == Law::critical_state_softening)
      shared.insert(shared.end(), {Parameter::friction_angle, Parameter::strength_rate});
    for (const Parameter p : shared) {
      const ParameterResult& pr = r.parameters[static_cast<std::size_t>(p)];
      if (!pr.identified) continue;
      const double t = value_of(m, p), off = std::abs(pr.value - t);
      std::cout << "  " << info(p).name << " " << pr.value << " ± " << pr.error << " (truth " << t << ")\n";
      ++cases;
      covered += off <= pr.error ? 1 : 0;
      within_three += off <= 3 * pr.error ? 1 : 0;
    }
  }
  // Which state law wins is not asserted: the critical state with plastic-strain softening
  // follows the state strength's peak as well (measured 2026-12-24, 3 draws: ΔAIC between
  // the two below 0.5 in each, the softening law chosen once).
  std::cout << "law choice: the softening state law chosen in " << chosen_softening << " of " << draws
            << " draws; intervals cover the truth in " << covered << " of " << cases << " cases, within 3 sigma "
            << within_three << std::endl;
  ASSERT_GE(cases, draws);
  EXPECT_GE(10 * within_three, 9 * cases);
}

TEST(LawChoice, ALooseStateIsRefusedByTheStateLawsWithTheDiagnosis) {
  const MaterialParameters m = dense_truth();
  const ForwardResult truth = simulate(m, truth_settings());
  ASSERT_TRUE(truth.converged) << truth.failure;
  std::mt19937_64 random(6026);
  CalibrationData d = round_trip::observed(truth, round_trip::Noise::independent_profiles, random);
  measure_void_ratios(d);
  d.initial_void_ratio = d.critical_void_ratio + 0.03;  // as loose as the quick cell's packing
  CalibrationSettings s = round_trip::fit_settings(m.poisson_ratio);
  s.law = Law::critical_state;
  try {
    calibrate(d, s);
    ADD_FAILURE() << "a loose state was calibrated under the critical-state law";
  } catch (const io::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("critical-state"), std::string::npos) << what;
    EXPECT_NE(what.find("loose packing"), std::string::npos) << what;
    EXPECT_NE(what.find("singular"), std::string::npos) << what;
  }
  // Without a void ratio the state laws are listed as not fitted, and the constant one is chosen.
  d.initial_void_ratio = d.critical_void_ratio = d.critical_void_ratio_err = std::nan("");
  CalibrationSettings quick = round_trip::fit_settings(m.poisson_ratio);
  quick.max_iterations = 5;
  const CalibrationResult r = calibrate_laws(d, quick, {all_laws.begin(), all_laws.end()});
  EXPECT_EQ(r.law, Law::constant);
  ASSERT_EQ(r.laws.size(), 3u);
  EXPECT_FALSE(r.laws[1].failure.empty());
  EXPECT_FALSE(r.laws[2].failure.empty());
  EXPECT_TRUE(std::isnan(r.laws[1].aic));
}

}  // namespace
}  // namespace gouge::coupling
