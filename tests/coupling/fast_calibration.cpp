// The calibration's building blocks on closed forms: York's errors-in-variables line,
// the binned curves' errors, the forward model's elastic limit and its height under p0,
// its refusal of a non-unique rate problem, the bending check's couple-curvature line, and
// the reading of a profile likelihood.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "coupling/calibration.hpp"

namespace gouge::coupling {
namespace {

TEST(YorkSlope, WithoutXErrorsIsTheWeightedLeastSquaresSlope) {
  const std::vector<double> x{0, 1, 2, 3, 4}, y{1.1, 2.9, 5.2, 6.8, 9.1}, sy{0.1, 0.2, 0.1, 0.3, 0.1};
  const std::vector<double> sx(5, 0.0);
  double sw = 0, swx = 0, swy = 0, swxx = 0, swxy = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    const double w = 1 / (sy[i] * sy[i]);
    sw += w, swx += w * x[i], swy += w * y[i], swxx += w * x[i] * x[i], swxy += w * x[i] * y[i];
  }
  const double det = sw * swxx - swx * swx;
  const Measured m = york_slope(x, sx, y, sy);
  EXPECT_NEAR(m.value, (sw * swxy - swx * swy) / det, 1e-12);
  EXPECT_NEAR(m.error, std::sqrt(sw / det), 1e-12);
}

TEST(YorkSlope, IsSymmetricInItsVariablesAndRecoversANoisyLine) {
  // Errors on both: fitting x against y gives 1/b (York's line is symmetric), and a line
  // of slope 2 with noise on both coordinates is recovered within 3 standard errors.
  std::mt19937_64 random(7);
  std::normal_distribution<double> normal;
  std::vector<double> x, sx, y, sy;
  for (int i = 0; i < 200; ++i) {
    const double t = i / 20.0;
    x.push_back(t + 0.2 * normal(random));
    sx.push_back(0.2);
    y.push_back(1 + 2 * t + 0.3 * normal(random));
    sy.push_back(0.3);
  }
  const Measured forward = york_slope(x, sx, y, sy), backward = york_slope(y, sy, x, sx);
  EXPECT_NEAR(forward.value * backward.value, 1.0, 1e-9);
  EXPECT_NEAR(forward.value, 2.0, 3 * forward.error);
  EXPECT_LT(forward.error, 0.05);
  EXPECT_GT(forward.error, 0.005);
}

TEST(BinnedCurve, WhiteNoiseBinsHaveErrorSigmaOverRootN) {
  // Independent samples (τ = 1): the bin mean's error is σ/√n with σ the stationary scatter.
  std::mt19937_64 random(3);
  std::normal_distribution<double> normal;
  std::vector<double> strain, value;
  for (int k = 1; k <= 4000; ++k) {
    strain.push_back(k / 1000.0);
    value.push_back(0.5 + 0.1 * normal(random));
  }
  const BinnedCurve c = bin_curve(strain, value, 0.04, 4.0, 1.0);
  ASSERT_EQ(c.strain.size(), 100u);
  EXPECT_NEAR(c.correlation_time, 1.0, 0.3);
  EXPECT_NEAR(c.fluctuation, 0.1, 0.005);
  for (const double e : c.error) EXPECT_NEAR(e, 0.1 * std::sqrt(std::max(1.0, c.correlation_time) / 40), 0.003);
  // The bins' scatter about 0.5 is their error (χ² per bin near 1).
  double chi2 = 0;
  for (std::size_t i = 0; i < c.value.size(); ++i) chi2 += std::pow((c.value[i] - 0.5) / c.error[i], 2);
  EXPECT_NEAR(chi2 / c.value.size(), 1.0, 0.35);
}

TEST(ForwardModel, ElasticLimitIsTheShearModulusOverThePressure) {
  // Far below yield (φ = 80°) the column is elastic: μ*(γ) = τ/p0 grows as G_eff γ / p0,
  // G_eff ≥ G from the rotation boundary layers (ω = 0 at the plates), and → G when the
  // layer is much thicker than the length.
  MaterialParameters m;
  m.shear_modulus = 1;
  m.coupling_modulus = 1;
  m.internal_length = 0.1;
  m.friction_angle = m.residual_friction_angle = 80;
  ForwardSettings s;
  s.height = 100;
  s.pressure = 1e-3;
  s.strain_max = 1e-5;
  s.steps = 10;
  s.cells = 40;
  const ForwardResult r = simulate(m, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const double g_eff = r.mu.back() * s.pressure / r.strain.back();
  EXPECT_NEAR(g_eff, m.shear_modulus, 0.01 * m.shear_modulus);
}

TEST(ForwardModel, TheLayerUnderThePressureHasTheGivenHeight) {
  // settings.height is the DEM's gap, already under p0: the column starts from
  // H = h / (1 − p0/M) and its elastic pressure step (ε_yy = −p0/M) ends at h; an elastic
  // shear (φ = 80°) changes no height in linear elasticity.
  MaterialParameters m;
  m.shear_modulus = 0.01;
  m.poisson_ratio = 0.3;
  m.coupling_modulus = 0.01;
  m.internal_length = 1;
  m.friction_angle = m.residual_friction_angle = 80;
  ForwardSettings s;
  s.height = 50;
  s.pressure = 1e-3;
  s.strain_max = 1e-5;
  s.steps = 4;
  s.cells = 8;
  s.windows = {{0, 1e-5}};
  const ForwardResult r = simulate(m, s);
  ASSERT_TRUE(r.converged) << r.failure;
  const double M = 2 * m.shear_modulus * (1 - m.poisson_ratio) / (1 - 2 * m.poisson_ratio);  // 0.035
  EXPECT_NEAR(unloaded_height(m, s.height, s.pressure), s.height / (1 - s.pressure / M), 1e-12 * s.height);
  EXPECT_NEAR(r.windows.front().height, s.height, 1e-9 * s.height);
  // The levels are given in the layer under p0: they fill [0, h0], not the unloaded height.
  EXPECT_EQ(r.windows.front().reference_height, s.height);
  EXPECT_LT(r.windows.front().y.back(), s.height);
  EXPECT_GT(r.windows.front().y.back(), 0.95 * s.height);
}

// At exactly ψ = 0 the perfectly plastic column on the quick cell follows a zero-stiffness
// mode (its velocity grows without limit while its residual stays zero); the forward model
// says so instead of returning it, and at the calibration's least ψ, 0.01°, it does not.
TEST(ForwardModel, SaysWhenTheRateProblemIsNotUnique) {
  MaterialParameters m;
  m.shear_modulus = m.coupling_modulus = 0.0409;
  m.poisson_ratio = 0.25;
  m.internal_length = 0.3;
  m.friction_angle = m.residual_friction_angle = 16;
  m.dilatancy_angle = 0;
  ForwardSettings s;
  s.height = 46.97;
  s.pressure = 1e-3;
  s.strain_max = 2;
  s.steps = 50;
  s.cells = 16;
  s.windows = {{1, 2}};
  const ForwardResult zero = simulate(m, s);
  EXPECT_FALSE(zero.converged);
  EXPECT_NE(zero.failure.find("not unique"), std::string::npos) << zero.failure;
  m.dilatancy_angle = 0.01;
  const ForwardResult small = simulate(m, s);
  ASSERT_TRUE(small.converged) << small.failure;
  for (const double v : small.windows.front().velocity) EXPECT_LE(std::abs(v), 1.0 + 1e-6);
}

TEST(ForwardModel, RefusesAPressureStepBeyondSmallStrain) {
  MaterialParameters m;
  m.shear_modulus = 1e-4;  // M = 3e-4 < p0
  ForwardSettings s;
  s.pressure = 1e-3;
  const ForwardResult r = simulate(m, s);
  EXPECT_FALSE(r.converged);
  EXPECT_NE(r.failure.find("small-strain"), std::string::npos) << r.failure;
}

// Couple stress exactly B times the curvature rate plus a constant, on a spin profile
// whose central differences are known: the slope is B, the mean the weighted mean.
TEST(CoupleCurvature, RecoversTheSlopeOfAnExactRelation) {
  ProfileObservation o;
  const double R0 = 0.5, B = 0.3, c = -0.02;
  for (int b = 0; b < 12; ++b) {
    const double y = 2.0 * b;
    o.y.push_back(y);
    o.spin.push_back(0.01 * y * y);  // R0 ∂_y spin = 0.02 y R0, exact in central differences
    o.spin_err.push_back(1e-9);
  }
  double weighted = 0, total = 0;
  for (int b = 0; b < 12; ++b) {
    const double curvature = 0.02 * o.y[b] * R0, err = 1e-3 * (1 + b % 3);
    o.couple_stress.push_back(c + B * curvature);
    o.couple_stress_err.push_back(err);
    if (b > 0 && b < 11) {
      weighted += o.couple_stress.back() / (err * err);
      total += 1 / (err * err);
    }
  }
  const CoupleCurvature r = couple_curvature({o}, R0);
  EXPECT_NEAR(r.slope.value, B, 1e-6);
  EXPECT_NEAR(r.mean.value, weighted / total, 1e-12);
  EXPECT_NEAR(r.mean.error, 1 / std::sqrt(total), 1e-12);
  // Without couple stress the check says so.
  o.couple_stress.clear();
  o.couple_stress_err.clear();
  const CoupleCurvature none = couple_curvature({o}, R0);
  EXPECT_TRUE(std::isnan(none.slope.value));
  EXPECT_NE(none.slope.source.find("not measured"), std::string::npos);
}

// The profile likelihood's reading (coupling::profile_shape): a parabola
// χ² = χ²₀ + L (x − x₀)²/σ² crosses χ²₀ + L at x₀ ± σ (the linear interpolation between
// grid points errs by at most the grid's curvature); a jump across a crossing, a second
// minimum, a failed refit and a value outside the interval are each reported.
TEST(ProfileShape, ReadsTheIntervalAndSaysWhenItCannotBeTrusted) {
  const double x0 = 2, sigma = 0.1, level = 4;  // level: a Birge ratio of 2
  std::vector<double> x, chi2;
  for (int k = -20; k <= 20; ++k) {
    x.push_back(x0 + 0.01 * k);
    chi2.push_back(100 + level * (x.back() - x0) * (x.back() - x0) / (sigma * sigma));
  }
  const ProfileShape smooth = profile_shape(x, chi2, 100, level);
  EXPECT_TRUE(smooth.defect.empty()) << smooth.defect;
  EXPECT_NEAR(smooth.lower, x0 - sigma, 1e-3);
  EXPECT_NEAR(smooth.upper, x0 + sigma, 1e-3);
  EXPECT_TRUE(smooth.contains(x0));
  EXPECT_FALSE(smooth.contains(x0 + 2 * sigma));
  EXPECT_FALSE(smooth.better_elsewhere);
  // The fit's χ² above the profile's minimum by more than 1: its optimum is local.
  EXPECT_TRUE(profile_shape(x, chi2, 105, level).better_elsewhere);
  // A jump of the model between two neighbours across the crossing.
  std::vector<double> jump = chi2;
  for (std::size_t k = 28; k < jump.size(); ++k) jump[k] += 2400;
  EXPECT_NE(profile_shape(x, jump, 100, level).defect.find("jumps"), std::string::npos);
  // A second minimum beyond the crossing.
  std::vector<double> twice = chi2;
  twice.back() = 100;
  EXPECT_NE(profile_shape(x, twice, 100, level).defect.find("second minimum"), std::string::npos);
  // A refit that failed.
  std::vector<double> failed = chi2;
  failed[3] = std::nan("");
  EXPECT_NE(profile_shape(x, failed, 100, level).defect.find("failed"), std::string::npos);
  // A curve that does not rise on one side leaves that side open.
  std::vector<double> flat = chi2;
  for (std::size_t k = 0; k < 20; ++k) flat[k] = 100;
  const ProfileShape open = profile_shape(x, flat, 100, level);
  EXPECT_TRUE(std::isnan(open.lower));
  EXPECT_NEAR(open.upper, x0 + sigma, 1e-3);
  EXPECT_TRUE(open.contains(0));
}

}  // namespace
}  // namespace gouge::coupling
