// The calibration's round trips (docs/coupling.md, "Round trip"; DESIGN.md, "Round trips
// without an inverse crime"): known parameters → a truth the fit does not share (a finer
// column, DEM-like correlated noise with estimated errors, a law with a feature the fit
// lacks) → the observation operator → `calibrate()` at its defaults. For the first two,
// the 68 % intervals of the identified parameters must cover the truth in 68 % of the
// cases within 3 binomial standard deviations and 90 % of them within 3σ; for the third,
// which no interval covers, the calibration must say that its model misses the data.
// Each prints its counts and mean Birge ratio (GOUGE_ROUND_TRIP_DRAWS sets the draws per
// truth: 8, 8 and 6 by default, the docs' table). The round trip before 2026-12-24 made
// its data with the fit's own 8-cell column and noise of exactly the stated errors: an
// inverse crime that tested the optimiser only. Also the zero-stiffness mode of the
// perfectly plastic column at exactly ψ = 0 over a grid of materials of the quick cell
// (the reason for the calibration's least ψ, 0.01°).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iostream>
#include <string>
#include <vector>

#include "coupling/calibration.hpp"
#include "round_trip.hpp"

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

// The parameters whose meaning every truth shares with the fit (ν is held at the truth, as
// a probe gives it; G_c follows G).
const std::vector<Parameter> shared = {Parameter::shear_modulus,      Parameter::internal_length,
                                       Parameter::friction_angle,     Parameter::residual_friction_angle,
                                       Parameter::friction_hardening, Parameter::dilatancy_angle};

// The coverage a test asserts, over the draws the calibration does not itself flag as a
// model misfit: the count within 3 binomial standard deviations of 68 % of the cases, at
// least 90 % of them within 3σ (Gaussian: 99.7 %; the tails are heavier, the peak
// friction and the softening modulus trading nonlinearly); and no more than one draw in
// eight flagged (a fit caught in a wrong minimum, or the flag's false alarm: 0.1 % for
// noise of exactly the stated errors, more where they are estimated).
void expect_coverage(const round_trip::Coverage& c, const int least_cases) {
  EXPECT_EQ(c.failed, 0);
  ASSERT_GE(c.cases, least_cases);
  EXPECT_TRUE(c.within_binomial_band()) << c.covered << " of " << c.cases << " covered";
  EXPECT_GE(c.within_three_fraction(), 0.9);
  EXPECT_LE(8 * c.flagged, c.draws);
}

// (a) A truth at a finer resolution than the fit's: 4 times its default cells and 8 times
// its default steps (64 cells, 120 steps; the step is the coarser of the two discretisations
// of μ*(γ), whose elastic rise takes less than one default step). The column is the exact
// 1D reduction of the 2D deal.II model (tests/continuum/physics_column.cpp: every profile
// equal to 2e-10), so this truth is the 2D model on a mesh 4 times finer than the fit's.
// Profiles with independent noise of the stated errors: only the resolution differs.
TEST(CalibrationRoundTrip, FinerTruthIntervalsCoverIt) {
  const MaterialParameters m = truth();
  const ForwardResult t = simulate(m, round_trip::truth_settings(4, 8));
  const int draws = round_trip::draws_from_environment(8);
  const round_trip::Coverage c = round_trip::run("finer truth", t, m, shared, round_trip::Noise::independent_profiles,
                                                 draws, 2026, round_trip::fit_settings(m.poisson_ratio));
  expect_coverage(c, 4 * draws);
}

// (b) The finer truth with DEM-like noise: profiles correlated across the bins (the kernel's
// smoothing) and in time (AR(1) over the window's snapshots), their errors estimated from
// batch means as cg's bootstrap estimates them; μ*(γ) and Δh(γ) with AR(1) noise of the
// DEM's correlation time, their errors estimated by bin_curve() from the series.
TEST(CalibrationRoundTrip, CorrelatedNoiseIntervalsCoverTheTruth) {
  const MaterialParameters m = truth();
  const ForwardResult t = simulate(m, round_trip::truth_settings(4, 8));
  const int draws = round_trip::draws_from_environment(8);
  const round_trip::Coverage c =
      round_trip::run("correlated noise", t, m, shared, round_trip::Noise::correlated_estimated, draws, 3026,
                      round_trip::fit_settings(m.poisson_ratio));
  expect_coverage(c, 4 * draws);
}

// (c) A truth with a feature the fitted law lacks: couple stresses that never yield (the
// invariant weight a3 = 0, one of the FE's documented cases) where the fit holds a3 at the
// FE default 1/4. Not a cohesion: at the cell's constant p0 a constant cohesion is exactly
// a larger friction angle (μ* = τ/p0), which no misfit shows and no interval can cover.
// The fitted law follows the elastic couple stresses only in part; the parameters it
// shares with the truth are biased and their intervals do not cover them (measured
// 2026-12-24, 6 draws: 1 of 12 covered, 5 within 3σ, Birge ratio 2.7, ψ = 5.6 ± 0.5° for
// 3°). No error budget of the noise or the discretisation covers a missing feature, so
// what the test asserts is that the calibration says so: every draw's χ² is beyond the
// noise's 0.1 % quantile and its result carries the model-misfit warning, which
// `gouge calibrate` prints and writes (calibration.h5 `model_misfit`). The coverage is
// printed.
TEST(CalibrationRoundTrip, UnmodelledFeatureIsReportedAsAModelMisfit) {
  const MaterialParameters m = truth();
  const continuum::ConstitutiveLaw fitted = constitutive_law(m);
  continuum::DruckerPragerCosserat plasticity = *fitted.plasticity();
  plasticity.a3 = 0;
  const ForwardResult t =
      simulate(continuum::ConstitutiveLaw(fitted.elasticity(), plasticity), round_trip::truth_settings(4, 8));
  const int draws = round_trip::draws_from_environment(6);
  const round_trip::Coverage c =
      round_trip::run("unmodelled feature", t, m, shared, round_trip::Noise::correlated_estimated, draws, 4026,
                      round_trip::fit_settings(m.poisson_ratio));
  EXPECT_EQ(c.failed, 0);
  EXPECT_EQ(c.flagged, c.draws - c.failed);
  EXPECT_GT(c.mean_birge(), 1.5);
}

// G of the quick cell's probe, ν, ℓ and φ over the ranges calibrations reach: at exactly
// ψ = 0 the column's tangent is singular in some (printed: 17 of 24 at 2026-12-24; the
// column refuses such a step, as its rate problem is not unique), at ψ = 0.01° in none.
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
