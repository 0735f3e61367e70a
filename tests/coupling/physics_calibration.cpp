// The calibration's round trip (docs/coupling.md, "Round trip"): known parameters →
// the column → the observation operator → noise with the DEM's correlation →
// `calibrate()` recovers them within their reported intervals. Over 20 noise draws the
// 68 % intervals of the identified parameters must cover the truth in roughly 68 % of
// the cases; the count is printed (measured: 79 of 120, 66 %; 113 within 3σ). The data
// are made with the same column, cells, steps and observation operator as the fit (an
// inverse crime): this tests only the calibration of the intervals against the stated
// noise, and cannot detect errors of the model or its discretisation; model adequacy is
// what the transfer test (docs/coupling.md, "Transfer test") and issue 26's open round
// trips against a finer or different truth address. Also the
// zero-stiffness mode of the perfectly plastic column at exactly ψ = 0 over a grid of
// materials of the quick cell (the reason for the calibration's least ψ, 0.01°).
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "coupling/calibration.hpp"

namespace gouge::coupling {
namespace {

MaterialParameters truth() {
  MaterialParameters m;
  m.shear_modulus = 0.05;
  m.poisson_ratio = 0.25;
  m.coupling_modulus = 0.05;
  m.internal_length = 1.5;
  m.friction_angle = 24;
  m.residual_friction_angle = 18;
  m.friction_hardening = -0.3;
  m.dilatancy_angle = 3;
  return m;
}

// A DEM-like data set of a cell of height 30 sheared to γ = 0.6: the column's μ*(γ) and
// Δh(γ) sampled 1000 times per unit strain with AR(1) noise of integrated correlation
// time τ = 15 samples (the quick scene's μ* has 16), binned as a run's series are; one
// profile window over γ ∈ [0.3, 0.6] observed at bins two kernel widths apart with
// independent noise of the stated errors.
struct Synthetic {
  CalibrationData data;
  CalibrationSettings settings;
};

Synthetic synthetic(const MaterialParameters& m, std::mt19937_64& random) {
  Synthetic s;
  CalibrationData& d = s.data;
  d.cell_length = 30;
  d.pressure = 1e-3;
  d.shear_velocity = 1e-4;
  d.mean_radius = 1;
  d.initial_gap = 30;
  d.strain_max = 0.6;
  s.settings.cells = 8;
  s.settings.degree = 2;
  s.settings.steps = 30;
  s.settings.profile_points = 0;
  s.settings.verbose = false;
  // ν as an elastic probe would give it (the round trip of the probe-less case, ν free,
  // is not yet within its intervals: docs/coupling.md, "Round trip").
  s.settings.hold = {{Parameter::poisson_ratio, m.poisson_ratio}};
  ProfileObservation o;
  o.strain_from = 0.3;
  o.strain_to = 0.6;
  o.gap = d.initial_gap;
  o.mid_plane = 0.5 * d.initial_gap;
  o.kernel_width = 1;
  o.kernel_cutoff = 3;
  for (double y = 0.5; y < d.initial_gap; y += 2) o.y.push_back(y);
  d.profiles.push_back(o);
  const ForwardResult r = simulate(m, forward_settings(d, s.settings));
  if (!r.converged) throw std::runtime_error("the truth does not converge: " + r.failure);

  std::normal_distribution<double> normal;
  const double tau = 15, a = (tau - 1) / (tau + 1);  // τ_int = (1 + a)/(1 − a)
  auto series = [&](const std::vector<double>& model, const double sigma) {
    std::vector<double> strain, value;
    double noise = sigma * normal(random);
    for (int k = 1; k <= 600; ++k) {
      const double g = k / 1000.0;
      const auto it = std::lower_bound(r.strain.begin(), r.strain.end(), g);
      const std::size_t j = std::min<std::size_t>(it - r.strain.begin(), r.strain.size() - 1);
      const double lo = j == 0 ? 0.0 : r.strain[j - 1], vlo = j == 0 ? 0.0 : model[j - 1];
      const double t = (g - lo) / (r.strain[j] - lo);
      noise = a * noise + std::sqrt(1 - a * a) * sigma * normal(random);
      strain.push_back(g);
      value.push_back((1 - t) * vlo + t * model[j] + noise);
    }
    return bin_curve(strain, value, 0.02, d.strain_max, 0.3);
  };
  d.mu = series(r.mu, 0.02);
  d.dilation = series(r.dilation, 0.02);
  d.dilation_fit_to = d.strain_max;
  d.critical_state_from = 0.3;
  d.mu_s = r.mu.back();
  d.mu_s_err = 0.005;
  ProfileObservation& p = d.profiles.front();
  const WindowProfiles& w = r.windows.front();
  const std::vector<double> v = observe(w, w.velocity, p), sp = observe(w, w.spin, p),
                            c = observe(w, w.cosserat_rotation, p);
  for (std::size_t b = 0; b < p.y.size(); ++b) {
    p.velocity.push_back(v[b] + 0.03 * normal(random));
    p.velocity_err.push_back(0.03);
    p.spin.push_back(sp[b] + 0.05 * normal(random));
    p.spin_err.push_back(0.05);
    p.cosserat.push_back(c[b] + 0.05 * normal(random));
    p.cosserat_err.push_back(0.05);
    p.skew_stress.push_back(NAN);
    p.skew_stress_err.push_back(NAN);
  }
  return s;
}

TEST(CalibrationRoundTrip, IntervalsCoverTheTruth) {
  const MaterialParameters m = truth();
  std::mt19937_64 random(2026);
  int covered = 0, cases = 0, within_three = 0;
  double seconds = 0;
  for (int draw = 0; draw < 20; ++draw) {
    Synthetic s = synthetic(m, random);
    const auto start = std::chrono::steady_clock::now();
    const CalibrationResult r = calibrate(s.data, s.settings);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    ASSERT_TRUE(r.converged) << "draw " << draw << ": " << r.message;
    for (std::size_t i = 0; i < parameter_count; ++i) {
      const ParameterResult& p = r.parameters[i];
      if (!p.identified) continue;
      const double t = value_of(m, static_cast<Parameter>(i));
      ++cases;
      covered += std::abs(p.value - t) <= p.error ? 1 : 0;
      within_three += std::abs(p.value - t) <= 3 * p.error ? 1 : 0;
      if (draw == 0)
        std::cout << "  " << info(static_cast<Parameter>(i)).name << ": " << p.value << " ± " << p.error << " (truth "
                  << t << ")\n";
    }
  }
  const double fraction = static_cast<double>(covered) / cases;
  std::cout << "round trip: the 68 % intervals cover the truth in " << covered << " of " << cases << " cases ("
            << fraction << "); within 3 sigma: " << within_three << "; " << seconds / 20 << " s per calibration\n";
  ASSERT_GT(cases, 40);  // at least the friction angles, softening and dilatancy identified in every draw
  // Binomial: with p = 0.68 and n ≈ 100, one standard deviation is 0.05; allow 3 of them.
  EXPECT_GT(fraction, 0.53);
  EXPECT_LT(fraction, 0.83);
  // The tails are heavier than a Gaussian's (the peak and the softening trade against each
  // other nonlinearly): measured 113 of 120 within 3σ (the header; docs/coupling.md).
  EXPECT_GE(within_three, 0.9 * cases);
}

// G of the quick cell's probe, ν, ℓ and φ over the ranges calibrations reach: at exactly
// ψ = 0 the column's velocity leaves the plates' in some (printed: 15 of 24 at
// 2026-12-23), at ψ = 0.01° in none.
TEST(ForwardModelGrid, ZeroDilatancyHasAZeroStiffnessModeAndTheLeastCalibratedOneNot) {
  int failed_at_zero = 0, failed_at_least = 0, sets = 0;
  for (const double phi : {10.0, 16.0, 23.0})
    for (const double length : {0.3, 0.5, 1.6, 5.0})
      for (const double nu : {0.25, 0.425}) {
        MaterialParameters m;
        m.shear_modulus = m.coupling_modulus = 0.0409;
        m.poisson_ratio = nu;
        m.internal_length = length;
        m.friction_angle = m.residual_friction_angle = phi;
        ForwardSettings s;
        s.height = 46.97;
        s.pressure = 1e-3;
        s.strain_max = 2;
        s.steps = 50;
        s.cells = 16;
        s.windows = {{1.0175, 2.0004}};
        m.dilatancy_angle = 0;
        failed_at_zero += simulate(m, s).converged ? 0 : 1;
        m.dilatancy_angle = 0.01;
        const ForwardResult least = simulate(m, s);
        failed_at_least += least.converged ? 0 : 1;
        EXPECT_TRUE(least.converged) << "phi " << phi << ", l " << length << ", nu " << nu << ": " << least.failure;
        ++sets;
      }
  std::cout << "zero-stiffness mode: " << failed_at_zero << " of " << sets << " sets at psi = 0, " << failed_at_least
            << " at psi = 0.01 degrees" << std::endl;
  EXPECT_GT(failed_at_zero, 0);
}

}  // namespace
}  // namespace gouge::coupling
