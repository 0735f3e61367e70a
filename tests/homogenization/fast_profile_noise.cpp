// The error of a time-averaged profile (homogenization/profile_noise.hpp) against
// closed forms: for independent snapshots it is the standard error of the mean, and
// for an AR(1) series with coefficient ρ the integrated correlation time is
// (1 + ρ)/(1 − ρ) and the error of the mean σ √((1 + ρ)/((1 − ρ) N)), which a bootstrap
// that treats the snapshots as independent would understate by that factor's root.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "cg_helpers.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/profile_noise.hpp"

namespace gouge::homogenization {
namespace {

// One bin holding a rigidly translating material: u_x = the series' value exactly.
FieldSums translating_bin(double vx) {
  FieldSums s(1);
  double* v = s.at(0);
  v[s_area] = 0.8;
  v[s_mass] = 1.0;
  v[s_px] = vx;
  v[s_mvxx] = vx * vx;
  return s;
}

std::vector<double> ar1(std::size_t n, double rho, std::uint64_t seed) {
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, std::sqrt(1 - rho * rho));  // unit stationary variance
  std::vector<double> x(n);
  double v = 0;
  for (std::size_t k = 0; k < n; ++k) x[k] = v = rho * v + normal(random);
  return x;
}

TEST(ProfileNoise, CorrelationTimeOfAnAr1SeriesIsItsClosedForm) {
  for (const double rho : {0.0, 0.5, 0.8}) {
    const double expected = (1 + rho) / (1 - rho);
    // Sokal's estimate has a relative spread of about √(2(2M+1)/N) with M ≈ 5τ: 10 % here.
    const double tau = stats::integrated_correlation_time(ar1(20000, rho, 7));
    EXPECT_NEAR(tau, expected, 0.3 * expected) << "rho " << rho;
  }
  EXPECT_TRUE(std::isnan(stats::integrated_correlation_time({1.0, 1.0, 1.0, 1.0})));
}

TEST(ProfileNoise, IndependentSnapshotsGiveTheStandardErrorOfTheMean) {
  const std::vector<double> v = ar1(400, 0.0, 3);
  std::vector<FieldSums> sums;
  double mean = 0, square = 0;
  for (double x : v) {
    sums.push_back(translating_bin(x));
    mean += x;
    square += x * x;
  }
  const double n = static_cast<double>(v.size());
  mean /= n;
  const double sem = std::sqrt((square / n - mean * mean) / (n - 1));
  const ProfileNoise noise = profile_noise(sums, 1000);
  EXPECT_LE(noise.block_length[static_cast<std::size_t>(Field::velocity_x)], 3u);
  // Monte-Carlo spread of the bootstrap with 1000 replicates: about 2 %.
  EXPECT_NEAR(noise.standard_error[Field::velocity_x][0], sem, 0.1 * sem);
  EXPECT_NEAR(noise.correlation_time[static_cast<std::size_t>(Field::velocity_x)], 1.0, 0.3);
}

TEST(ProfileNoise, CorrelatedSnapshotsGetBlocksLongerThanTheirCorrelation) {
  const double rho = 0.8, tau = (1 + rho) / (1 - rho);  // 9 snapshots
  const std::size_t n = 20000;
  std::vector<FieldSums> sums;
  for (double x : ar1(n, rho, 11)) sums.push_back(translating_bin(x));
  const ProfileNoise noise = profile_noise(sums, 400);
  EXPECT_GE(noise.block_length[static_cast<std::size_t>(Field::velocity_x)], static_cast<std::size_t>(1.4 * tau));
  const double expected = std::sqrt(tau / static_cast<double>(n));  // σ = 1
  EXPECT_NEAR(noise.standard_error[Field::velocity_x][0], expected, 0.2 * expected);
  // Blocks of one snapshot (treating them as independent) understate it by √τ = 3.
  const ProfileNoise naive = profile_noise(sums, 400, 1, 1);
  EXPECT_LT(naive.standard_error[Field::velocity_x][0], 0.5 * expected);
}

TEST(ProfileNoise, CoarseGrainWritesAnErrorForEveryProfileBin) {
  dem::Snapshot a = testing::random_packing(20, 10, 60, 3);
  testing::add_neighbour_contacts(a, 20, 1.2, 1e-3, 0);
  std::vector<dem::Snapshot> snapshots;
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.0, 1e-3);
  for (int k = 0; k < 30; ++k) {
    dem::Snapshot s = a;
    const double drift = normal(random);
    for (double& v : s.vx) v = drift;
    snapshots.push_back(s);
  }
  CoarseGrainOptions o;
  o.per_snapshot = false;
  std::vector<std::size_t> all(snapshots.size());
  for (std::size_t k = 0; k < all.size(); ++k) all[k] = k;
  const CoarseGrainResult r = coarse_grain(snapshots, all, 20, 1.0, o);
  ASSERT_TRUE(r.has_profile_noise);
  const auto& se = r.profile_noise.standard_error[Field::velocity_x];
  ASSERT_EQ(se.size(), r.profile.size());
  // Where there is material the profile's u_x is the snapshot's drift: its error is the
  // drift's standard error of the mean, 1e-3/√30 ≈ 1.8e-4 (within the bootstrap's spread).
  const auto& rho = r.profile_mean[Field::density];
  for (std::size_t b = 0; b < se.size(); ++b)
    if (rho[b] > 0.5) {
      EXPECT_NEAR(se[b], 1e-3 / std::sqrt(30.0), 0.6e-4) << b;
    }
  o.bootstrap_replicates = 0;
  EXPECT_FALSE(coarse_grain(snapshots, all, 20, 1.0, o).has_profile_noise);
}

}  // namespace
}  // namespace gouge::homogenization
