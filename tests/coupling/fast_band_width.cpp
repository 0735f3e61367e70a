// Band widths (coupling/band_width.hpp) on closed-form profiles: an erf of known width
// gives each definition its closed form for a Gaussian strain rate, uniform shear gives
// "no localisation", and so does a band wider than half the layer.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "coupling/band_width.hpp"

namespace gouge::coupling {
namespace {

// u = (v0) erf((y - c)/(√2 s)) on [0, h], `bins` bin centres, with optional noise.
VelocityProfile erf_profile(double s, double c, double h = 80, int bins = 200, double noise = 0, unsigned seed = 1) {
  VelocityProfile p;
  std::mt19937_64 random(seed);
  std::normal_distribution<double> normal(0.0, noise > 0 ? noise : 1.0);
  for (int i = 0; i < bins; ++i) {
    const double y = (i + 0.5) * h / bins;
    p.y.push_back(y);
    p.velocity.push_back(1e-3 * std::erf((y - c) / (std::sqrt(2.0) * s)) + (noise > 0 ? normal(random) : 0.0));
    if (noise > 0) p.error.push_back(noise);
  }
  return p;
}

TEST(CouplingBandWidth, EachDefinitionHasItsClosedFormOnAnErfBand) {
  const double s = 3, c = 37;
  const BandWidths w = measure_band_widths(erf_profile(s, c));
  EXPECT_TRUE(w.localised) << w.verdict;
  EXPECT_NEAR(w.erf_fit, 2 * std::sqrt(2 * std::log(2.0)) * s, 1e-4 * s);
  EXPECT_NEAR(w.centre, c, 1e-4);
  // Central differences and linear interpolation on bins of 0.4 = 0.13 s: within 2 %.
  EXPECT_NEAR(w.fwhm, 2.3548 * s, 0.02 * 2.3548 * s);
  EXPECT_NEAR(w.interquantile, 2 * 1.28155 * s, 0.02 * 2.5631 * s);
  EXPECT_NEAR(w.integral, std::sqrt(2 * std::acos(-1.0)) * s, 0.02 * 2.5066 * s);
  EXPECT_EQ(w.bins, 200);
}

TEST(CouplingBandWidth, NoisyBandIsFoundWithinItsNoise) {
  const double s = 4;
  const BandWidths w = measure_band_widths(erf_profile(s, 50, 80, 200, 2e-5, 3));
  EXPECT_TRUE(w.localised) << w.verdict;
  EXPECT_NEAR(w.erf_fit, 2.3548 * s, 0.05 * 2.3548 * s);
  EXPECT_NEAR(w.chi2_erf, 196, 3 * std::sqrt(2 * 196.0)) << "χ² of the right model: degrees of freedom ± 3σ";
}

TEST(CouplingBandWidth, UniformShearIsNoLocalisation) {
  VelocityProfile p;
  std::mt19937_64 random(5);
  std::normal_distribution<double> normal(0.0, 2e-5);
  for (int i = 0; i < 200; ++i) {
    const double y = (i + 0.5) * 0.4;
    p.y.push_back(y);
    p.velocity.push_back(-1e-3 + 2e-3 * y / 80 + normal(random));
    p.error.push_back(2e-5);
  }
  const BandWidths w = measure_band_widths(p);
  EXPECT_FALSE(w.localised) << w.verdict;
  EXPECT_NE(w.verdict.find("no localisation"), std::string::npos) << w.verdict;
  // Without the errors, estimated from the residuals: the same verdict.
  p.error.clear();
  EXPECT_FALSE(measure_band_widths(p).localised);
}

TEST(CouplingBandWidth, NoiseAloneIsNoLocalisation) {
  // A layer at rest: the best erf catches some step of the noise, narrow but not
  // significant against a straight line.
  for (unsigned seed = 1; seed <= 5; ++seed) {
    VelocityProfile p = erf_profile(3, 40, 80, 200, 2e-5, seed);
    for (std::size_t i = 0; i < p.y.size(); ++i)  // keep the noise, remove the band
      p.velocity[i] -= 1e-3 * std::erf((p.y[i] - 40) / (std::sqrt(2.0) * 3));
    const BandWidths w = measure_band_widths(p);
    EXPECT_FALSE(w.localised) << "seed " << seed << ": " << w.verdict;
    EXPECT_NE(w.verdict.find("no better than uniform shear"), std::string::npos) << w.verdict;
  }
}

TEST(CouplingBandWidth, ABandWiderThanHalfTheLayerIsNoLocalisation) {
  const BandWidths w = measure_band_widths(erf_profile(25, 40, 80, 200, 1e-6));
  EXPECT_FALSE(w.localised) << w.verdict;
  EXPECT_NE(w.verdict.find("half the layer"), std::string::npos) << w.verdict;
  EXPECT_NEAR(w.erf_fit, 2.3548 * 25, 0.05 * 2.3548 * 25);
}

TEST(CouplingBandWidth, RefusesTooFewBinsOrUnsortedY) {
  EXPECT_THROW(measure_band_widths(erf_profile(1, 2, 5, 5)), std::invalid_argument);
  VelocityProfile p = erf_profile(3, 40);
  std::swap(p.y[3], p.y[4]);
  EXPECT_THROW(measure_band_widths(p), std::invalid_argument);
}

}  // namespace
}  // namespace gouge::coupling
