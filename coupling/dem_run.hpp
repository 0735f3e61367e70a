#pragma once
// What the calibration and the comparison read of a DEM run (run.h5, docs/data-format.md):
// the cell, the load, the shear stage's μ*(γ) and gap h(γ), the critical-state summary
// and, when the run had one, the elastic probe. Read through the project's HDF5 layer
// only: coupling/ sees the DEM through its file, not its code.
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace gouge::coupling {

struct ElasticProbe {
  double shear_modulus = 0, shear_modulus_err = 0;
  double constrained_modulus = 0, constrained_modulus_err = 0;
  double poisson_ratio = 0, poisson_ratio_err = 0;
};

struct DemRun {
  std::filesystem::path path;
  std::string run_id;  // the run's identity (io/run_identity.hpp); empty in files before it
  std::string status;  // the run's /summary@status
  double cell_length = 0, pressure = 0, shear_velocity = 0, mean_radius = 1;
  bool rotation = true;
  // The shear stage, one entry per sample: γ, μ* = F_t/F_n, gap h = top − bottom plate.
  std::vector<double> strain, mu, gap, bottom_y;
  std::vector<double> void_ratio;  // e = (L h − A_d)/A_d per sample; empty in files without it
  double mu_s = 0, mu_s_err = 0, critical_state_start_strain = 0;
  std::optional<ElasticProbe> probe;
  double initial_gap() const { return gap.empty() ? 0.0 : gap.front(); }
  // The mean mid-plane y of the plates over shear strains [a, b].
  double mid_plane(double a, double b) const;
  double mean_gap(double a, double b) const;
};

// Throws io::InputError naming the file and what is missing (not a run file, no shear
// stage, a series absent).
DemRun load_dem_run(const std::filesystem::path& path);

// The noise of a stationary series: its standard deviation σ (n − 1) and integrated
// correlation time τ in samples (1 where undefined). A mean of n of its samples has the
// error σ √(min(1, τ/n)): about n/τ independent samples, at most one fluctuation when
// n < τ (the samples' own scatter would understate it there). Used by the calibration's
// binned curves and by the comparison's per-step means.
struct StationaryNoise {
  double sigma = 0, tau = 1;
  double error_of_mean(double n) const { return sigma * std::sqrt(std::min(1.0, tau / n)); }
};
StationaryNoise stationary_noise(const std::vector<double>& stationary);

// A curve of the run averaged over strain bins of `bin_width` up to `strain_max`, each
// with a standard error that accounts for the correlation of successive samples:
// σ √(min(1, τ/n)), σ the standard deviation and τ the integrated correlation time (in
// samples) of the stationary part of the series (strain >= `stationary_from`), n the
// bin's samples. The stationary fluctuation stands for the whole curve's noise.
struct BinnedCurve {
  std::vector<double> strain, value, error;
  double correlation_time = 1;  // samples
  double fluctuation = 0;       // σ
  // Each bin's value is the mean of the samples in (lo, lo + bin_width]; 0: point values.
  double bin_width = 0;
};
BinnedCurve bin_curve(const std::vector<double>& strain, const std::vector<double>& value, double bin_width,
                      double strain_max, double stationary_from);

}  // namespace gouge::coupling
