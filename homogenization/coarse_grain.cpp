#include "coarse_grain.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "discrete_quantities.hpp"
#include "field_sums.hpp"

namespace gouge::homogenization {
namespace {

template <class T>
std::string str(T v) {
  std::ostringstream o;
  o << v;
  return o.str();
}

void check_snapshot(const dem::Snapshot& s, std::size_t index) {
  const std::size_t n = s.x.size(), c = s.contact_i.size();
  const bool disks_ok =
      s.y.size() == n && s.radius.size() == n && s.vx.size() == n && s.vy.size() == n && s.spin.size() == n;
  const bool contacts_ok = s.contact_j.size() == c && s.normal_force.size() == c && s.tangential_force.size() == c;
  if (!disks_ok || !contacts_ok || n == 0)
    throw std::runtime_error("snapshot " + str(index) +
                             " is incomplete (disk or contact arrays missing or of unequal "
                             "length, or no disks)");
}

}  // namespace

CoarseGrainLayout coarse_grain_layout(const dem::Snapshot& first, double extent_lo, double extent_hi,
                                      double cell_length, const CoarseGrainOptions& o) {
  check_snapshot(first, 0);
  if (!(cell_length > 0)) throw std::runtime_error("the cell length must be positive");
  CoarseGrainLayout r;
  // Mean radius of the free disks of the first snapshot (all disks if none is free).
  {
    const dem::Snapshot& s = first;
    double sum = 0;
    std::size_t count = 0;
    for (std::size_t p = 0; p < s.radius.size(); ++p)
      if (s.kind.size() != s.radius.size() || s.kind[p] == 0) {
        sum += s.radius[p];
        ++count;
      }
    if (count == 0)
      for (double rad : s.radius) sum += rad, ++count;
    r.mean_radius = sum / static_cast<double>(count);
  }
  if (o.fields.none()) throw io::InputError("option", "fields", "(none)", "empty: ask for at least one field");
  if (!(o.gaussian_cutoff >= 2 && o.gaussian_cutoff <= 6))
    throw io::InputError("option", "gaussian_cutoff", str(o.gaussian_cutoff),
                         "out of range: the Gaussian cutoff multiple must be in [2, 6]");
  const double width = o.width > 0 ? o.width : r.mean_radius;
  if (!(o.width >= 0) || !std::isfinite(o.width))
    throw io::InputError("option", "width", str(o.width), "out of range: it must be > 0 (or 0 for the default)");
  if (width < 0.1 * r.mean_radius)
    throw io::InputError("option", "width", str(width),
                         "smaller than allows a meaningful field: the allowed range is [" + str(0.1 * r.mean_radius) +
                             ", ...] (0.1 × the mean disk radius " + str(r.mean_radius) + ")");
  r.kernel = Kernel(o.kernel, width, o.gaussian_cutoff);
  const double support = std::max(r.kernel.support_2d(), r.kernel.support_1d());
  if (r.kernel.support_2d() >= 0.5 * cell_length)
    throw io::InputError("option", "width", str(width),
                         "too large: the kernel's support " + str(r.kernel.support_2d()) +
                             " must stay below half the cell length " + str(0.5 * cell_length) + " (allowed width < " +
                             str(width * 0.5 * cell_length / r.kernel.support_2d()) + ")");

  double y_lo = o.y_lo, y_hi = o.y_hi;
  if (!o.y_range_given) {
    y_lo = extent_lo - support;
    y_hi = extent_hi + support;
  } else if (!(y_hi > y_lo)) {
    throw io::InputError("option", "y_range", str(y_lo) + ":" + str(y_hi), "empty: LO must be below HI");
  }

  auto check_count = [](const char* field, long value, long lo, long hi) {
    if (value < lo || value > hi)
      throw io::InputError("option", field, str(value), "out of range: allowed [" + str(lo) + ", " + str(hi) + "]");
  };
  const int auto_nx = static_cast<int>(std::ceil(cell_length / (0.5 * width)));
  const int auto_ny = static_cast<int>(std::ceil((y_hi - y_lo) / (0.5 * width)));
  const int auto_bins = static_cast<int>(std::ceil((y_hi - y_lo) / (0.25 * width)));
  r.grid = Grid2D{cell_length, y_lo, y_hi, o.nx > 0 ? o.nx : std::min(auto_nx, 4096),
                  o.ny > 0 ? o.ny : std::min(auto_ny, 4096)};
  r.profile = Profile{cell_length, y_lo, y_hi, o.profile_bins > 0 ? o.profile_bins : std::min(auto_bins, 100000)};
  check_count("nx", r.grid.nx, 1, 4096);
  check_count("ny", r.grid.ny, 1, 4096);
  check_count("profile_bins", r.profile.n, 1, 100000);
  const double spacing = std::max(r.grid.dx(), r.grid.dy());
  if (width < 0.5 * spacing)
    throw io::InputError("option", "width", str(width),
                         "smaller than allows a meaningful field on this grid: the kernel would fall between nodes "
                         "of spacing " +
                             str(spacing) + "; allowed width >= " + str(0.5 * spacing) + " (or refine the grid)");
  if (width < 0.5 * r.profile.dy())
    throw io::InputError("option", "width", str(width),
                         "smaller than half the profile bin " + str(r.profile.dy()) +
                             "; allowed width >= " + str(0.5 * r.profile.dy()) + " (or raise the profile bins)");

  return r;
}

SnapshotSums snapshot_sums(const CoarseGrainLayout& layout, const dem::Snapshot& s, double cell_length, double density,
                           const SumGroups& groups, bool with_grid) {
  const DiskQuantities disks = disk_quantities(s, density);
  const std::vector<ContactQuantities> contacts =
      groups.contacts() ? contact_quantities(s, cell_length) : std::vector<ContactQuantities>{};
  return {with_grid ? accumulate(layout.grid, layout.kernel, s, disks, contacts, groups) : FieldSums(),
          accumulate(layout.profile, layout.kernel, s, disks, contacts, groups)};
}

bool needs_contacts(const FieldSet& fields) { return sum_groups(sums_needed(fields)).contacts(); }

CoarseGrainResult coarse_grain(const std::vector<dem::Snapshot>& snapshots, const std::vector<std::size_t>& indices,
                               double cell_length, double density, const CoarseGrainOptions& o) {
  if (indices.empty()) throw std::runtime_error("the time window is empty: no snapshot to coarse-grain");
  for (std::size_t k : indices) {
    if (k >= snapshots.size()) throw std::runtime_error("snapshot index " + str(k) + " out of range");
    check_snapshot(snapshots[k], k);
  }
  CoarseGrainResult r;
  r.density = density;
  r.fields = o.fields;
  // Layer extent over the window.
  double y_lo = 1e300, y_hi = -1e300;
  for (std::size_t k : indices) {
    const dem::Snapshot& s = snapshots[k];
    for (std::size_t p = 0; p < s.y.size(); ++p) {
      y_lo = std::min(y_lo, s.y[p] - s.radius[p]);
      y_hi = std::max(y_hi, s.y[p] + s.radius[p]);
    }
  }
  const CoarseGrainLayout layout = coarse_grain_layout(snapshots[indices.front()], y_lo, y_hi, cell_length, o);
  r.kernel = layout.kernel;
  r.grid = layout.grid;
  r.profile = layout.profile;
  r.mean_radius = layout.mean_radius;

  FieldSums grid_total(r.grid.size()), profile_total(r.profile.size());
  const bool noise = o.bootstrap_replicates > 0 && indices.size() >= 2;
  const SumGroups groups = sum_groups(sums_needed(o.fields));
  std::vector<FieldSums> profile_sums;
  std::size_t done = 0;
  for (std::size_t k : indices) {
    const dem::Snapshot& s = snapshots[k];
    const auto [g, p] = snapshot_sums(layout, s, cell_length, density, groups);
    grid_total.add(g);
    profile_total.add(p);
    if (noise) profile_sums.push_back(p);
    if (o.per_snapshot) {
      r.grid_snapshots.push_back(derive_fields(g, false, o.fields));
      r.profile_snapshots.push_back(derive_fields(p, true, o.fields));
    }
    r.window.push_back(SnapshotInfo{k, static_cast<long long>(s.step), s.time, s.shear_strain, s.stage});
    ++done;
    if (o.progress) o.progress(done, indices.size());
  }
  const double inv = 1.0 / static_cast<double>(indices.size());
  grid_total.scale(inv);
  profile_total.scale(inv);
  r.grid_mean = derive_fields(grid_total, false, o.fields);
  r.profile_mean = derive_fields(profile_total, true, o.fields);
  if (noise) {
    r.profile_noise = homogenization::profile_noise(profile_sums, o.bootstrap_replicates, 1, 0, o.fields);
    r.has_profile_noise = true;
  }
  return r;
}

CoarseGrainResult coarse_grain(const RunInput& run, const CoarseGrainOptions& options) {
  if (!run.contacts_read && needs_contacts(options.fields))
    throw std::logic_error("coarse_grain: the fields asked for need contacts the run input was read without");
  const std::vector<std::size_t> indices =
      select_snapshots(run.snapshots, options.window, run.critical_state_start_strain);
  return coarse_grain(run.snapshots, indices, run.cell_length, run.density, options);
}

}  // namespace gouge::homogenization
