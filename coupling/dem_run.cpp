#include "coupling/dem_run.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "coupling/compare.hpp"
#include "dem/io/run_file.hpp"
#include "homogenization/profile_noise.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "stats/correlated_series.hpp"

namespace gouge::coupling {

namespace {
double mean_over(const std::vector<double>& strain, const std::vector<double>& v, double a, double b) {
  double sum = 0;
  std::size_t n = 0;
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (strain[i] >= a && strain[i] <= b) {
      sum += v[i];
      ++n;
    }
  if (n == 0)
    throw io::InputError("option", "strain window", std::to_string(a) + ":" + std::to_string(b),
                         "a range of shear strains the run's shear stage covers");
  return sum / static_cast<double>(n);
}
}  // namespace

double DemRun::mid_plane(double a, double b) const {
  std::vector<double> mid(gap.size());
  for (std::size_t i = 0; i < gap.size(); ++i) mid[i] = bottom_y[i] + 0.5 * gap[i];
  return mean_over(strain, mid, a, b);
}

double DemRun::mean_gap(double a, double b) const { return mean_over(strain, gap, a, b); }

DemRun load_dem_run(const std::filesystem::path& path) {
  const io::RunRecord record = io::read_run_record(path);
  if (!record.has_summary)
    throw io::InputError("file", "RUN.h5", path.string(), "a complete run file of `gouge dem` (it has no /summary)");
  DemRun run;
  run.path = path;
  run.run_id = record.run_id;
  run.status = record.status;
  run.cell_length = record.cell_length;
  run.pressure = record.pressure;
  run.shear_velocity = record.shear_velocity;
  run.mean_radius = record.mean_radius;
  run.rotation = record.rotation;
  run.strain = record.shear_strain;
  run.mu = record.mu_eff;
  run.bottom_y = record.plate_bottom_y;
  run.void_ratio = record.void_ratio;
  for (std::size_t i = 0; i < record.plate_top_y.size(); ++i)
    run.gap.push_back(record.plate_top_y[i] - record.plate_bottom_y[i]);
  run.mu_s = record.mu_s;
  run.mu_s_err = record.mu_s_err;
  run.critical_state_start_strain = record.critical_state_start_strain;
  if (const auto& p = record.probe)
    run.probe = ElasticProbe{p->shear_modulus,           p->shear_modulus_err, p->constrained_modulus,
                             p->constrained_modulus_err, p->poisson_ratio,     p->poisson_ratio_err};
  if (run.strain.size() < 20)
    throw io::InputError("file", "RUN.h5", path.string(), "a run with a shear stage of at least 20 samples");
  return run;
}

StationaryNoise stationary_noise(const std::vector<double>& stationary) {
  StationaryNoise noise;
  if (stationary.size() < 2) return noise;
  double m = 0;
  for (const double v : stationary) m += v;
  m /= static_cast<double>(stationary.size());
  double s2 = 0;
  for (const double v : stationary) s2 += (v - m) * (v - m);
  noise.sigma = std::sqrt(s2 / static_cast<double>(stationary.size() - 1));
  const double tau = stats::integrated_correlation_time(stationary);
  noise.tau = std::isfinite(tau) ? std::max(1.0, tau) : 1.0;
  return noise;
}

BinnedCurve bin_curve(const std::vector<double>& strain, const std::vector<double>& value, double bin_width,
                      double strain_max, double stationary_from) {
  BinnedCurve out;
  std::vector<double> stationary;
  for (std::size_t i = 0; i < strain.size(); ++i)
    if (strain[i] >= stationary_from) stationary.push_back(value[i]);
  if (stationary.size() < 10) stationary = value;
  const StationaryNoise noise = stationary_noise(stationary);
  out.correlation_time = noise.tau;
  out.fluctuation = noise.sigma;
  out.bin_width = bin_width;
  const auto bins = static_cast<std::size_t>(std::floor(strain_max / bin_width + 1e-9));
  for (std::size_t b = 0; b < bins; ++b) {
    const double lo = b * bin_width, hi = lo + bin_width;
    double s = 0, g = 0;
    std::size_t n = 0;
    for (std::size_t i = 0; i < strain.size(); ++i)
      if (strain[i] > lo && strain[i] <= hi) {
        s += value[i];
        g += strain[i];
        ++n;
      }
    if (n < 3) continue;
    out.strain.push_back(g / n);
    out.value.push_back(s / n);
    out.error.push_back(noise.error_of_mean(static_cast<double>(n)));
  }
  return out;
}

}  // namespace gouge::coupling
