#pragma once
// The calibration's round trips (docs/coupling.md, "Round trip"; DESIGN.md, "Round trips
// without an inverse crime"): a truth the fit does not share → the observation operator
// → DEM-like noise → calibrate() → how often its intervals hold the truth. Helpers of
// tests/coupling/physics_calibration.cpp.
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "coupling/calibration.hpp"

namespace gouge::coupling::round_trip {

// The cell of every round trip: a layer 30 high under p0 = 1e-3 sheared to γ = 0.6, one
// profile window over γ ∈ [0.3, 0.6] with a Gaussian kernel of width 1, bins two widths
// apart (as calibration_data() keeps them).
CalibrationData cell();

// The fit as a real calibration runs it: calibrate()'s defaults, with ν held at the truth
// as an elastic probe would give it, no profile likelihood, quiet.
CalibrationSettings fit_settings(double poisson_ratio);

// The truth's forward settings at `refinement` times the fit's default cells and
// `step_refinement` times its default steps.
ForwardSettings truth_settings(unsigned int refinement, unsigned int step_refinement);

enum class Noise {
  // μ*(γ), Δh(γ): AR(1) in time of the DEM's correlation time (τ = 15 samples, σ = 0.02)
  // sampled 1000 times per unit strain and binned by bin_curve(), which estimates the
  // errors from the series, as for a run. Profiles: independent between bins, of exactly
  // the stated errors (σ_v = 0.03, σ_spin = σ_W = 0.05).
  independent_profiles,
  // The series as above. Profiles as cg makes them: 240 snapshots, each a white noise
  // smoothed by the DEM's kernel (correlated across bins: exp(−d²/4w²), 0.37 for the bins
  // 2w apart), AR(1) from snapshot to snapshot (τ = 5 snapshots); the data are the mean
  // over the snapshots and their errors the batch means' over 12 batches of 20 snapshots
  // (longer than 2τ), scaled so that the true error of the mean is the stated one.
  correlated_estimated,
};

// The observed data of a truth (its μ*, Δh and window on the cell's bins) with one draw of
// noise.
CalibrationData observed(const ForwardResult& truth, Noise noise, std::mt19937_64& random);

struct Coverage {
  // cases, covered, within_three: over the converged draws not flagged as a model misfit
  // (those the calibration itself reports as not following their data); all_*: over
  // every converged draw.
  int draws = 0, failed = 0, cases = 0, covered = 0, within_three = 0;
  int flagged = 0, all_cases = 0, all_covered = 0;
  double birge_sum = 0;
  std::vector<std::string> first_draw;  // the identified parameters of draw 0, printed
  std::vector<double> seconds;          // wall time of each converged draw's calibration
  std::vector<unsigned int> solves;     // its forward solves
  double fraction() const { return cases > 0 ? static_cast<double>(covered) / cases : 0.0; }
  double within_three_fraction() const { return cases > 0 ? static_cast<double>(within_three) / cases : 0.0; }
  double mean_birge() const { return draws - failed > 0 ? birge_sum / (draws - failed) : 0.0; }
  // Whether the count of covered cases lies within 3 binomial standard deviations of
  // 68 % of the cases: |k − 0.68 n| ≤ 3 √(n 0.68 0.32).
  bool within_binomial_band() const;
};

// The draws per truth: GOUGE_ROUND_TRIP_DRAWS where set (at least 1), else `fallback`.
int draws_from_environment(int fallback);

// `draws` round trips of one truth, each with its own noise (seeded by `seed` + draw), run
// on every core; the identified parameters in `compared` (those whose meaning the truth
// shares) are scored against `truth`.
Coverage run(const std::string& name, const ForwardResult& truth, const MaterialParameters& truth_parameters,
             const std::vector<Parameter>& compared, Noise noise, int draws, unsigned int seed,
             const CalibrationSettings& settings);

}  // namespace gouge::coupling::round_trip
