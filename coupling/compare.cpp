#include "compare.hpp"

#include "coupling/dem_run.hpp"

#include <algorithm>
#include <cmath>
#include <iomanip>
#include <limits>
#include <numeric>
#include <random>
#include <sstream>
#include <stdexcept>

#include "band_width.hpp"
#include "dem/protocol.hpp"
#include "homogenization/kernel.hpp"
#include "homogenization/profile_noise.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"
#include "io/version.hpp"
#include "observation.hpp"
#include "stats/correlated_series.hpp"

namespace gouge::coupling {
namespace {

namespace fs = std::filesystem;
using continuum::Profile;
using homogenization::Field;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string number(double v, int digits = 6) {
  std::ostringstream s;
  s << std::setprecision(digits) << v;
  return s.str();
}

const std::vector<double>& dem_field(const homogenization::Fields& f, Field field) {
  return f[static_cast<std::size_t>(field)];
}

double quantile(std::vector<double> v, double q) {
  v.erase(std::remove_if(v.begin(), v.end(), [](double x) { return !std::isfinite(x); }), v.end());
  if (v.empty()) return nan;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const std::size_t i = static_cast<std::size_t>(std::floor(pos));
  if (i + 1 >= v.size()) return v.back();
  return v[i] + (pos - static_cast<double>(i)) * (v[i + 1] - v[i]);
}

std::array<double, 4> widths_of(const BandWidths& b) { return {b.erf_fit, b.fwhm, b.interquantile, b.integral}; }

// The band widths of a profile restricted to the layer's bins.
BandWidths widths(const std::vector<double>& y, const std::vector<double>& u, const std::vector<double>* error,
                  const std::vector<char>& layer) {
  VelocityProfile p;
  for (std::size_t b = 0; b < y.size(); ++b) {
    if (!layer[b] || !std::isfinite(u[b])) continue;
    p.y.push_back(y[b]);
    p.velocity.push_back(u[b]);
    if (error) p.error.push_back((*error)[b]);
  }
  return measure_band_widths(p);
}

// The y of the largest |Δu/Δy| over the layer's bins (central differences); NaN with fewer
// than 3 bins.
double peak_rate_y(const std::vector<double>& y, const std::vector<double>& u, const std::vector<char>& layer) {
  double best = -1, at = std::numeric_limits<double>::quiet_NaN();
  for (std::size_t b = 1; b + 1 < y.size(); ++b) {
    if (!layer[b - 1] || !layer[b + 1] || !std::isfinite(u[b - 1]) || !std::isfinite(u[b + 1])) continue;
    const double rate = std::abs((u[b + 1] - u[b - 1]) / (y[b + 1] - y[b - 1]));
    if (rate > best) best = rate, at = y[b];
  }
  return at;
}

// The mean of the chosen snapshot profiles, bin by bin (NaN where any is NaN).
std::vector<double> snapshot_mean(const std::vector<homogenization::Fields>& snaps, Field field,
                                  const std::vector<std::size_t>& chosen) {
  std::vector<double> m(dem_field(snaps.front(), field).size(), 0);
  for (const std::size_t k : chosen) {
    const auto& v = dem_field(snaps[k], field);
    for (std::size_t b = 0; b < m.size(); ++b) m[b] += v[b];
  }
  for (double& x : m) x /= static_cast<double>(chosen.size());
  return m;
}

std::vector<double> scaled(std::vector<double> v, double factor) {
  for (double& x : v) x *= factor;
  return v;
}

// Bin means of a series over the intervals around each FE strain point (half-way to
// the neighbouring points), with the error of each mean from the fluctuation of the
// stationary part of the series (the window, the DEM's critical state): its standard
// deviation s and integrated correlation time τ (samples) give σ = s √(min(1, τ/n)) for
// a bin of n samples, s itself for a bin shorter than the correlation.
void binned_series(const std::vector<double>& strain, const std::vector<double>& value, const std::vector<double>& at,
                   double stationary_lo, double stationary_hi, std::vector<double>& mean, std::vector<double>& error,
                   double& tau) {
  const std::size_t n = at.size();
  mean.assign(n, nan);
  error.assign(n, nan);
  tau = nan;
  if (strain.empty() || n == 0) return;
  std::vector<double> count(n, 0), sum(n, 0);
  const double last = strain.back();
  for (std::size_t k = 0; k < n; ++k) {
    const double lo = k == 0 ? at[0] - 0.5 * (n > 1 ? at[1] - at[0] : at[0]) : 0.5 * (at[k - 1] + at[k]);
    const double hi = k + 1 == n ? at[k] + 0.5 * (n > 1 ? at[k] - at[k - 1] : at[0]) : 0.5 * (at[k] + at[k + 1]);
    if (at[k] > last) continue;  // beyond the DEM's shear stage
    for (std::size_t i = 0; i < strain.size(); ++i)
      if (strain[i] > lo && strain[i] <= hi && std::isfinite(value[i])) {
        sum[k] += value[i];
        count[k] += 1;
      }
    if (count[k] > 0) mean[k] = sum[k] / count[k];
  }
  std::vector<double> stationary;
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (strain[i] >= stationary_lo && strain[i] <= stationary_hi && std::isfinite(value[i]))
      stationary.push_back(value[i]);
  if (stationary.size() < 3) return;
  const StationaryNoise noise = stationary_noise(stationary);
  tau = noise.tau;
  for (std::size_t k = 0; k < n; ++k)
    if (count[k] > 0) error[k] = noise.error_of_mean(count[k]);
}

}  // namespace

Discrepancy discrepancy(const std::vector<double>& fe, const std::vector<double>& dem, const std::vector<double>& sigma,
                        const std::vector<char>& use) {
  Discrepancy d;
  double z2 = 0, zsum = 0, diff2 = 0;
  for (std::size_t i = 0; i < fe.size(); ++i) {
    if (!use.empty() && !use[i]) continue;
    if (!std::isfinite(fe[i]) || !std::isfinite(dem[i]) || !std::isfinite(sigma[i]) || !(sigma[i] > 0)) continue;
    const double z = (fe[i] - dem[i]) / sigma[i];
    z2 += z * z;
    zsum += z;
    diff2 += (fe[i] - dem[i]) * (fe[i] - dem[i]);
    d.max_abs_z = std::max(d.max_abs_z, std::abs(z));
    ++d.points;
  }
  if (d.points == 0) return Discrepancy{nan, nan, nan, nan, 0};
  const double n = static_cast<double>(d.points);
  d.rms_z = std::sqrt(z2 / n);
  d.mean_z = zsum / n;
  d.rms_difference = std::sqrt(diff2 / n);
  return d;
}

BoundaryLayerFit fit_boundary_layer(const std::vector<double>& distance, const std::vector<double>& w,
                                    const std::vector<double>& sigma, double window_lo, double window_hi) {
  std::vector<double> d, v, weight;
  for (std::size_t i = 0; i < distance.size(); ++i) {
    if (distance[i] < window_lo || distance[i] > window_hi || !std::isfinite(w[i])) continue;
    const double s = sigma.empty() ? 1.0 : sigma[i];
    if (!std::isfinite(s) || !(s > 0)) continue;
    d.push_back(distance[i]);
    v.push_back(w[i]);
    weight.push_back(1 / (s * s));
  }
  BoundaryLayerFit fit{nan, nan, nan, false};
  if (d.size() < 4) return fit;
  // Variable projection: for a given λ the model C + A e(d), e = exp(−(d − d_lo)/λ), is
  // linear in C and A, which are solved for exactly (2 × 2 weighted normal equations).
  const auto chi2 = [&](double log_lambda, double* amplitude, double* offset) {
    const double lambda = std::exp(log_lambda);
    double s1 = 0, se = 0, see = 0, sv = 0, sve = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double e = std::exp(-(d[i] - window_lo) / lambda);
      s1 += weight[i];
      se += weight[i] * e;
      see += weight[i] * e * e;
      sv += weight[i] * v[i];
      sve += weight[i] * v[i] * e;
    }
    const double det = s1 * see - se * se;
    double c = sv / s1, a = 0;
    if (det > 1e-14 * s1 * see) {
      c = (see * sv - se * sve) / det;
      a = (s1 * sve - se * sv) / det;
    }
    double sum = 0;
    for (std::size_t i = 0; i < d.size(); ++i) {
      const double r = v[i] - c - a * std::exp(-(d[i] - window_lo) / lambda);
      sum += weight[i] * r * r;
    }
    if (amplitude) *amplitude = a * std::exp(window_lo / lambda);  // referred to the wall, d = 0
    if (offset) *offset = c;
    return sum;
  };
  const double span = window_hi - window_lo;
  const double lo = std::log(0.02 * span), hi = std::log(20 * span);
  const int grid = 200;
  int best = 0;
  double best_chi2 = std::numeric_limits<double>::infinity();
  for (int g = 0; g <= grid; ++g) {
    const double c = chi2(lo + (hi - lo) * g / grid, nullptr, nullptr);
    if (c < best_chi2) best_chi2 = c, best = g;
  }
  // Golden section around the best grid point.
  double a = lo + (hi - lo) * std::max(0, best - 1) / grid, b = lo + (hi - lo) * std::min(grid, best + 1) / grid;
  const double golden = 0.5 * (std::sqrt(5.0) - 1);
  for (int it = 0; it < 60; ++it) {
    const double c1 = b - golden * (b - a), c2 = a + golden * (b - a);
    if (chi2(c1, nullptr, nullptr) < chi2(c2, nullptr, nullptr))
      b = c2;
    else
      a = c1;
  }
  const double log_lambda = 0.5 * (a + b);
  chi2(log_lambda, &fit.amplitude, &fit.offset);
  fit.lambda = std::exp(log_lambda);
  fit.bounded = best > 0 && best < grid;
  return fit;
}

std::vector<std::vector<double>> block_bootstrap(
    std::size_t n, std::size_t block, std::size_t replicates, std::uint64_t seed,
    const std::function<std::vector<double>(const std::vector<std::size_t>&)>& statistic) {
  if (n == 0) throw std::invalid_argument("block_bootstrap: no items");
  stats::MovingBlockBootstrap bootstrap(n, block, seed);
  std::vector<std::vector<double>> out;
  out.reserve(replicates);
  for (std::size_t r = 0; r < replicates; ++r) {
    const std::vector<std::size_t>& chosen = bootstrap.next();
    out.push_back(statistic(chosen));
  }
  return out;
}

std::array<double, 2> interval_68(std::vector<double> samples) {
  std::size_t finite = 0;
  for (const double s : samples) finite += std::isfinite(s) ? 1 : 0;
  if (finite < 2) return {nan, nan};
  return {quantile(samples, 0.15865525393145707), quantile(samples, 0.8413447460685429)};
}

namespace {

// compare()'s phases, in order, over what they share: the inputs, the result each fills
// its part of, and what one phase hands the next.
struct Comparison {
  const homogenization::FieldsFile& dem;
  const io::RunRecord& run;
  const continuum::FeFileContent& fe;
  const CompareOptions& options;
  CompareResult r;
  std::vector<double> snapshot_strain;                 // of the DEM window's snapshots
  std::vector<double> step_strain;                     // of every FE step, over the FE layer under p0
  StrainWindowAverage window;                          // the FE steps' weights over the DEM window
  LayerMap map;                                        // the FE layer on the DEM's mid-plane
  std::vector<std::vector<double>> fe_velocity_steps;  // observed u_x per FE step (FE units, mid-plane frame)

  const std::string& fields_name() const { return options.fields_path; }
  const std::string& fe_name() const { return options.fe_path; }
  double dem_cell_length() const;
  void refuse_incomparable() const;
  void describe_inputs();
  void align_dem_window();
  void align_fe_steps();
  void choose_bins();
  void compare_profiles();
  void compare_band_widths();
  void compare_short_windows();
  void compare_boundary_layers();
  void compare_curves();
};

// The DEM's cell length: the fields' (the run's in fields.h5 written before they held it).
double Comparison::dem_cell_length() const { return dem.profile.length > 0 ? dem.profile.length : run.cell_length; }

// Inputs that cannot be compared: InputError naming the file and what is missing.
void Comparison::refuse_incomparable() const {
  if (!fe.completed || fe.status != "completed")
    throw io::InputError(fe_name() + ": the FE run is not finished (status '" + fe.status +
                         "'): compare a completed run");
  if (dem.profile_snapshots.empty() || dem.profile_snapshots.size() != dem.window.size())
    throw io::InputError(fields_name() +
                         " has no per-snapshot profiles (/snapshots/*/profile): made with --no-snapshots? "
                         "Rerun gouge cg without it");
  if (dem.window.size() < 2) throw io::InputError(fields_name() + ": a window of one snapshot has no noise estimate");
  if (!dem.has_profile_noise)
    throw io::InputError(fields_name() +
                         " has no /profile_error (made with --bootstrap 0?): a profile without a "
                         "measured noise level is not compared");
  if (fe.steps.size() < 2 || fe.profiles.size() != fe.steps.size())
    throw io::InputError(fe_name() + ": no shear step recorded");
  const double L_dem = dem_cell_length();
  if (std::abs(fe.length - L_dem) > options.length_tolerance * L_dem)
    throw io::InputError(fields_name() + " and " + fe_name() + " are of different cells: DEM cell length " +
                         number(L_dem) + ", FE Geometry/Length " + number(fe.length) + " (allowed: equal within " +
                         number(options.length_tolerance) + " relative)");
  if (std::abs(run.cell_length - L_dem) > options.length_tolerance * L_dem)
    throw io::InputError(run.path + ": cell length " + number(run.cell_length) + " is not that of " + fields_name() +
                         " (" + number(L_dem) + "): the run is not the fields' source");
}

// The result's record of its inputs: files, ids, kernel, cell.
void Comparison::describe_inputs() {
  const double L_dem = dem_cell_length();
  r.fields_path = fields_name();
  r.fe_path = fe_name();
  r.run_path = run.path;
  r.run_id = dem.run_id;
  r.fe_run_id = fe.run_id;
  r.cross_cell = options.cross_cell;
  r.kernel = dem.kernel;
  r.width = dem.width;
  r.support = dem.support_1d;
  r.grain_diameter = 2 * dem.mean_radius;
  r.cell_length = L_dem;
  r.fe_height = fe.height;
  r.snapshots = dem.window.size();
  r.y = dem.profile_y;
}

// The window: strain range of the snapshots, the walls over it, and the FE layer's gap
// against the DEM's.
void Comparison::align_dem_window() {
  for (const auto& s : dem.window) snapshot_strain.push_back(s.shear_strain);
  r.window_strain_lo = *std::min_element(snapshot_strain.begin(), snapshot_strain.end());
  r.window_strain_hi = *std::max_element(snapshot_strain.begin(), snapshot_strain.end());
  double top = 0, bottom = 0, count = 0;
  for (std::size_t i = 0; i < run.shear_strain.size(); ++i)
    if (run.shear_strain[i] >= r.window_strain_lo && run.shear_strain[i] <= r.window_strain_hi) {
      top += run.plate_top_y[i];
      bottom += run.plate_bottom_y[i];
      count += 1;
    }
  if (count == 0)
    throw io::InputError(run.path + " has no time-series sample in the fields' strain window [" +
                         number(r.window_strain_lo) + ", " + number(r.window_strain_hi) +
                         "]: the run is not the fields' source");
  r.dem_wall_top = top / count;
  r.dem_wall_bottom = bottom / count;
  r.dem_gap = r.dem_wall_top - r.dem_wall_bottom;
  // The FE layer's height under p0: its first step (the pressure step) compacts the
  // unloaded Geometry/Height. Strains and rates are over it, as the DEM's are over its gap.
  r.fe_gap = fe.height + fe.steps.front().top_displacement_y;
  if (std::abs(r.fe_gap - r.dem_gap) > options.gap_tolerance * r.dem_gap)
    throw io::InputError(
        fields_name() + " and " + fe_name() + " are of different cells: the DEM's mean gap over the window " +
        number(r.dem_gap) + ", the FE layer's height under p0 " + number(r.fe_gap) + " (Geometry/Height " +
        number(fe.height) + "; allowed: within " + number(100 * options.gap_tolerance) + " % of the gap)");
}

// The FE steps: strain, velocity scale, their weights over the window, the layer map.
void Comparison::align_fe_steps() {
  for (const auto& s : fe.steps) step_strain.push_back(s.top_displacement / r.fe_gap);
  const auto& last = fe.steps.back();
  if (!(last.time > 0)) throw io::InputError(fe_name() + ": the last step has no time (no shear step?)");
  r.fe_velocity = last.top_displacement / last.time;
  r.dem_velocity = 2 * run.shear_velocity;
  r.fe_pressure = fe.normal_pressure;
  r.dem_pressure = run.pressure;
  if (beyond_last_step(step_strain, r.window_strain_hi))
    throw io::InputError(fe_name() + ": the FE run reaches shear strain " + number(step_strain.back()) +
                         " (top displacement over the layer under p0), short of the DEM window's last snapshot at " +
                         number(r.window_strain_hi) + " in " + fields_name() +
                         ": raise Loading/Final top displacement");
  window = strain_window_average(step_strain, snapshot_strain);
  r.fe_steps = window.steps;
  r.fe_weights = window.weights;
  r.steps_coincide = window.coincide;
  // The FE layer under p0 on the DEM's mid-plane, its levels compacted with it: as
  // `gouge calibrate` observes its column.
  map = LayerMap::aligned_mid_planes(r.fe_gap, r.dem_wall_bottom, r.dem_wall_top);
  r.offset = map.offset;
}

// Bins: the layer between the walls, and the bulk a support and a grain inside.
void Comparison::choose_bins() {
  const double inset = r.support + r.grain_diameter;
  for (const double y : r.y) {
    r.layer.push_back(y >= r.dem_wall_bottom && y <= r.dem_wall_top);
    r.bulk.push_back(y >= r.dem_wall_bottom + inset && y <= r.dem_wall_top - inset);
  }
}

// The operator, and every compared profile of the FE observed as the DEM's.
void Comparison::compare_profiles() {
  homogenization::Kernel kernel(homogenization::parse_kernel_type(dem.kernel), dem.width, dem.gaussian_cutoff);
  const ObservationOperator observe(kernel, map, loaded_levels(fe.profiles.front().y, fe.height, r.fe_gap), r.y);
  const double fe_rate = r.fe_velocity / r.fe_gap, dem_rate = r.dem_velocity / r.dem_gap;

  // FE profiles of one step in the DEM's conventions (before the kernel).
  struct Quantity {
    const char* name;
    const char* meaning;
    Field dem;
    std::function<std::vector<double>(const continuum::Profiles&)> fe;
    KernelNormalisation normalisation;
    double dem_scale, fe_scale;
  };
  const auto neg = [](std::vector<double> v) {
    for (double& x : v) x = -x;
    return v;
  };
  const double V = r.fe_velocity;
  const std::vector<Quantity> quantities = {
      {"velocity", "u_x / V, mid-plane frame (FE: u_x - V/2)", Field::velocity_x,
       [V](const continuum::Profiles& p) {
         std::vector<double> u = p[Profile::velocity_x];
         for (double& x : u) x -= 0.5 * V;
         return u;
       },
       KernelNormalisation::renormalised, r.dem_velocity, r.fe_velocity},
      {"shear_rate", "du_x/dy / (V/H)", Field::velocity_gradient_yx,
       [](const continuum::Profiles& p) { return p[Profile::shear_strain_rate]; }, KernelNormalisation::renormalised,
       dem_rate, fe_rate},
      {"spin", "spin / (V/H), counter-clockwise", Field::spin,
       [](const continuum::Profiles& p) { return p[Profile::spin]; }, KernelNormalisation::renormalised, dem_rate,
       fe_rate},
      {"cosserat_rotation", "W / (V/H), W = spin - continuum rotation rate (FE: spin + shear_strain_rate/2)",
       Field::cosserat_rotation,
       [](const continuum::Profiles& p) {
         std::vector<double> w = p[Profile::spin];
         const auto& g = p[Profile::shear_strain_rate];
         for (std::size_t i = 0; i < w.size(); ++i) w[i] += 0.5 * g[i];
         return w;
       },
       KernelNormalisation::renormalised, dem_rate, fe_rate},
      {"stress_yx", "sigma_yx / p0, compression positive (FE: -stress_xy)", Field::stress_yx,
       [neg](const continuum::Profiles& p) { return neg(p[Profile::stress_xy]); }, KernelNormalisation::plain,
       r.dem_pressure, r.fe_pressure},
      {"stress_xy", "sigma_xy / p0, compression positive (FE: -stress_yx)", Field::stress_xy,
       [neg](const continuum::Profiles& p) { return neg(p[Profile::stress_yx]); }, KernelNormalisation::plain,
       r.dem_pressure, r.fe_pressure},
      {"stress_yy", "sigma_yy / p0, compression positive (FE: -stress_yy)", Field::stress_yy,
       [neg](const continuum::Profiles& p) { return neg(p[Profile::stress_yy]); }, KernelNormalisation::plain,
       r.dem_pressure, r.fe_pressure},
      {"stress_xx", "sigma_xx / p0, compression positive (FE: -stress_xx)", Field::stress_xx,
       [neg](const continuum::Profiles& p) { return neg(p[Profile::stress_xx]); }, KernelNormalisation::plain,
       r.dem_pressure, r.fe_pressure},
  };
  std::vector<Field> compared;
  for (const Quantity& q : quantities) compared.push_back(q.dem);
  homogenization::require_fields(dem, compared, fields_name(), "gouge compare");
  for (const Quantity& q : quantities) {
    for (std::size_t k = 0; k < fe.profiles.size(); ++k)
      for (const auto& v : fe.profiles[k].values)
        if (v.size() != fe.profiles[k].y.size())
          throw io::InputError(fe_name() + ": step " + std::to_string(k) + " has a profile of the wrong size");
    std::vector<std::vector<double>> per_step(fe.profiles.size());
    for (std::size_t k = 0; k < fe.profiles.size(); ++k)
      if (window.weights[k] != 0 || (q.dem == Field::velocity_x && k > 0))
        per_step[k] = observe.apply(q.fe(fe.profiles[k]), q.normalisation);
      else
        per_step[k].assign(r.y.size(), 0);
    if (q.dem == Field::velocity_x) fe_velocity_steps = per_step;
    ProfileComparison pc;
    pc.name = q.name;
    pc.meaning = q.meaning;
    pc.dem_scale = q.dem_scale;
    pc.fe_scale = q.fe_scale;
    pc.fe = scaled(weighted_average(per_step, window.weights), 1 / q.fe_scale);
    pc.dem = scaled(dem_field(dem.profile_mean, q.dem), 1 / q.dem_scale);
    pc.dem_error = scaled(dem_field(dem.profile_noise.standard_error, q.dem), 1 / q.dem_scale);
    pc.discrepancy = discrepancy(pc.fe, pc.dem, pc.dem_error, r.bulk);
    r.profiles.push_back(std::move(pc));
  }
}

// Band widths: the time average, DEM with a block-bootstrap interval.
void Comparison::compare_band_widths() {
  const auto& u_dem = dem_field(dem.profile_mean, Field::velocity_x);
  const auto& u_err = dem_field(dem.profile_noise.standard_error, Field::velocity_x);
  const BandWidths dem_bands = widths(r.y, u_dem, &u_err, r.layer);
  const BandWidths fe_bands = widths(r.y, r.profiles.front().fe, nullptr, r.layer);
  r.bands.dem_verdict = dem_bands.verdict;
  r.bands.fe_verdict = fe_bands.verdict;
  r.bands.dem_localised = dem_bands.localised;
  r.bands.fe_localised = fe_bands.localised;
  r.bands.dem_centre = dem_bands.centre;
  r.bands.fe_centre = fe_bands.centre;
  r.bands.dem_peak_rate_y = peak_rate_y(r.y, u_dem, r.layer);
  r.bands.fe_peak_rate_y = peak_rate_y(r.y, r.profiles.front().fe, r.layer);
  r.velocity_block = dem.profile_noise.block_length[static_cast<std::size_t>(Field::velocity_x)];
  if (r.velocity_block == 0) r.velocity_block = 1;
  const auto& snaps = dem.profile_snapshots;
  const auto width_replicates =
      block_bootstrap(snaps.size(), r.velocity_block, options.replicates, options.seed, [&](const auto& chosen) {
        const auto w = widths_of(widths(r.y, snapshot_mean(snaps, Field::velocity_x, chosen), &u_err, r.layer));
        return std::vector<double>(w.begin(), w.end());
      });
  const auto dem_w = widths_of(dem_bands), fe_w = widths_of(fe_bands);
  for (std::size_t d = 0; d < 4; ++d) {
    std::vector<double> samples;
    for (const auto& rep : width_replicates) samples.push_back(rep[d]);
    const auto ci = interval_68(samples);
    r.bands.dem[d] = Estimate{dem_w[d], ci[0], ci[1]};
    r.bands.fe[d] = fe_w[d];
  }
}

// Short windows: every snapshot and every FE step of the window.
void Comparison::compare_short_windows() {
  const auto& snaps = dem.profile_snapshots;
  std::size_t dem_localised = 0, fe_localised = 0;
  for (const auto& s : snaps) {
    const BandWidths b = widths(r.y, dem_field(s, Field::velocity_x), nullptr, r.layer);
    dem_localised += b.localised ? 1 : 0;
    const auto w = widths_of(b);
    for (std::size_t d = 0; d < 4; ++d) r.instantaneous.dem[d].push_back(w[d]);
  }
  for (const std::size_t k : r.fe_steps) {
    const BandWidths b = widths(r.y, fe_velocity_steps[k], nullptr, r.layer);
    fe_localised += b.localised ? 1 : 0;
    const auto w = widths_of(b);
    for (std::size_t d = 0; d < 4; ++d) r.instantaneous.fe[d].push_back(w[d]);
  }
  for (std::size_t d = 0; d < 4; ++d)
    for (std::size_t q = 0; q < 3; ++q) {
      const double level = std::array<double, 3>{0.15865525393145707, 0.5, 0.8413447460685429}[q];
      r.instantaneous.dem_quantiles[d][q] = quantile(r.instantaneous.dem[d], level);
      r.instantaneous.fe_quantiles[d][q] = quantile(r.instantaneous.fe[d], level);
    }
  r.instantaneous.dem_localised_fraction = static_cast<double>(dem_localised) / static_cast<double>(snaps.size());
  r.instantaneous.fe_localised_fraction =
      r.fe_steps.empty() ? nan : static_cast<double>(fe_localised) / static_cast<double>(r.fe_steps.size());
}

// Rotation boundary layers: W(d) = C + A exp(−d/λ) from one mean radius (the
// centres of the plate's disks) to a quarter of the gap or 10 grain diameters, whichever
// is nearer, d the distance from each wall: a band at the mid-plane, which has its own
// W, stays out of the fit.
void Comparison::compare_boundary_layers() {
  const auto& snaps = dem.profile_snapshots;
  const ProfileComparison& W = r.profiles[3];
  const double block_w =
      std::max<std::size_t>(1, dem.profile_noise.block_length[static_cast<std::size_t>(Field::cosserat_rotation)]);
  for (int side = 0; side < 2; ++side) {
    BoundaryLayerComparison& out = side == 0 ? r.bottom : r.top;
    out.window_lo = 0.5 * r.grain_diameter;
    out.window_hi = std::min(0.25 * r.dem_gap, 10 * r.grain_diameter);
    std::vector<double> distance;
    for (const double y : r.y) distance.push_back(side == 0 ? y - r.dem_wall_bottom : r.dem_wall_top - y);
    const BoundaryLayerFit d = fit_boundary_layer(distance, W.dem, W.dem_error, out.window_lo, out.window_hi);
    const BoundaryLayerFit f = fit_boundary_layer(distance, W.fe, {}, out.window_lo, out.window_hi);
    const auto replicates = block_bootstrap(
        snaps.size(), static_cast<std::size_t>(block_w), options.replicates,
        options.seed + 1 + static_cast<std::uint64_t>(side), [&](const auto& chosen) {
          const auto w = scaled(snapshot_mean(snaps, Field::cosserat_rotation, chosen), 1 / W.dem_scale);
          return std::vector<double>{fit_boundary_layer(distance, w, W.dem_error, out.window_lo, out.window_hi).lambda};
        });
    std::vector<double> samples;
    for (const auto& rep : replicates) samples.push_back(rep[0]);
    const auto ci = interval_68(samples);
    out.dem = Estimate{d.lambda, ci[0], ci[1]};
    out.dem_amplitude = d.amplitude;
    out.dem_bounded = d.bounded;
    out.fe_lambda = f.lambda;
    out.fe_amplitude = f.amplitude;
    out.dem_offset = d.offset;
    out.fe_offset = f.offset;
    out.fe_bounded = f.bounded;
  }
}

// μ*(γ), h(γ) on the FE's strain points.
void Comparison::compare_curves() {
  StrainCurves& curves = r.curves;
  for (std::size_t k = 1; k < fe.steps.size(); ++k) {
    curves.fe_strain.push_back(step_strain[k]);
    curves.fe_mu.push_back(fe.steps[k].force_x / (fe.normal_pressure * fe.length));
    curves.fe_h.push_back(fe.height + fe.steps[k].top_displacement_y);
  }
  std::vector<double> h_series;
  for (std::size_t i = 0; i < run.shear_strain.size(); ++i)
    h_series.push_back(run.plate_top_y[i] - run.plate_bottom_y[i]);
  binned_series(run.shear_strain, run.mu_eff, curves.fe_strain, r.window_strain_lo, r.window_strain_hi, curves.dem_mu,
                curves.dem_mu_error, curves.dem_mu_tau);
  binned_series(run.shear_strain, h_series, curves.fe_strain, r.window_strain_lo, r.window_strain_hi, curves.dem_h,
                curves.dem_h_error, curves.dem_h_tau);
  curves.mu = discrepancy(curves.fe_mu, curves.dem_mu, curves.dem_mu_error, {});
  curves.h = discrepancy(curves.fe_h, curves.dem_h, curves.dem_h_error, {});
  r.dem_series_strain = run.shear_strain;
  r.dem_series_mu = run.mu_eff;
  r.dem_series_h = h_series;
}

}  // namespace

CompareResult compare(const homogenization::FieldsFile& dem, const io::RunRecord& run,
                      const continuum::FeFileContent& fe, const CompareOptions& options) {
  Comparison c{dem, run, fe, options, {}, {}, {}, {}, {}, {}};
  c.refuse_incomparable();
  c.describe_inputs();
  c.align_dem_window();
  c.align_fe_steps();
  c.choose_bins();
  c.compare_profiles();
  c.compare_band_widths();
  c.compare_short_windows();
  c.compare_boundary_layers();
  c.compare_curves();
  return c.r;
}

// --- Output.

void write_compare_h5(const fs::path& path, const CompareResult& r, const std::string& command_line) {
  io::write_hdf5_atomically(path, "gouge-compare 1", [&](const io::Hdf5Object& file) {
    file.set_attribute("fe", r.fe_path);
    file.set_attribute("fields", r.fields_path);
    file.set_attribute("run", r.run_path);
    file.set_attribute(io::run_id_attribute, r.run_id);
    file.set_attribute("fe_run_id", r.fe_run_id);
    file.set_attribute("cross_cell", static_cast<std::int64_t>(r.cross_cell ? 1 : 0));
    file.set_attribute("command", command_line);
    file.set_attribute("kernel", r.kernel);
    file.set_attribute("width", r.width);
    file.set_attribute("support_1d", r.support);
    file.set_attribute("grain_diameter", r.grain_diameter);
    file.set_attribute("cell_length", r.cell_length);
    file.set_attribute("dem_gap", r.dem_gap);
    file.set_attribute("dem_wall_bottom", r.dem_wall_bottom);
    file.set_attribute("dem_wall_top", r.dem_wall_top);
    file.set_attribute("fe_height", r.fe_height);
    file.set_attribute("fe_gap", r.fe_gap);
    file.set_attribute("offset", r.offset);
    file.set_attribute("dem_velocity", r.dem_velocity);
    file.set_attribute("fe_velocity", r.fe_velocity);
    file.set_attribute("dem_pressure", r.dem_pressure);
    file.set_attribute("fe_pressure", r.fe_pressure);
    file.set_attribute("window_strain_lo", r.window_strain_lo);
    file.set_attribute("window_strain_hi", r.window_strain_hi);
    file.set_attribute("snapshots", static_cast<std::int64_t>(r.snapshots));
    file.set_attribute("velocity_block", static_cast<std::int64_t>(r.velocity_block));
    file.set_attribute("steps_coincide", static_cast<std::int64_t>(r.steps_coincide ? 1 : 0));
    file.set_attribute("stress_sign", std::string("compression positive; sigma_ij: i face normal, j force (DEM)"));
    file.set_attribute("rotation_sign", std::string("counter-clockwise positive; rates"));

    const io::Hdf5Object fe_window = file.create_group("fe_window");
    std::vector<std::int64_t> steps(r.fe_steps.begin(), r.fe_steps.end());
    fe_window.write("steps", steps);
    fe_window.write("weights", r.fe_weights);

    const io::Hdf5Object profile = file.create_group("profile");
    profile.write("y", r.y);
    std::vector<std::uint8_t> layer(r.layer.begin(), r.layer.end()), bulk(r.bulk.begin(), r.bulk.end());
    profile.write("layer", layer);
    profile.write("bulk", bulk);
    for (const ProfileComparison& p : r.profiles) {
      const io::Hdf5Object g = profile.create_group(p.name);
      g.set_attribute("meaning", p.meaning);
      g.set_attribute("dem_scale", p.dem_scale);
      g.set_attribute("fe_scale", p.fe_scale);
      g.write("dem", p.dem);
      g.write("dem_error", p.dem_error);
      g.write("fe_observed", p.fe);
      const io::Hdf5Object d = g.create_group("discrepancy");
      d.set_attribute("rms_z", p.discrepancy.rms_z);
      d.set_attribute("mean_z", p.discrepancy.mean_z);
      d.set_attribute("max_abs_z", p.discrepancy.max_abs_z);
      d.set_attribute("rms_difference", p.discrepancy.rms_difference);
      d.set_attribute("points", static_cast<std::int64_t>(p.discrepancy.points));
    }

    const io::Hdf5Object bands = file.create_group("band_widths");
    bands.set_attribute("dem_verdict", r.bands.dem_verdict);
    bands.set_attribute("fe_verdict", r.bands.fe_verdict);
    bands.set_attribute("dem_localised", static_cast<std::int64_t>(r.bands.dem_localised));
    bands.set_attribute("fe_localised", static_cast<std::int64_t>(r.bands.fe_localised));
    bands.set_attribute("dem_centre", r.bands.dem_centre);
    bands.set_attribute("fe_centre", r.bands.fe_centre);
    bands.set_attribute("dem_peak_rate_y", r.bands.dem_peak_rate_y);
    bands.set_attribute("fe_peak_rate_y", r.bands.fe_peak_rate_y);
    const io::Hdf5Object inst = file.create_group("instantaneous");
    inst.set_attribute("dem_localised_fraction", r.instantaneous.dem_localised_fraction);
    inst.set_attribute("fe_localised_fraction", r.instantaneous.fe_localised_fraction);
    for (std::size_t d = 0; d < 4; ++d) {
      const io::Hdf5Object g = bands.create_group(width_definitions[d]);
      g.set_attribute("dem", r.bands.dem[d].value);
      g.set_attribute("dem_lo", r.bands.dem[d].lo);
      g.set_attribute("dem_hi", r.bands.dem[d].hi);
      g.set_attribute("fe", r.bands.fe[d]);
      const io::Hdf5Object i = inst.create_group(width_definitions[d]);
      i.write("dem", r.instantaneous.dem[d]);
      i.write("fe", r.instantaneous.fe[d]);
      i.write("dem_quantiles",
              std::vector<double>(r.instantaneous.dem_quantiles[d].begin(), r.instantaneous.dem_quantiles[d].end()));
      i.write("fe_quantiles",
              std::vector<double>(r.instantaneous.fe_quantiles[d].begin(), r.instantaneous.fe_quantiles[d].end()));
    }

    const io::Hdf5Object layers = file.create_group("boundary_layer");
    for (int side = 0; side < 2; ++side) {
      const BoundaryLayerComparison& b = side == 0 ? r.bottom : r.top;
      const io::Hdf5Object g = layers.create_group(side == 0 ? "bottom" : "top");
      g.set_attribute("window_lo", b.window_lo);
      g.set_attribute("window_hi", b.window_hi);
      g.set_attribute("dem_lambda", b.dem.value);
      g.set_attribute("dem_lambda_lo", b.dem.lo);
      g.set_attribute("dem_lambda_hi", b.dem.hi);
      g.set_attribute("dem_amplitude", b.dem_amplitude);
      g.set_attribute("dem_bounded", static_cast<std::int64_t>(b.dem_bounded));
      g.set_attribute("fe_lambda", b.fe_lambda);
      g.set_attribute("fe_amplitude", b.fe_amplitude);
      g.set_attribute("dem_offset", b.dem_offset);
      g.set_attribute("fe_offset", b.fe_offset);
      g.set_attribute("fe_bounded", static_cast<std::int64_t>(b.fe_bounded));
    }

    const io::Hdf5Object curves = file.create_group("strain_curves");
    const StrainCurves& c = r.curves;
    curves.write("fe_strain", c.fe_strain);
    curves.write("fe_mu", c.fe_mu);
    curves.write("fe_h", c.fe_h);
    curves.write("dem_mu", c.dem_mu);
    curves.write("dem_mu_error", c.dem_mu_error);
    curves.write("dem_h", c.dem_h);
    curves.write("dem_h_error", c.dem_h_error);
    curves.write("dem_series_strain", r.dem_series_strain);
    curves.write("dem_series_mu", r.dem_series_mu);
    curves.write("dem_series_h", r.dem_series_h);
    curves.set_attribute("dem_mu_tau", c.dem_mu_tau);
    curves.set_attribute("dem_h_tau", c.dem_h_tau);
    for (int k = 0; k < 2; ++k) {
      const Discrepancy& d = k == 0 ? c.mu : c.h;
      const io::Hdf5Object g = curves.create_group(k == 0 ? "discrepancy_mu" : "discrepancy_h");
      g.set_attribute("rms_z", d.rms_z);
      g.set_attribute("mean_z", d.mean_z);
      g.set_attribute("max_abs_z", d.max_abs_z);
      g.set_attribute("rms_difference", d.rms_difference);
      g.set_attribute("points", static_cast<std::int64_t>(d.points));
    }
  });
}

std::string compare_markdown(const CompareResult& r) {
  std::ostringstream s;
  const double d = r.grain_diameter;
  const auto f = [](double v, int p = 3) {
    std::ostringstream o;
    if (!std::isfinite(v))
      o << "–";
    else
      o << std::setprecision(p) << v;
    return o.str();
  };
  s << "# gouge compare\n\nWritten by gouge " << gouge::version << ".  \n"
    << "FE: `" << r.fe_path << "`  \nDEM fields: `" << r.fields_path << "`  \nDEM run: `" << r.run_path << "`\n\n"
    << "Window: shear strain " << f(r.window_strain_lo, 4) << " to " << f(r.window_strain_hi, 4) << " (" << r.snapshots
    << " snapshots; " << r.fe_steps.size() << " FE steps inside). Kernel " << r.kernel << ", w = " << f(r.width, 4)
    << ". DEM gap " << f(r.dem_gap, 5) << ", FE H " << f(r.fe_height, 5) << " (" << f(r.fe_gap, 5)
    << " under p0; mid-planes aligned, offset " << f(r.offset, 4)
    << "). Lengths in R0; widths also in mean grain diameters d = " << f(d, 4) << ".\n\n";
  s << "## Band widths (time average)\n\n| definition | DEM | DEM 68 % | FE (observed, no noise) | DEM / d | FE / d |\n"
       "|---|---|---|---|---|---|\n";
  for (std::size_t k = 0; k < 4; ++k)
    s << "| " << width_definitions[k] << " | " << f(r.bands.dem[k].value) << " | [" << f(r.bands.dem[k].lo) << ", "
      << f(r.bands.dem[k].hi) << "] | " << f(r.bands.fe[k]) << " | " << f(r.bands.dem[k].value / d) << " | "
      << f(r.bands.fe[k] / d) << " |\n";
  s << "\nDEM: " << r.bands.dem_verdict << "  \nFE: " << r.bands.fe_verdict << "\n\n";
  s << "## Band widths per snapshot / per FE step (16 %, 50 %, 84 %)\n\n| definition | DEM | FE |\n|---|---|---|\n";
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& a = r.instantaneous.dem_quantiles[k];
    const auto& b = r.instantaneous.fe_quantiles[k];
    s << "| " << width_definitions[k] << " | " << f(a[0]) << ", " << f(a[1]) << ", " << f(a[2]) << " | " << f(b[0])
      << ", " << f(b[1]) << ", " << f(b[2]) << " |\n";
  }
  s << "\nLocalised: DEM " << f(100 * r.instantaneous.dem_localised_fraction) << " % of snapshots, FE "
    << f(100 * r.instantaneous.fe_localised_fraction) << " % of steps.\n\n";
  s << "## Rotation boundary layers, W(d) = C + A exp(-d/λ), d from " << f(r.bottom.window_lo) << " to "
    << f(r.bottom.window_hi) << " from the wall\n\n| plate | DEM λ | DEM 68 % | FE λ | DEM λ / d | FE λ / d |\n"
    << "|---|---|---|---|---|---|\n";
  for (int side = 0; side < 2; ++side) {
    const BoundaryLayerComparison& b = side == 0 ? r.bottom : r.top;
    s << "| " << (side == 0 ? "bottom" : "top") << " | " << f(b.dem.value) << (b.dem_bounded ? "" : " (not resolved)")
      << " | [" << f(b.dem.lo) << ", " << f(b.dem.hi) << "] | " << f(b.fe_lambda)
      << (b.fe_bounded ? "" : " (not resolved)") << " | " << f(b.dem.value / d) << " | " << f(b.fe_lambda / d)
      << " |\n";
  }
  s << "\n## Discrepancy: RMS of (FE - DEM) / σ_DEM\n\n| quantity | RMS z | mean z | max abs z | RMS (FE - DEM) | "
       "points |\n|---|---|---|---|---|---|\n";
  const auto row = [&](const std::string& name, const Discrepancy& x) {
    s << "| " << name << " | " << f(x.rms_z) << " | " << f(x.mean_z) << " | " << f(x.max_abs_z) << " | "
      << f(x.rms_difference) << " | " << x.points << " |\n";
  };
  for (const ProfileComparison& p : r.profiles) row(p.name + " (" + p.meaning + ")", p.discrepancy);
  row("mu*(gamma)", r.curves.mu);
  row("h(gamma)", r.curves.h);
  s << "\nProfiles over the bulk bins (a kernel support and a grain diameter inside each wall); μ*, h over the FE's "
       "strain points inside the DEM's shear stage.\n";
  return s.str();
}

std::string compare_csv(const CompareResult& r) {
  std::ostringstream s;
  s << std::setprecision(10);
  s << "section,quantity,dem,dem_lo,dem_hi,fe,unit\n";
  const auto num = [](double v) {
    std::ostringstream o;
    o << std::setprecision(10);
    if (std::isfinite(v))
      o << v;
    else
      o << "nan";
    return o.str();
  };
  for (std::size_t k = 0; k < 4; ++k)
    s << "band_width," << width_definitions[k] << "," << num(r.bands.dem[k].value) << "," << num(r.bands.dem[k].lo)
      << "," << num(r.bands.dem[k].hi) << "," << num(r.bands.fe[k]) << ",R0\n";
  for (std::size_t k = 0; k < 4; ++k) {
    const auto& a = r.instantaneous.dem_quantiles[k];
    const auto& b = r.instantaneous.fe_quantiles[k];
    s << "instantaneous_width," << width_definitions[k] << "," << num(a[1]) << "," << num(a[0]) << "," << num(a[2])
      << "," << num(b[1]) << ",R0 (median; 16-84 % of snapshots)\n";
  }
  for (int side = 0; side < 2; ++side) {
    const BoundaryLayerComparison& b = side == 0 ? r.bottom : r.top;
    s << "boundary_layer," << (side == 0 ? "bottom" : "top") << "," << num(b.dem.value) << "," << num(b.dem.lo) << ","
      << num(b.dem.hi) << "," << num(b.fe_lambda) << ",R0\n";
  }
  for (const ProfileComparison& p : r.profiles)
    s << "discrepancy_rms_z," << p.name << ",,,," << num(p.discrepancy.rms_z) << ",1\n";
  s << "discrepancy_rms_z,mu,,,," << num(r.curves.mu.rms_z) << ",1\n";
  s << "discrepancy_rms_z,h,,,," << num(r.curves.h.rms_z) << ",1\n";
  return s.str();
}

}  // namespace gouge::coupling
