#include "coupling/initial_state.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "dem/time_series.hpp"
#include "homogenization/coarse_grain.hpp"
#include "io/input_error.hpp"

namespace gouge::coupling {

InitialState initial_state(const std::filesystem::path& run_file, const DemRun& run, const std::size_t points) {
  if (run.void_ratio.empty() || run.gap.empty())
    throw io::InputError("file", "RUN.h5", run_file.string(),
                         "a run with a void-ratio series (/timeseries/void_ratio) for the initial state");
  const homogenization::RunInput input = homogenization::read_run_input(run_file, false);
  // The last snapshot before the first of the shear stage.
  const int shear = static_cast<int>(dem::Stage::shear);
  std::size_t chosen = input.snapshots.size();
  for (std::size_t k = 0; k < input.snapshots.size(); ++k) {
    if (input.snapshots[k].stage == shear) break;
    chosen = k;
  }
  if (chosen == input.snapshots.size())
    throw io::InputError("file", "RUN.h5", run_file.string(),
                         "a snapshot before the shear stage (the relaxed packing) for the initial state");
  InitialState out;
  out.snapshot = chosen;
  homogenization::CoarseGrainOptions options;
  options.kernel = homogenization::KernelType::gaussian;
  options.width = out.kernel_width = 2 * run.mean_radius;
  options.bootstrap_replicates = 0;
  options.per_snapshot = false;
  options.fields = homogenization::FieldSet().set(static_cast<std::size_t>(homogenization::Field::solid_fraction));
  const homogenization::CoarseGrainResult cg =
      homogenization::coarse_grain(input.snapshots, {chosen}, input.cell_length, input.density, options);
  const std::vector<double>& phi = cg.profile_mean[static_cast<std::size_t>(homogenization::Field::solid_fraction)];
  if (cg.profile.size() < 2 || phi.size() != cg.profile.size())
    throw io::InputError("file", "RUN.h5", run_file.string(),
                         "a snapshot before the shear whose coarse-grained profile has at least 2 bins");
  const auto phi_at = [&](const double y) {
    // Linear between the profile's bins.
    const double t = std::clamp((y - cg.profile.y(0)) / cg.profile.dy(), 0.0, static_cast<double>(cg.profile.n - 1));
    const std::size_t k = std::min(static_cast<std::size_t>(t), cg.profile.size() - 2);
    return phi[k] + (t - static_cast<double>(k)) * (phi[k + 1] - phi[k]);
  };
  const double bottom = run.bottom_y.front(), gap = run.gap.front();
  // The kernel reaches past the plates' line into the empty space beyond it, where it sees
  // no disks: within its support and a radius of the plates' line the profile is the
  // kernel's, not the packing's (measured on the dense 400-disk cell: e 0.26 there against
  // 0.16-0.20 inside, at 4 R0 still 0.23).
  out.boundary_layer = options.gaussian_cutoff * out.kernel_width + run.mean_radius;
  const double lo = std::min(0.5, out.boundary_layer / gap), hi = 1 - lo;
  for (std::size_t k = 0; k < points; ++k) {
    const double f = static_cast<double>(k) / static_cast<double>(points - 1);
    const double phi_k = phi_at(bottom + std::clamp(f, lo, hi) * gap);
    if (!(phi_k > 0 && phi_k < 1))
      throw io::InputError("file", "RUN.h5", run_file.string(),
                           "a packing whose solid fraction lies in (0, 1) across the gap (it is " +
                               std::to_string(phi_k) + " at y/h = " + std::to_string(f) + ")");
    out.profile.emplace_back(f, 1 / phi_k - 1);
  }
  out.shift = run.void_ratio.front() - continuum::mean_void_ratio(out.profile);
  for (auto& point : out.profile) point.second += out.shift;
  continuum::validate(out.profile, "initial void-ratio profile of " + run_file.string());
  std::ostringstream s;
  s << "solid fraction of snapshot " << chosen << " (stage " << input.snapshots[chosen].stage
    << ", the last before the shear), Gaussian of width " << out.kernel_width << ", held within " << out.boundary_layer
    << " of each plate, shifted by " << out.shift << " to the series' e0 " << run.void_ratio.front();
  out.source = s.str();
  return out;
}

}  // namespace gouge::coupling
