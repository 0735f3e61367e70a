#pragma once
// Identification of `gouge fe`'s Cosserat Drucker–Prager model from a DEM run, in the
// stages of docs/coupling.md ("gouge calibrate"): direct estimates with errors, a joint
// weighted fit with the 1D column in the loop (Ceres Solver), and identifiability
// (scaled-Jacobian SVD, correlations, profile likelihood). A parameter the data cannot
// fix is held at a stated value and reported as held, never invented. Plain data in,
// plain data out: the command (apps/calibrate_command.cpp) reads the files.
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <optional>
#include <string>
#include <vector>

#include "coupling/dem_run.hpp"
#include "coupling/forward_model.hpp"
#include "coupling/observation.hpp"

namespace gouge::coupling {

enum class Parameter : unsigned int {
  shear_modulus,
  poisson_ratio,
  coupling_modulus,
  internal_length,
  friction_angle,
  residual_friction_angle,
  friction_hardening,
  dilatancy_angle,
  critical_void_ratio,
  dilatancy_rate,
  strength_rate,
};

// The law a calibration fits (docs/coupling.md, "Which law"): the constant dilatancy
// β = sin ψ; the critical state, β = −k_d (e − e_c) with the void ratio e a state that
// starts at the DEM's e0; and the critical state whose strength follows the state too,
// μ(1 − k_μ (e − e_c)), the dense packing's peak (its softening then comes from the
// state alone: the plastic-strain softening h_μ is held at 0).
enum class Law : unsigned int { constant, critical_state, critical_state_softening };
inline constexpr std::array all_laws = {Law::constant, Law::critical_state, Law::critical_state_softening};
const char* law_name(Law law);  // "constant", "critical-state", "critical-state-softening"
std::optional<Law> law_named(const std::string& name);

// A coarse-grained profile window of the DEM, normalised as the forward model's
// (forward_model.hpp), on bins that are nearly independent (spaced by at least two
// kernel widths), with the standard errors of fields.h5.
struct ProfileObservation {
  double strain_from = 0, strain_to = 0;
  double mid_plane = 0, gap = 0;    // the plates' mid-plane and gap over the window
  std::string kernel = "gaussian";  // the DEM's kernel, through which the model is observed
  double kernel_width = 1, kernel_cutoff = 3;
  std::vector<double> y;  // bin centres, DEM coordinates
  std::vector<double> velocity, velocity_err, spin, spin_err, cosserat, cosserat_err;
  // For the direct G_c estimate: skew stress / p0 against the Cosserat rotation per unit strain.
  std::vector<double> skew_stress, skew_stress_err;
  // For the bending check: couple stress m_y / (p0 R0), NaN where not measured.
  std::vector<double> couple_stress, couple_stress_err;
};

struct CalibrationData {
  std::string run_id;  // the DEM run's identity (io/run_identity.hpp), shared by every fields file
  double cell_length = 0, pressure = 0, shear_velocity = 0, mean_radius = 1, initial_gap = 0;
  double strain_max = 0;
  BinnedCurve mu;                  // μ*(γ)
  BinnedCurve dilation;            // h(γ) − h(0)
  double dilation_fit_to = 0;      // h(γ) is fitted up to here (the whole run)
  double critical_state_from = 0;  // the run's critical-state start strain
  double mu_s = 0, mu_s_err = 0;
  // The DEM's void ratio (run.h5 /timeseries/void_ratio): at the start of the shear, and
  // its mean over the critical state with the error of a correlated series' mean. NaN
  // where the run has no void-ratio series (the critical-state laws are then refused).
  double initial_void_ratio = std::numeric_limits<double>::quiet_NaN();
  double critical_void_ratio = std::numeric_limits<double>::quiet_NaN();
  double critical_void_ratio_err = std::numeric_limits<double>::quiet_NaN();
  // The packing's e across the gap at the shear's start (coupling/initial_state.hpp), the
  // critical-state laws' initial state; empty: e0 everywhere.
  continuum::VoidRatioProfile initial_void_ratio_profile;
  std::string initial_state_source;  // how it was made; empty: uniform
  std::optional<ElasticProbe> probe;
  std::vector<ProfileObservation> profiles;
  // The column's discretisation error per residual (in the order of
  // CalibrationResult::residuals, in the data's units), added in quadrature to each
  // residual's error; empty: none. Not data: calibrate() estimates it (docs/coupling.md,
  // "Stage 2").
  std::vector<double> model_error;
};

struct CalibrationSettings {
  // cells: at least these; at the optimum the fit refits with the cells the resolution
  // rule asks at the calibrated length (nodal spacing <= l_c/2), at most most_cells.
  // steps 0: one per 0.04 of strain.
  unsigned int cells = 16, degree = 2, steps = 0, most_cells = 64;
  unsigned int max_iterations = 60;
  unsigned int profile_points = 9;                                      // per profile-likelihood curve (0: none)
  std::vector<std::pair<Parameter, double>> hold;                       // held by the user at these values
  std::vector<std::pair<Parameter, std::pair<double, double>>> bounds;  // replace the default bounds
  double identified_relative_error = 0.5;                               // above it a parameter is not identified
  // The plates' rotation condition: "fixed" (ω = 0, the plates' disks do not rotate),
  // "free" (no couple at the plates), or "auto": the one the data prefer (lower χ² of a
  // fit from the same start; the same parameters, so ΔAIC = Δχ²).
  std::string plate_rotation = "auto";
  // G: "probe" (held at the elastic probe's small-strain value; fitted where the run has no
  // probe), "secant" (held at the secant of the loading curve), or "free" (fitted).
  std::string shear_modulus = "probe";
  // The law fitted (calibrate()); calibrate_laws() fits each of a list.
  Law law = Law::constant;
  // Each progress line of the fit as it happens (its stages, starts, refits); empty: none.
  // The library reports, the caller decides where it goes (gouge calibrate prints it).
  std::function<void(const std::string& line)> progress;
};

struct Measured {
  double value = 0, error = 0;  // NaN error: not measured
  std::string source;           // how it was obtained
};

struct DirectEstimates {
  Measured shear_modulus, poisson_ratio;
  Measured peak_mu, peak_strain, residual_mu;                            // from μ*(γ)
  Measured friction_angle, residual_friction_angle, friction_hardening;  // through the model's own relation
  Measured dilation_rate, dilatancy_angle;                               // max dh/dγ / h0 and its ψ
  Measured skew_slope;  // EIV slope of skew stress / p0 against (ω̇ − Ω̇)/γ̇
  // The bending check: couple stress against curvature (couple_curvature()), the DEM's.
  Measured couple_slope, couple_stress;
  // The critical state's void ratio, and the state dilatancy k_d whose transient
  // ψ_s ∝ exp(−(1 + e) k_d γ_p) has decayed to 5 % where the run's critical state starts.
  Measured initial_void_ratio, critical_void_ratio, dilatancy_rate;
};

// Where a --hold value or a --bounds end must lie (docs/stability.md, "Files and
// processes"): outside it, gouge calibrate refuses the flag naming the range and why.
struct PhysicalRange {
  double lower, upper;
  bool lower_open, upper_open;
  const char* why;
};

// A calibrated parameter: one row of parameter_table, in the order of enum Parameter
// (checked at compile time). A new parameter is an enum value, a row here, its default
// bounds (calibration.cpp) and, when it has one, its direct estimate.
struct ParameterInfo {
  Parameter id;
  const char* name;   // in calibration.h5 and on --hold
  const char* entry;  // the `gouge fe` entry it sets: 'Section/Entry'
  const char* unit;
  double MaterialParameters::*member;
  Measured DirectEstimates::*direct;  // its direct estimate; nullptr: none
  PhysicalRange range;
};

inline constexpr double unbounded = std::numeric_limits<double>::infinity();
inline constexpr std::array parameter_table = {
    ParameterInfo{Parameter::shear_modulus,
                  "shear_modulus",
                  "Material/Shear modulus",
                  "stress",
                  &MaterialParameters::shear_modulus,
                  &DirectEstimates::shear_modulus,
                  {0, unbounded, true, true, "a modulus"}},
    ParameterInfo{Parameter::poisson_ratio,
                  "poisson_ratio",
                  "Material/Poisson ratio",
                  "1",
                  &MaterialParameters::poisson_ratio,
                  &DirectEstimates::poisson_ratio,
                  {0, 0.5, false, true, "a granular layer's Poisson ratio; 0.5 is incompressible"}},
    ParameterInfo{Parameter::coupling_modulus,
                  "coupling_modulus",
                  "Material/Coupling modulus",
                  "stress",
                  &MaterialParameters::coupling_modulus,
                  nullptr,
                  {0, unbounded, true, true, "a modulus"}},
    ParameterInfo{Parameter::internal_length,
                  "internal_length",
                  "Material/Internal length",
                  "length",
                  &MaterialParameters::internal_length,
                  nullptr,
                  {0, unbounded, true, true, "a length"}},
    ParameterInfo{Parameter::friction_angle,
                  "friction_angle",
                  "Plasticity/Friction angle",
                  "degree",
                  &MaterialParameters::friction_angle,
                  &DirectEstimates::friction_angle,
                  {0, 90, true, true, "an angle in degrees"}},
    ParameterInfo{Parameter::residual_friction_angle,
                  "residual_friction_angle",
                  "Plasticity/Residual friction angle",
                  "degree",
                  &MaterialParameters::residual_friction_angle,
                  &DirectEstimates::residual_friction_angle,
                  {0, 90, true, true, "an angle in degrees"}},
    ParameterInfo{Parameter::friction_hardening,
                  "friction_hardening",
                  "Plasticity/Friction hardening modulus",
                  "1",
                  &MaterialParameters::friction_hardening,
                  nullptr,
                  {-unbounded, 0, true, false, "softening from the peak to the residual friction"}},
    ParameterInfo{Parameter::dilatancy_angle,
                  "dilatancy_angle",
                  "Plasticity/Dilatancy angle",
                  "degree",
                  &MaterialParameters::dilatancy_angle,
                  &DirectEstimates::dilatancy_angle,
                  {0, 90, false, true, "an angle in degrees"}},
    ParameterInfo{Parameter::critical_void_ratio,
                  "critical_void_ratio",
                  "Plasticity/Critical void ratio",
                  "1",
                  &MaterialParameters::critical_void_ratio,
                  &DirectEstimates::critical_void_ratio,
                  {0, 10, true, false, "a void ratio"}},
    ParameterInfo{Parameter::dilatancy_rate,
                  "dilatancy_rate",
                  "Plasticity/State dilatancy",
                  "1",
                  &MaterialParameters::dilatancy_rate,
                  &DirectEstimates::dilatancy_rate,
                  {0, 1e6, false, false, "the state dilatancy k_d"}},
    ParameterInfo{Parameter::strength_rate,
                  "strength_rate",
                  "Plasticity/State strength",
                  "1",
                  &MaterialParameters::strength_rate,
                  nullptr,
                  {0, 1e6, false, false, "the state strength k_mu"}},
};
inline constexpr std::size_t parameter_count = parameter_table.size();

constexpr bool parameter_table_in_enum_order() {
  for (std::size_t i = 0; i < parameter_count; ++i)
    if (static_cast<std::size_t>(parameter_table[i].id) != i) return false;
  return true;
}
static_assert(parameter_table_in_enum_order(),
              "parameter_table must list the parameters in the order of enum Parameter");

constexpr const ParameterInfo& info(Parameter p) { return parameter_table[static_cast<std::size_t>(p)]; }
std::optional<Parameter> parameter_named(const std::string& name);
// The default bounds of a parameter, in words (`gouge calibrate --print-parameters`);
// --bounds replaces them.
const char* default_bound_rule(Parameter p);
inline double& value_of(MaterialParameters& m, Parameter p) { return m.*info(p).member; }
inline double value_of(const MaterialParameters& m, Parameter p) { return m.*info(p).member; }

struct ParameterResult {
  double value = 0, error = 0;  // ± one standard deviation (NaN when held)
  double lower = 0, upper = 0;  // bounds of the fit
  bool fitted = false;          // false: held
  bool identified = false;
  std::string note;                                  // why held, what it was held at, the fit's sensitivity to it
  std::vector<double> profile_values, profile_chi2;  // profile likelihood (empty if not computed)
  double profile_lower = 0, profile_upper = 0;       // Δχ² = 1 interval (NaN where the curve does not rise)
};

// One law's fit in a comparison of laws: Akaike's criterion AIC = χ² + 2k (k the fitted
// parameters; χ² with the data's and the column's errors, before any Birge inflation),
// ΔAIC against the lowest of the laws compared.
struct LawFit {
  Law law = Law::constant;
  bool converged = false;
  double chi2 = 0, birge_ratio = 1, aic = 0, delta_aic = 0;
  std::size_t fitted = 0;
  std::string failure;  // why this law was not fitted (no void ratio in the run ...); empty: fitted
};

struct CalibrationResult {
  Law law = Law::constant;  // the law of this fit
  // Whether the fit started the state from the packing's profile (CalibrationData); when a
  // profile was given and not used, why (the column failed from it).
  bool initial_profile_used = false;
  std::string initial_state_note;
  std::vector<LawFit> laws;  // calibrate_laws(): every law compared, in the order asked
  bool converged = false;
  std::string message;  // the solver's or the forward model's last word
  DirectEstimates direct;
  MaterialParameters material;  // the calibrated set (held values included)
  std::array<ParameterResult, parameter_count> parameters{};
  std::vector<Parameter> free;                  // in the order of the matrices below
  std::vector<double> covariance, correlation;  // free × free, row-major
  std::vector<double> singular_values;          // of the scaled Jacobian, descending
  std::vector<double> weakest_direction;        // right singular vector of the smallest one
  double chi2 = 0, chi2_initial = 0;
  std::size_t residual_count = 0;
  double birge_ratio = 1;  // √(χ²/dof), by which the errors were inflated when > 1
  unsigned int iterations = 0, forward_solves = 0;
  ForwardResult model;  // at the calibrated set
  // The bending check of the calibrated column, through the same bins and operations as
  // the DEM's (direct.couple_slope, direct.couple_stress); NaN without couple stress data.
  double model_couple_slope = 0, model_couple_stress = 0;
  // Weighted, in the order: μ*, Δh, profiles (velocity, spin, W per window), each profile
  // field whitened by its bins' noise correlation (docs/coupling.md, "Stage 2").
  std::vector<double> residuals;
  // The column the fit used (cells: at least CalibrationSettings::cells, more where the
  // calibrated length asks for them) and its discretisation error per residual, in the
  // data's units (CalibrationData::model_error), included in the residuals' weights.
  unsigned int column_cells = 0, column_steps = 0;
  std::string shear_modulus_source;  // how G was chosen: probe, secant or free
  std::vector<double> model_error;
  // The plates' rotation condition used ("fixed" or "free") and, when chosen by the data
  // ("auto"), χ² of the fit from the common start under each (NaN: not tried).
  std::string plate_rotation = "fixed";
  double chi2_rotation_fixed = 0, chi2_rotation_free = 0;
  // Not empty when χ² exceeds what the data's noise allows (its 0.1 % quantile): the
  // model does not follow the data, and its intervals do not cover the bias that puts on
  // the parameters. A warning, not a failure: the DEM is never the model's own data.
  std::string model_misfit;
  // Why the calibration is a failed fit although the solver converged (e.g. a held
  // parameter outside its own profile interval): the command exits 3 when not empty.
  std::vector<std::string> failures;
};

// What a profile likelihood says (docs/coupling.md, "Stage 3"): the interval where
// χ² − χ²_min ≤ `level_above_floor` (the Birge ratio², 1 for a fit that explains its
// data), linearly interpolated between the points around each crossing (NaN where the
// curve does not rise above the level on that side), and what makes it untrustworthy:
// a refit that failed, a second minimum below the level outside the interval, or a jump
// across a crossing larger than 10 levels that the points do not resolve (the model
// changing branch). `values` ascending, `chi2` at them; `fit_chi2` the joint fit's.
struct ProfileShape {
  double lower = 0, upper = 0;
  double minimum_at = 0, minimum_chi2 = 0;
  bool better_elsewhere = false;  // the profile's minimum lies below the fit's χ² by more than 1
  std::string defect;             // empty: a smooth profile with one minimum
  bool contains(double v) const { return !(std::isfinite(lower) && v < lower) && !(std::isfinite(upper) && v > upper); }
};
ProfileShape profile_shape(const std::vector<double>& values, const std::vector<double>& chi2, double fit_chi2,
                           double level_above_floor);

// The DEM data of the calibration from a run and its fields files (their windows).
CalibrationData calibration_data(const DemRun& run, const std::vector<std::string>& fields_files);

// The calibration. Throws io::InputError for inconsistent settings (a held value outside
// its bounds, bounds that exclude the starting point); a fit that does not converge is
// returned with converged = false and the last iterate.
CalibrationResult calibrate(const CalibrationData& data, const CalibrationSettings& settings);

// Ceres logs each minimisation that a failed column stops as an error line on stderr
// ("Terminating: Residual and Jacobian evaluation failed"): a profile point or a scan start
// in a region where the column has no solution, which the calibration reports in its result
// (NaN χ², notes, failures). For a command's user those lines are noise: this leaves Ceres
// only its fatal messages, for the whole process.
void quiet_solver_log();

// calibrate() under each of `laws`, then the one with the lowest AIC, its `laws` listing
// every law's χ², fitted count, AIC and ΔAIC. A law the data cannot carry (no void ratio
// for the critical state) is listed with its reason and left out of the choice.
CalibrationResult calibrate_laws(const CalibrationData& data, const CalibrationSettings& settings,
                                 const std::vector<Law>& laws);

// York's errors-in-variables straight line y = a + b x through points with errors on
// both coordinates (York et al. 2004, Am. J. Phys. 72:367, uncorrelated errors): the
// slope b and its standard error. NaN for fewer than 3 points or no spread in x.
Measured york_slope(const std::vector<double>& x, const std::vector<double>& sx, const std::vector<double>& y,
                    const std::vector<double>& sy);

// The bending check (docs/coupling.md, "Stage 1"): York's line of the couple stress
// m_y / (p0 R0) against the curvature rate R0 ∂_y ω̇ / γ̇, the central difference of the
// spin between each bin's neighbours (errors propagated), pooled over the windows, and
// the error-weighted mean couple stress. The DEM's quasi-static torque balance makes
// ∂_y m_y equal the skew stress, which vanishes: a slope near zero is what a Cosserat
// solid with a bending modulus would not show.
struct CoupleCurvature {
  Measured slope, mean;
};
CoupleCurvature couple_curvature(const std::vector<ProfileObservation>& profiles, double mean_radius);

// The forward settings that reproduce the data's cell, load, strain and windows.
ForwardSettings forward_settings(const CalibrationData& data, const CalibrationSettings& settings);

// The column's profile (levels y, 0 at the bottom plate) observed at the DEM's bins
// through the comparison's operator (coupling/observation.hpp): one operator for both.
std::vector<double> observe(const WindowProfiles& model, const std::vector<double>& field,
                            const ProfileObservation& where,
                            KernelNormalisation normalisation = KernelNormalisation::renormalised);

}  // namespace gouge::coupling
