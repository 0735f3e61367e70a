#pragma once
// `gouge compare`: the FE Cosserat layer against the coarse-grained DEM, through one
// observation operator (observation.hpp). Definitions, conventions and the discrepancy:
// docs/coupling.md, "gouge compare"; the output layout: docs/data-format-compare.md.
//
// Conventions of every compared profile (all in the DEM's conventions, dimensionless):
//   velocity           u_x / V, V the plates' relative velocity (DEM 2 v0; FE the top
//                      velocity), in the mid-plane frame (FE: u_x − V/2)
//   shear_rate         ∂_y u_x / γ̇0, γ̇0 = V / H (DEM: velocity_gradient_yx, H the mean gap
//                      over the window; FE: shear_strain_rate, H its height)
//   spin               ω̇ / γ̇0 (counter-clockwise)
//   cosserat_rotation  W / γ̇0, W = ω̇ − Ω̇ a rate; FE: spin + shear_strain_rate / 2 (∂x = 0)
//   stress_yx          σ_yx / p0, compression positive, face normal y, force x (≈ −μ*);
//                      FE: −stress_xy (its shear traction on planes y = const, tension +)
//   stress_xy          σ_xy / p0 (face normal x); FE: −stress_yx
//   stress_yy, stress_xx  σ / p0 compression positive; FE: −stress_yy, −stress_xx
#include <array>
#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include "continuum/fe_hdf5.hpp"
#include "dem/io/run_file.hpp"
#include "homogenization/fields_hdf5.hpp"

namespace gouge::coupling {

// A value with its 68 % interval (lo, hi NaN when it has none, e.g. the noise-free FE).
struct Estimate {
  double value = 0, lo = 0, hi = 0;
};

// RMS over points of z = (FE_observed − DEM) / σ_DEM, where all three are finite and
// σ > 0; also its mean (a bias), max |z| and the plain RMS of FE − DEM.
struct Discrepancy {
  double rms_z = 0, mean_z = 0, max_abs_z = 0, rms_difference = 0;
  std::size_t points = 0;
};
Discrepancy discrepancy(const std::vector<double>& fe, const std::vector<double>& dem, const std::vector<double>& sigma,
                        const std::vector<char>& use);

struct ProfileComparison {
  std::string name, meaning;
  std::vector<double> dem, dem_error, fe;  // on the DEM's bins, normalised
  double dem_scale = 0, fe_scale = 0;      // what each side was divided by
  Discrepancy discrepancy;                 // over the bulk bins
};

inline constexpr std::array<const char*, 4> width_definitions = {"erf_fit", "fwhm", "interquantile", "integral"};

struct BandWidthComparison {
  std::array<Estimate, 4> dem{};  // by definition (width_definitions), in R0, 68 % bootstrap interval
  std::array<double, 4> fe{};     // the FE's observed profile: no noise, no interval
  std::string dem_verdict, fe_verdict;
  bool dem_localised = false, fe_localised = false;
  // Where the band is, in the DEM's y: the erf fit's centre, and the bin of the largest
  // shear rate |Δu/Δy| (central differences of the mean profile over the layer's bins).
  double dem_centre = 0, fe_centre = 0, dem_peak_rate_y = 0, fe_peak_rate_y = 0;
};

// Per-snapshot (DEM) and per-step (FE) widths in the window: the short-window view.
struct InstantaneousWidths {
  std::array<std::vector<double>, 4> dem, fe;                            // per snapshot / per FE step in the window
  std::array<std::array<double, 3>, 4> dem_quantiles{}, fe_quantiles{};  // 16 %, 50 %, 84 %
  double dem_localised_fraction = 0, fe_localised_fraction = 0;
};

// W(d) = C + A exp(−d/λ), d the distance from a wall, fitted over d ∈ [window_lo,
// window_hi] by weighted least squares (weights 1/σ²; σ empty: equal weights). The
// offset C takes the bulk's W (zero in simple shear, not exactly zero in a band), so
// that λ is the decay of |W − C| towards the bulk.
struct BoundaryLayerFit {
  double lambda = 0, amplitude = 0, offset = 0;
  bool bounded = false;  // false: the best λ sat at an end of the search (0.02 to 20 window spans): not resolved
};
BoundaryLayerFit fit_boundary_layer(const std::vector<double>& distance, const std::vector<double>& w,
                                    const std::vector<double>& sigma, double window_lo, double window_hi);

struct BoundaryLayerComparison {
  double window_lo = 0, window_hi = 0;                        // distances from the wall
  Estimate dem;                                               // λ in R0 with its bootstrap interval
  double dem_amplitude = 0, fe_lambda = 0, fe_amplitude = 0;  // A at the wall, in units of V/H
  double dem_offset = 0, fe_offset = 0;                       // C
  bool dem_bounded = false, fe_bounded = false;
};

struct StrainCurves {
  std::vector<double> fe_strain, fe_mu, fe_h;  // every FE shear step
  std::vector<double> dem_mu, dem_mu_error, dem_h,
      dem_h_error;                       // DEM over each FE step's interval (NaN outside its range)
  double dem_mu_tau = 0, dem_h_tau = 0;  // correlation times of the series' residuals, in samples
  Discrepancy mu, h;
};

struct CompareOptions {
  std::size_t replicates = 200;  // bootstrap replicates for the DEM intervals
  std::uint64_t seed = 1;
  double gap_tolerance = 0.05;       // |H_FE − gap_DEM| / gap_DEM allowed
  double length_tolerance = 1e-6;    // |L_FE − L_DEM| / L_DEM allowed
  std::string fields_path, fe_path;  // names for the messages and the record
  bool cross_cell = false;           // the FE scene was calibrated from another run, on purpose
};

struct CompareResult {
  // Inputs and the operator's choices.
  std::string fields_path, fe_path, run_path, kernel;
  std::string run_id, fe_run_id;  // the fields' (and run's) identity; the FE scene's source run (empty: none)
  bool cross_cell = false;
  double width = 0, support = 0, grain_diameter = 0;
  double cell_length = 0, dem_gap = 0, dem_wall_bottom = 0, dem_wall_top = 0, fe_height = 0, fe_gap = 0, offset = 0;
  double dem_velocity = 0, fe_velocity = 0, dem_pressure = 0, fe_pressure = 0;  // V (relative) and p0
  double window_strain_lo = 0, window_strain_hi = 0;
  std::size_t snapshots = 0, velocity_block = 0;
  std::vector<std::size_t> fe_steps;  // FE steps inside the window
  std::vector<double> fe_weights;     // their weight in the average (all steps)
  bool steps_coincide = false;
  std::vector<double> y;          // the DEM's bins
  std::vector<char> layer, bulk;  // bins between the walls; bins a support + a grain from them
  std::vector<ProfileComparison> profiles;
  BandWidthComparison bands;
  InstantaneousWidths instantaneous;
  BoundaryLayerComparison bottom, top;
  StrainCurves curves;
  std::vector<double> dem_series_strain, dem_series_mu, dem_series_h;  // the whole shear stage (plots)
};

// Throws io::InputError naming the file for inputs that cannot be compared: another
// cell, a missing per-snapshot or error profile, an unfinished FE run, an FE strain
// range short of the window.
CompareResult compare(const homogenization::FieldsFile& dem, const io::RunRecord& run,
                      const continuum::FeFileContent& fe, const CompareOptions& options);

// Moving-block bootstrap over n items in time order: each replicate concatenates ⌈n/b⌉
// blocks of b consecutive indices (starts uniform in [0, n − b]) cut to n, and passes
// them to `statistic`; returns the replicates' statistics. Seeded: reproducible.
std::vector<std::vector<double>> block_bootstrap(
    std::size_t n, std::size_t block, std::size_t replicates, std::uint64_t seed,
    const std::function<std::vector<double>(const std::vector<std::size_t>&)>& statistic);
// The 16 % and 84 % quantiles of the finite samples (NaN when fewer than 2).
std::array<double, 2> interval_68(std::vector<double> samples);

// Output (compare.h5 atomically through io/hdf5_file.hpp; compare.md; compare.csv).
void write_compare_h5(const std::filesystem::path& path, const CompareResult& r, const std::string& command_line);
std::string compare_markdown(const CompareResult& r);
std::string compare_csv(const CompareResult& r);

}  // namespace gouge::coupling
