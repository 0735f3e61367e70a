#pragma once
// Critical-state averages of a sheared run (paper: μ_s = time average of μ*, μ_h =
// <P> / (F_n 2 v0)) with error bars that account for correlation in time, and the
// start of the critical state chosen by the marginal standard error rule.
#include <cstddef>
#include <string>
#include <vector>

#include "stats/correlated_series.hpp"
#include "time_series.hpp"

namespace gouge::dem {

// The errors of correlated series are the project's one statistics module.
using stats::MeanWithError;

// First index of the stationary part of x by MSER-5 (White, Simulation 69, 323
// (1997)): the truncation d (a multiple of 5 samples, in the first half) that
// minimises the squared standard error of the mean of x[d..] per remaining sample.
std::size_t mser_truncation(const std::vector<double>& x);

// The energy audit's terms over the shear stage: plate work = dissipation + Δ(stored).
struct EnergyTerms {
  double drive_work = 0, load_work = 0;                                        // put in by the plates
  double friction_heat = 0, viscous_dissipation = 0, rolling_dissipation = 0;  // dissipated
  double elastic_energy = 0, kinetic_energy = 0;                               // change of the stored energy
};

struct CriticalState {
  std::size_t first_sample = 0;  // index into the series
  std::size_t samples = 0;
  double start_strain = 0;
  MeanWithError mu_s, mu_h;
  double mean_force_normal = 0;
  // Contact kinematics over the same samples (zero when not measured).
  MeanWithError mean_abs_rolling, mean_abs_dislocation, mean_abs_sliding, mean_abs_rigid_body;
  MeanWithError antithetic_fraction;
  double energy_residual = 0;  // (W_plates - D - ΔE) / W_plates over the shear stage
  double plate_work = 0;
  EnergyTerms terms;  // the audit's terms over the shear stage
};

// Over the shear-stage rows of `series` (Stage::shear, after any others). Returns samples == 0 when the
// shear stage has fewer than 20 samples.
CriticalState critical_state(const TimeSeries& series, double shear_velocity);

// The largest |energy residual| (of the plate work) at which a run's figures are
// trusted. Measured on the 400-disk quick cell (docs/accuracy.md): 2e-5 to 1.3e-3 at time
// steps of 1/80 to 1/10 of a contact duration, 1e-2 at 1/5, -7.9e-2 at 1/4.
inline constexpr double energy_audit_bound = 0.01;

// Empty when the audit closes within `energy_audit_bound`, otherwise the diagnosis:
// the residual, the bound, and the term that moved most against the plate work (the
// one that failed), with the likely cause.
std::string energy_audit_failure(const CriticalState& cs, double time_step, double contact_duration);

}  // namespace gouge::dem
