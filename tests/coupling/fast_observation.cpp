// The observation operator on closed forms (docs/coupling.md, "gouge compare"): a
// constant stays constant, a linear profile is exact away from the walls, an erf band
// of width s seen through a Gaussian kernel of width w is the erf of width √(s² + w²),
// the layers' mid-planes are aligned, the strain window picks and weights the FE steps.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <vector>

#include "coupling/observation.hpp"
#include "homogenization/kernel.hpp"

namespace gouge::coupling {
namespace {

using homogenization::Kernel;
using homogenization::KernelType;

std::vector<double> bins(double lo, double hi, int n) {
  std::vector<double> y;
  for (int k = 0; k < n; ++k) y.push_back(lo + (k + 0.5) * (hi - lo) / n);
  return y;
}

TEST(Observation, GaussLevelsAreRecognised) {
  const auto y = gauss_levels(10, 3, 5.0);
  ASSERT_EQ(y.size(), 30u);
  const LevelLayout l = recognise_levels(y, 5.0);
  EXPECT_TRUE(l.gauss_cells);
  EXPECT_EQ(l.cells, 10u);
  EXPECT_EQ(l.points_per_cell, 3u);
  // Q2's 3-point rule: the first level is 0.5 − √(3/5)/2 of the first cell.
  EXPECT_NEAR(y[0], 0.5 * (0.5 - 0.5 * std::sqrt(0.6)), 1e-14);
  std::vector<double> irregular = {0.1, 0.5, 1.7, 2.0, 4.9};
  EXPECT_FALSE(recognise_levels(irregular, 5.0).gauss_cells);
}

TEST(Observation, ConstantStaysConstant) {
  const double H = 20;
  for (const KernelType type : {KernelType::gaussian, KernelType::lucy, KernelType::heaviside}) {
    const Kernel kernel(type, 1.0);
    const LayerMap map = LayerMap::aligned_mid_planes(H, 0.0, H);
    for (const auto& levels : {gauss_levels(20, 3, H), std::vector<double>{0.3, 2, 5, 11, 13, 19.5}}) {
      const ObservationOperator op(kernel, map, levels, bins(-4, H + 4, 120));
      const std::vector<double> f(levels.size(), 2.5);
      const auto renormalised = op.apply(f, KernelNormalisation::renormalised);
      const auto plain = op.apply(f, KernelNormalisation::plain);
      const auto y = bins(-4, H + 4, 120);
      for (std::size_t b = 0; b < y.size(); ++b) {
        if (std::isfinite(renormalised[b])) {
          EXPECT_NEAR(renormalised[b], 2.5, 1e-12);
        }
        if (y[b] > kernel.support_1d() && y[b] < H - kernel.support_1d()) {
          EXPECT_NEAR(plain[b], 2.5, 1e-9) << "interior bin " << y[b];
          EXPECT_NEAR(op.layer_weight()[b], 1.0, 1e-9);
        }
      }
    }
  }
}

TEST(Observation, PlainKernelSeesHalfTheLayerAtTheWall) {
  const double H = 20;
  const Kernel kernel(KernelType::gaussian, 1.0);
  const std::vector<double> levels = gauss_levels(40, 3, H);
  const ObservationOperator op(kernel, LayerMap{H, 0}, levels, {0.0, H});
  const auto plain = op.apply(std::vector<double>(levels.size(), 1.0), KernelNormalisation::plain);
  EXPECT_NEAR(plain[0], 0.5, 1e-9);  // the kernel is symmetric: half of it lies inside
  EXPECT_NEAR(plain[1], 0.5, 1e-9);
}

TEST(Observation, LinearProfileIsExactAwayFromTheWalls) {
  const double H = 24;
  for (const KernelType type : {KernelType::gaussian, KernelType::lucy, KernelType::heaviside}) {
    const Kernel kernel(type, 1.3);
    // The DEM's walls at 1 and 24.6: the FE layer [0, 24] is centred on 12.8.
    const LayerMap map = LayerMap::aligned_mid_planes(H, 1.0, 24.6);
    EXPECT_NEAR(map.offset, 0.8, 1e-14);
    const std::vector<double> levels = gauss_levels(24, 3, H);
    std::vector<double> f;
    for (const double y : levels) f.push_back(0.3 - 0.05 * y);
    const auto y = bins(-3, 28, 100);
    const ObservationOperator op(kernel, map, levels, y);
    const auto obs = op.apply(f, KernelNormalisation::renormalised);
    for (std::size_t b = 0; b < y.size(); ++b) {
      const double fe_y = y[b] - map.offset;
      if (fe_y > kernel.support_1d() && fe_y < H - kernel.support_1d()) {
        EXPECT_NEAR(obs[b], 0.3 - 0.05 * fe_y, 1e-11) << kernel_name(type) << " at " << y[b];
      }
    }
  }
}

TEST(Observation, ErfBandThroughAGaussianIsTheWiderErf) {
  // u = erf((y − y_c)/(√2 s)) convolved with a Gaussian of standard deviation w is
  // erf((y − y_c)/(√2 √(s² + w²))). Cutoff 6 w so that the truncation (e^-18) is nil.
  const double H = 60, s = 2.0, w = 1.0, yc = 31.0;
  const Kernel kernel(KernelType::gaussian, w, 6.0);
  const std::vector<double> levels = gauss_levels(60, 3, H);
  std::vector<double> f;
  for (const double y : levels) f.push_back(std::erf((y - yc) / (std::sqrt(2.0) * s)));
  const auto y = bins(0, H, 240);
  const ObservationOperator op(kernel, LayerMap{H, 0}, levels, y);
  const auto obs = op.apply(f, KernelNormalisation::renormalised);
  const double wide = std::sqrt(s * s + w * w);
  double worst = 0;
  for (std::size_t b = 0; b < y.size(); ++b)
    if (y[b] > 6 * w && y[b] < H - 6 * w)
      worst = std::max(worst, std::abs(obs[b] - std::erf((y[b] - yc) / (std::sqrt(2.0) * wide))));
  EXPECT_LT(worst, 1e-6);
  // The unsmoothed erf is far from it: the test can tell the widths apart.
  double unsmoothed = 0;
  for (std::size_t b = 0; b < y.size(); ++b)
    unsmoothed = std::max(unsmoothed, std::abs(std::erf((y[b] - yc) / (std::sqrt(2.0) * s)) -
                                               std::erf((y[b] - yc) / (std::sqrt(2.0) * wide))));
  EXPECT_GT(unsmoothed, 0.05);
}

TEST(Observation, StrainWindowPicksAndWeightsTheSteps) {
  std::vector<double> gamma;
  for (int k = 0; k <= 10; ++k) gamma.push_back(0.1 * k);
  // Snapshots on the steps: a plain mean of steps 3 … 7.
  const StrainWindowAverage on = strain_window_average(gamma, {0.3, 0.4, 0.5, 0.6, 0.7});
  EXPECT_TRUE(on.coincide);
  EXPECT_EQ(on.steps, (std::vector<std::size_t>{3, 4, 5, 6, 7}));
  for (std::size_t k = 0; k < gamma.size(); ++k) EXPECT_NEAR(on.weights[k], k >= 3 && k <= 7 ? 0.2 : 0.0, 1e-12);
  // Between the steps: linear interpolation, each snapshot weight 1/2.
  const StrainWindowAverage off = strain_window_average(gamma, {0.35, 0.45});
  EXPECT_FALSE(off.coincide);
  EXPECT_EQ(off.steps, (std::vector<std::size_t>{4}));
  EXPECT_NEAR(off.weights[3], 0.25, 1e-12);
  EXPECT_NEAR(off.weights[4], 0.5, 1e-12);
  EXPECT_NEAR(off.weights[5], 0.25, 1e-12);
  // Below the first shear step: step 1 (the pressure step has no rates).
  const StrainWindowAverage low = strain_window_average(gamma, {0.05});
  EXPECT_NEAR(low.weights[1], 1.0, 1e-12);
  EXPECT_EQ(low.weights[0], 0.0);
  EXPECT_THROW(strain_window_average(gamma, {0.5, 1.2}), std::invalid_argument);
  // A thousandth of a step past the last is on it; two thousandths are beyond.
  EXPECT_NEAR(strain_window_average(gamma, {1.0 + 0.9e-4}).weights[10], 1.0, 1e-12);
  EXPECT_THROW(strain_window_average(gamma, {1.0 + 2e-4}), std::invalid_argument);
  // The average itself.
  std::vector<std::vector<double>> profiles;
  for (const double g : gamma) profiles.push_back({g, 2 * g});
  const auto mean = weighted_average(profiles, on.weights);
  EXPECT_NEAR(mean[0], 0.5, 1e-12);
  EXPECT_NEAR(mean[1], 1.0, 1e-12);
}

}  // namespace
}  // namespace gouge::coupling
