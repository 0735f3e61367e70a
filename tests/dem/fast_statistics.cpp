// Statistics of the critical state (dem/critical_state.cpp, over stats/correlated_series.hpp)
// against closed forms: block averaging on AR(1) and white noise, MSER truncation of an
// exponential transient; the moving-block bootstrap's replicates. Fixed seeds: the tests
// are deterministic.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "dem/critical_state.hpp"
#include "dem/protocol.hpp"
#include "stats/correlated_series.hpp"

namespace {

using namespace gouge::dem;

// x_k = φ x_{k-1} + ε_k, ε ~ N(0, 1), started in the stationary distribution.
std::vector<double> ar1(double phi, std::size_t n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(n);
  double prev = noise(rng) / std::sqrt(1 - phi * phi);
  for (double& v : x) v = prev = phi * prev + noise(rng);
  return x;
}

// Exact (large-n) standard error of the mean of an AR(1) series:
// σ_x sqrt((1+φ) / ((1-φ) n)), σ_x² = 1 / (1-φ²).
double exact_error(double phi, std::size_t n) {
  return std::sqrt((1 + phi) / ((1 - phi) * static_cast<double>(n)) / (1 - phi * phi));
}

// block_average returns the largest estimate over the levels with >= 16 blocks (a
// conservative plateau), i.e. the maximum of estimates whose own relative scatter is
// 1/sqrt(2(B-1)) ≈ 18 % at B = 16 blocks. A single series can therefore sit 20-40 %
// above the exact value (measured over 40 seeds: mean ratio 1.09-1.11, sd 0.10,
// max 1.40). So the 20 % criterion is applied to the mean over 16 independent
// series (scatter of that mean ≈ 2.5 %), and each single series must lie in
// [0.75, 1.6] × exact.
void check_block_average(double phi) {
  const std::size_t n = std::size_t{1} << 16;
  const int series = 16;
  double sum_ratio = 0;
  for (int s = 1; s <= series; ++s) {
    const std::vector<double> x = ar1(phi, n, 1000 + static_cast<std::uint64_t>(s));
    const MeanWithError r = gouge::stats::block_average(x);
    double mean = 0;
    for (double v : x) mean += v;
    mean /= static_cast<double>(n);
    EXPECT_NEAR(r.mean, mean, 1e-12);
    const double ratio = r.error / exact_error(phi, n);
    EXPECT_GT(ratio, 0.75) << "seed " << s;
    EXPECT_LT(ratio, 1.6) << "seed " << s;
    EXPECT_GE(r.blocks, 16u);
    sum_ratio += ratio;
  }
  EXPECT_NEAR(sum_ratio / series, 1.0, 0.2) << "phi " << phi;
}

TEST(BlockAverage, Ar1ErrorMatchesTheExactCorrelatedError) {
  check_block_average(0.9);
  // Without blocking the naive σ/√n would be 4.4× too small for φ = 0.9: check that the
  // test would see it.
  const std::vector<double> x = ar1(0.9, std::size_t{1} << 16, 1);
  const MeanWithError naive = gouge::stats::block_average(x, x.size());  // only the level of single samples
  EXPECT_LT(naive.error / exact_error(0.9, x.size()), 0.3);
}

TEST(BlockAverage, WhiteNoiseErrorIsSigmaOverRootN) { check_block_average(0.0); }

TEST(BlockAverage, ShortAndEmptySeries) {
  EXPECT_EQ(gouge::stats::block_average({}).error, 0.0);
  const MeanWithError r = gouge::stats::block_average({1.0, 3.0});
  EXPECT_EQ(r.mean, 2.0);
}

// x_k = A exp(-k/τ) + N(0, σ²). The transient "ends" where it falls to the noise, at
// k_end = τ ln(A/σ). MSER-5 truncates once the remaining bias no longer pays for the
// lost samples; we require the truncation d to leave a residual transient
// A exp(-d/τ) between 0.05 σ and σ, i.e. d in [τ ln(A/σ), τ ln(20 A/σ)].
// (Measured over 12 seeds: A = 20, τ = 200 gives d = 660-820, window [599, 1198];
// τ = 50 gives d = 180-235, window [150, 300].)
TEST(Mser, TruncatesAtTheEndOfAnExponentialTransient) {
  const double A = 20, sigma = 1;
  for (const double tau : {50.0, 200.0}) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> noise(0, sigma);
    std::vector<double> x(10000);
    for (std::size_t k = 0; k < x.size(); ++k) x[k] = A * std::exp(-static_cast<double>(k) / tau) + noise(rng);
    const std::size_t d = mser_truncation(x);
    EXPECT_EQ(d % 5, 0u);
    EXPECT_GE(static_cast<double>(d), tau * std::log(A / sigma)) << "tau " << tau;
    EXPECT_LE(static_cast<double>(d), tau * std::log(20 * A / sigma)) << "tau " << tau;
  }
}

TEST(Mser, StationarySeriesKeepsMostOfTheData) {
  std::mt19937_64 rng(9);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(10000);
  for (double& v : x) v = noise(rng);
  EXPECT_LE(mser_truncation(x), x.size() / 2);
  std::vector<double> constant(100, 1.0);
  EXPECT_EQ(mser_truncation(constant), 0u);
}

// The elastic probe's moduli from five synthetic holds (dem/protocol.cpp, probe_result)
// against the closed forms of docs/physics.md, "Elastic probe": a linear drift of the
// reference cancels, the errors propagate as stated.
TEST(ProbeResult, ModuliAndErrorsFromTheHolds) {
  const double gamma = 1e-4, delta = 0.02, p0 = 1e-3, h = 40, G = 0.05, M = 0.3;
  const double drift = 2e-8;  // per hold, in τ and (times -1) in h
  std::array<ProbeHold, probe_hold_count> holds;
  const double tau0 = -5e-5;
  holds[0].stress = {tau0, 1e-9, 16};
  holds[1].stress = {tau0 + drift + G * gamma, 2e-9, 16};
  holds[2].stress = {tau0 + 2 * drift, 1e-9, 16};
  holds[3].stress = {tau0 + 3 * drift, 1e-9, 16};
  holds[4].stress = {tau0 + 4 * drift, 1e-9, 16};
  const double dh = delta * p0 / M * (h - 3e-6);  // -Δh = h_ref Δp / M, h_ref the mean of holds 2 and 4
  for (std::size_t k = 0; k < holds.size(); ++k) holds[k].gap = {h - static_cast<double>(k) * 1e-6, 1e-7, 16};
  holds[3].gap.mean -= dh;
  holds[0].void_ratio = 0.25;
  holds[4].void_ratio = 0.25 + 1e-6;
  holds[0].coordination = 3.9;
  holds[4].coordination = 3.8;
  const ProbeResult r = probe_result(holds, gamma, delta, p0);
  EXPECT_TRUE(r.measured);
  EXPECT_NEAR(r.shear_modulus, G, 1e-12);
  EXPECT_NEAR(r.constrained_modulus, M, 1e-9);
  EXPECT_NEAR(r.poisson_ratio, (M - 2 * G) / (2 * (M - G)), 1e-9);
  EXPECT_NEAR(r.poisson_ratio, 0.4, 1e-8);
  EXPECT_NEAR(r.shear_modulus_err, std::sqrt(4e-18 + 0.25 * 2e-18) / gamma, 1e-15);
  const double gap_err = std::sqrt(1e-14 + 0.25 * 2e-14);
  EXPECT_NEAR(r.constrained_modulus_err, M * gap_err / dh, 1e-6 * M * gap_err / dh);
  const double nu_err = std::sqrt(std::pow(G * r.constrained_modulus_err, 2) + std::pow(M * r.shear_modulus_err, 2)) /
                        (2 * (M - G) * (M - G));
  EXPECT_NEAR(r.poisson_ratio_err, nu_err, 1e-12);
  EXPECT_NEAR(r.hysteresis, 2 * drift / (G * gamma), 1e-12);
  EXPECT_NEAR(r.gap, h, 1e-12);
  EXPECT_EQ(r.pressure, p0);
  EXPECT_EQ(r.shear_strain, gamma);
  EXPECT_EQ(r.pressure_step, delta);
  EXPECT_NEAR(r.void_ratio_change, 1e-6, 1e-15);
  EXPECT_NEAR(r.coordination_change, -0.1, 1e-12);
}

// The energy audit's gate on a series built from known terms: the residual is
// computed from the shear stage only, and the diagnosis lists every term.
TimeSeries audited_series(double drive_work, double heat, double kinetic) {
  TimeSeries s;
  for (int i = 0; i < 40; ++i) {
    Sample x;
    x.stage = i < 10 ? 1 : 2;  // ten relaxation rows: their work must not count
    const double f = i < 10 ? 0.0 : (i - 10) / 29.0;
    x.drive_work = 5 + f * drive_work;
    x.heat = 2 + f * heat;
    x.kinetic_energy = f * kinetic;
    x.mu_eff = 0.3;
    x.force_normal = 1;
    s.push_back(x);
  }
  return s;
}

TEST(EnergyAudit, ClosedAuditPassesAndOpenOneNamesItsSide) {
  const CriticalState closed = critical_state(audited_series(1.0, 0.995, 0.0), 1e-3);
  EXPECT_NEAR(closed.energy_residual, 0.005, 1e-12);
  EXPECT_EQ(energy_audit_failure(closed, 0.1, 4.0), "");

  // 8 % more heat than work: energy created, the time step named with its fraction.
  const CriticalState created = critical_state(audited_series(1.0, 1.08, 0.0), 1e-3);
  EXPECT_NEAR(created.energy_residual, -0.08, 1e-12);
  EXPECT_NEAR(created.terms.friction_heat, 1.08, 1e-12);
  const std::string c = energy_audit_failure(created, 1.0, 4.0);
  EXPECT_NE(c.find("residual of -0.08"), std::string::npos) << c;
  EXPECT_NE(c.find("friction heat is 1.0800"), std::string::npos) << c;
  EXPECT_NE(c.find("created energy, most of it seen in the friction heat"), std::string::npos) << c;
  EXPECT_NE(c.find("1/4 of a contact duration"), std::string::npos) << c;

  // Kinetic energy that grows without work: the largest term on the outflow side.
  const CriticalState heated = critical_state(audited_series(1.0, 0.5, 0.9), 1e-3);
  EXPECT_NE(energy_audit_failure(heated, 1.0, 4.0).find("seen in the change of kinetic energy"), std::string::npos);

  // Work that vanishes: the other side.
  const CriticalState lost = critical_state(audited_series(1.0, 0.9, 0.0), 1e-3);
  EXPECT_NE(energy_audit_failure(lost, 1.0, 4.0).find("went missing"), std::string::npos);
}

// Each replicate: n indices in blocks of b consecutive ones, each block starting in
// [0, n - b] (the last cut), every start about equally often; one seed, one sequence.
TEST(MovingBlockBootstrap, ReplicatesAreCutBlocksOfUniformStarts) {
  const std::size_t n = 10, b = 3, replicates = 4000;
  gouge::stats::MovingBlockBootstrap bootstrap(n, b, 7), again(n, b, 7), other(n, b, 8);
  std::vector<double> starts(n - b + 1, 0.0);
  bool differs = false;
  for (std::size_t r = 0; r < replicates; ++r) {
    const std::vector<std::size_t> chosen = bootstrap.next();
    ASSERT_EQ(chosen.size(), n);
    EXPECT_EQ(again.next(), chosen);
    differs = differs || other.next() != chosen;
    for (std::size_t k = 0; k < n; k += b) {
      ASSERT_LE(chosen[k], n - b);
      starts[chosen[k]] += 1;
      for (std::size_t i = k + 1; i < std::min(n, k + b); ++i) EXPECT_EQ(chosen[i], chosen[i - 1] + 1);
    }
  }
  EXPECT_TRUE(differs);
  // 4 blocks per replicate, 16000 starts over 8 values: 2000 each, binomial sd 42.
  for (const double count : starts) EXPECT_NEAR(count, 2000, 200);
}

TEST(MovingBlockBootstrap, TheBlockIsClampedToTheItems) {
  gouge::stats::MovingBlockBootstrap whole(5, 50, 1), single(5, 0, 1);
  EXPECT_EQ(whole.block(), 5u);
  EXPECT_EQ(whole.next(), (std::vector<std::size_t>{0, 1, 2, 3, 4}));
  EXPECT_EQ(single.block(), 1u);
  EXPECT_THROW(gouge::stats::MovingBlockBootstrap(0, 1, 1), std::invalid_argument);
}

}  // namespace
