#include "coarse_grain.hpp"
#include "io/machine_memory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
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

// "61.3 GiB".
std::string gib(double bytes) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g GiB", bytes / (1024.0 * 1024.0 * 1024.0));
  return text;
}

// The bytes a coarse-graining of `snapshots` snapshots on `layout` holds at its peak,
// from what coarse_grain and write_fields_file allocate per grid node or profile bin (8
// bytes a number): while summing, the window's running kernel sums and one snapshot's
// (sum_count each), the field_count fields derive_fields computes before it keeps the
// selected F, and the F fields of every snapshot kept; while writing fields.h5, those
// fields and the mean about 3.5 times (the result, the file built in memory, its image,
// and HDF5's growth of the former; measured 3.3). The profile's bootstrap keeps every
// snapshot's sums. Measured on gouge cg of a 119-disk run, 3 snapshots, all fields: grids
// 512 x 512 to 2048 x 1024 peak at 460 numbers a node with per-snapshot fields (estimate
// 490) and 108 without (estimate 123), beside about 170 MB of program and snapshots
// (docs/data-format-cg.md, "Memory").
double peak_bytes(const CoarseGrainLayout& layout, std::size_t snapshots, const CoarseGrainOptions& o) {
  const double fields = static_cast<double>(o.fields.count()), sums = static_cast<double>(sum_count);
  const double kept = o.per_snapshot ? static_cast<double>(snapshots) : 0.0;
  const double summing = 2.0 * sums + static_cast<double>(field_count) + kept * fields;
  const double writing = 3.5 * (kept + 1.0) * fields;
  const double per_point = std::max(summing, writing);
  const double noise = o.bootstrap_replicates > 0 && snapshots >= 2 ? static_cast<double>(snapshots) * sums : 0.0;
  const double nodes = static_cast<double>(layout.grid.nx) * static_cast<double>(layout.grid.ny);
  return 8.0 * (nodes * per_point + static_cast<double>(layout.profile.n) * (per_point + noise));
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
  if (!(o.width >= 0) || !std::isfinite(o.width))
    throw io::InputError("option", "width", str(o.width), "out of range: it must be > 0 (or 0 for the default)");
  const double width = o.width > 0 ? o.width : r.mean_radius;
  const bool default_width = !(o.width > 0);
  const std::string width_text = str(width) + (default_width ? " (the default, the mean disk radius)" : "");
  if (width < 0.1 * r.mean_radius)
    throw io::InputError("option", "width", str(width),
                         "smaller than allows a meaningful field: the allowed range is [" + str(0.1 * r.mean_radius) +
                             ", ...] (0.1 × the mean disk radius " + str(r.mean_radius) + ")");
  // The support in widths, from a kernel of width 1: the bound on w is then a quotient of
  // finite numbers, also for a w whose support would overflow.
  const double support_per_width = Kernel(o.kernel, 1.0, o.gaussian_cutoff).support_2d();
  const double widest = 0.5 * cell_length / support_per_width;
  if (!(width < widest))
    throw io::InputError("option", "width", width_text,
                         "too large: the kernel's support " + str(support_per_width) +
                             " w must stay below half the cell length " + str(0.5 * cell_length) +
                             " (allowed width < " + str(widest) + ")");
  r.kernel = Kernel(o.kernel, width, o.gaussian_cutoff);
  const double support = std::max(r.kernel.support_2d(), r.kernel.support_1d());

  double y_lo = o.y_lo, y_hi = o.y_hi;
  if (!o.y_range_given) {
    y_lo = extent_lo - support;
    y_hi = extent_hi + support;
  } else if (!std::isfinite(y_lo) || !std::isfinite(y_hi) || !std::isfinite(y_hi - y_lo)) {
    throw io::InputError("option", "y_range", str(y_lo) + ":" + str(y_hi),
                         "out of range: LO, HI and HI - LO must be finite");
  } else if (!(y_hi > y_lo)) {
    throw io::InputError("option", "y_range", str(y_lo) + ":" + str(y_hi), "empty: LO must be below HI");
  }
  if (!std::isfinite(y_hi - y_lo) || !(y_hi > y_lo))
    throw io::InputError("the disks' extent in y over the window, " + str(y_lo) + ":" + str(y_hi) +
                         ", is not a finite interval");

  auto check_count = [](const char* field, long value, long lo, long hi) {
    if (value < lo || value > hi)
      throw io::InputError("option", field, str(value), "out of range: allowed [" + str(lo) + ", " + str(hi) + "]");
  };
  // The default counts in double, capped before they become int (a wide layer or a tiny
  // width would overflow an int).
  constexpr int max_nodes = 4096, max_bins = 100000;
  const auto capped = [](double count, int cap) { return static_cast<int>(std::min(std::ceil(count), double(cap))); };
  const double height = y_hi - y_lo;
  r.grid = Grid2D{cell_length, y_lo, y_hi, o.nx > 0 ? o.nx : capped(cell_length / (0.5 * width), max_nodes),
                  o.ny > 0 ? o.ny : capped(height / (0.5 * width), max_nodes)};
  r.profile =
      Profile{cell_length, y_lo, y_hi, o.profile_bins > 0 ? o.profile_bins : capped(height / (0.25 * width), max_bins)};
  check_count("nx", r.grid.nx, 1, max_nodes);
  check_count("ny", r.grid.ny, 1, max_nodes);
  check_count("profile_bins", r.profile.n, 1, max_bins);
  // A --y-range too wide for the default grid or bins is the range's fault, not the width's.
  if (o.y_range_given && o.ny <= 0 && width < 0.5 * r.grid.dy())
    throw io::InputError("option", "y_range", str(y_lo) + ":" + str(y_hi),
                         "too wide for the kernel width " + str(width) + ": the default grid's at most " +
                             str(max_nodes) +
                             " nodes across it must lie at most 2 w apart, so HI - LO <= " + str(2.0 * max_nodes) +
                             " w = " + str(2.0 * max_nodes * width) + " (or give the grid, or a larger width)");
  if (o.y_range_given && o.profile_bins <= 0 && width < 0.5 * r.profile.dy())
    throw io::InputError("option", "y_range", str(y_lo) + ":" + str(y_hi),
                         "too wide for the kernel width " + str(width) + ": the default profile's at most " +
                             str(max_bins) + " bins must be at most 2 w wide, so HI - LO <= " + str(2.0 * max_bins) +
                             " w = " + str(2.0 * max_bins * width) + " (or give the profile bins, or a larger width)");
  // A grid or bins given with the default width are the given entry's fault.
  const double spacing = std::max(r.grid.dx(), r.grid.dy());
  // Nothing given: the run's own extent is too large for the defaults.
  const bool all_default = default_width && !o.y_range_given && o.nx <= 0 && o.ny <= 0;
  if (all_default && (width < 0.5 * spacing || (o.profile_bins <= 0 && width < 0.5 * r.profile.dy())))
    throw io::InputError("the run's layer, L = " + str(cell_length) + " by the disks' extent in y " + str(y_lo) + ":" +
                         str(y_hi) +
                         " (with the kernel's support), is too large for the default grid of at "
                         "most " +
                         str(max_nodes) + " nodes a side, 2 w apart at most (w = the mean disk radius " + str(width) +
                         "): give a y range, a grid or a larger width");
  if (width < 0.5 * spacing) {
    if (default_width && (o.nx > 0 || o.ny > 0))
      throw io::InputError("option", "grid", str(r.grid.nx) + "x" + str(r.grid.ny),
                           "too coarse for the kernel width " + width_text + ": nodes " + str(spacing) +
                               " apart, more than 2 w; allowed NX >= " + str(std::ceil(cell_length / (2 * width))) +
                               " and NY >= " + str(std::ceil(height / (2 * width))) + " (or a larger width)");
    throw io::InputError("option", "width", width_text,
                         "smaller than allows a meaningful field on this grid: the kernel would fall between nodes "
                         "of spacing " +
                             str(spacing) + "; allowed width >= " + str(0.5 * spacing) + " (or refine the grid)");
  }
  if (width < 0.5 * r.profile.dy()) {
    if (default_width && o.profile_bins > 0)
      throw io::InputError("option", "profile_bins", str(r.profile.n),
                           "too few for the kernel width " + width_text + ": bins " + str(r.profile.dy()) +
                               " wide, more than 2 w; allowed >= " + str(std::ceil(height / (2 * width))) +
                               " (or a larger width)");
    throw io::InputError("option", "width", width_text,
                         "smaller than half the profile bin " + str(r.profile.dy()) +
                             "; allowed width >= " + str(0.5 * r.profile.dy()) + " (or raise the profile bins)");
  }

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
  if (o.bootstrap_replicates == 1 || o.bootstrap_replicates > 100000)
    throw io::InputError("option", "bootstrap_replicates", str(o.bootstrap_replicates),
                         "out of range: allowed 0 (no errors) or an integer in [2, 100000]");
  const CoarseGrainLayout layout = coarse_grain_layout(snapshots[indices.front()], y_lo, y_hi, cell_length, o);
  // Refused before anything is allocated: a grid the machine cannot hold would only end
  // in the system's out-of-memory killer.
  const double needed = peak_bytes(layout, indices.size(), o), memory = io::physical_memory_bytes();
  if (memory > 0 && needed > memory)
    throw io::InputError(
        "option", "grid",
        str(layout.grid.nx) + "x" + str(layout.grid.ny) + (o.nx > 0 && o.ny > 0 ? "" : " (the default)"),
        "needs about " + gib(needed) + " of memory for " + str(indices.size()) + " snapshots, " +
            str(o.fields.count()) + " fields and " + str(layout.profile.n) +
            " profile bins, more than this machine's " + gib(memory) +
            ": allowed a grid whose estimate is below the machine's memory (a coarser grid, no per-snapshot fields, "
            "fewer fields or a shorter window)");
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
