// Half-maximum band width against closed-form profiles.
#include "continuum/band_width.hpp"

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge::continuum;

TEST(BandWidth, GaussianProfile) {
  // FWHM of a Gaussian = 2 sqrt(2 ln 2) s; with 401 samples the linear
  // interpolation error of each crossing is below 1e-4.
  const double s = 0.05, y0 = 0.4;
  std::vector<double> y, f;
  for (int i = 0; i <= 400; ++i) {
    y.push_back(i / 400.0);
    f.push_back(3.0 + std::exp(-0.5 * std::pow((y.back() - y0) / s, 2)));
  }
  const auto b = half_maximum_width(y, f);
  EXPECT_NEAR(b.width, 2 * std::sqrt(2 * std::log(2.0)) * s, 2e-4);
  EXPECT_NEAR(b.centre, y0, 1e-12);
  EXPECT_FALSE(b.touches_boundary);
}

TEST(BandWidth, TriangleIsExactWithLinearInterpolation) {
  const std::vector<double> y = {0.0, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6};
  const std::vector<double> f = {0.0, 0.0, 1.0, 2.0, 1.0, 0.0, 0.0};
  const auto b = half_maximum_width(y, f);
  EXPECT_NEAR(b.width, 0.2, 1e-15);
  EXPECT_NEAR(b.y_left, 0.2, 1e-15);
}

TEST(BandWidth, FlatAndBoundaryProfiles) {
  const std::vector<double> y = {0.0, 0.5, 1.0};
  EXPECT_EQ(half_maximum_width(y, {1.0, 1.0, 1.0}).width, 0.0);
  const auto b = half_maximum_width(y, {2.0, 1.0, 0.0});
  EXPECT_TRUE(b.touches_boundary);
  EXPECT_NEAR(b.width, 0.5, 1e-15);
  EXPECT_THROW(half_maximum_width({0.0, 1.0}, {1.0, 2.0}), std::invalid_argument);
}
