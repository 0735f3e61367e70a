#pragma once
// The coarse-graining of a window of snapshots: kernel × coordinates (2D grid periodic
// in x, and the profile across the layer) × time window, composed here. The library
// entry point of `gouge cg`; plain data in, plain data out, no I/O.
#include <cstddef>
#include <functional>
#include <stdexcept>
#include <vector>

#include "coordinates.hpp"
#include "io/input_error.hpp"
#include "fields.hpp"
#include "kernel.hpp"
#include "profile_noise.hpp"
#include "run_input.hpp"
#include "time_window.hpp"

namespace gouge::homogenization {

// A bad option value is an io::InputError of kind "option" named after the field of
// CoarseGrainOptions (or TimeWindow) it comes from: "width", "gaussian_cutoff", "nx",
// "ny", "profile_bins", "y_range", "window", "strain_window". The command line maps
// those names to its flags.

struct CoarseGrainOptions {
  KernelType kernel = KernelType::gaussian;
  double width = 0;            // w; 0: the mean radius of the free disks
  double gaussian_cutoff = 3;  // Gaussian cut off at k w, k in [2, 6]
  int nx = 0, ny = 0;          // grid; 0: spacing at most w/2 (each in [1, 4096])
  int profile_bins = 0;        // 0: bin at most w/4 ([1, 100000])
  bool y_range_given = false;  // default: the disks' extent over the window ± the kernel support
  double y_lo = 0, y_hi = 0;
  TimeWindow window;
  bool per_snapshot = true;  // also the fields of each snapshot of the window
  // Moving-block bootstrap replicates for the error of the time-averaged profile
  // (profile_noise.hpp); 0: none. Needs at least 2 snapshots in the window.
  std::size_t bootstrap_replicates = 200;
  // The fields to compute and keep: only the kernel sums these read are accumulated
  // (fields.hpp, sums_needed); each field comes out as with all of them.
  FieldSet fields = all_fields();
  std::function<void(std::size_t done, std::size_t total)> progress;  // after each snapshot
};

struct SnapshotInfo {
  std::size_t source_index = 0;  // in the run file
  long long step = 0;
  double time = 0, shear_strain = 0;
  int stage = 0;
};

struct CoarseGrainResult {
  Kernel kernel{KernelType::gaussian, 1.0};
  FieldSet fields;  // those computed; the others are empty in every Fields below
  Grid2D grid;
  Profile profile;
  std::vector<SnapshotInfo> window;
  Fields grid_mean, profile_mean;                         // time averages (ratios of mean sums)
  std::vector<Fields> grid_snapshots, profile_snapshots;  // per snapshot (if asked)
  double density = 1;
  double mean_radius = 0;
  bool has_profile_noise = false;  // with bootstrap replicates and 2 or more snapshots
  ProfileNoise profile_noise;
};

// Where and how a coarse-graining evaluates: the kernel, the grid and the profile, from
// the options and the layer's extent [extent_lo, extent_hi] in y (the disks' y ± R over
// the window; the kernel support is added unless options.y_range_given). The mean radius
// (the default width) is that of `first`'s free disks. Throws io::InputError as
// coarse_grain does. The one place that sizes a coarse-graining, for gouge cg and the
// in-run fields (in_run_fields.hpp).
struct CoarseGrainLayout {
  Kernel kernel{KernelType::gaussian, 1.0};
  Grid2D grid;
  Profile profile;
  double mean_radius = 0;
};
CoarseGrainLayout coarse_grain_layout(const dem::Snapshot& first, double extent_lo, double extent_hi,
                                      double cell_length, const CoarseGrainOptions& options);

// The kernel sums of one snapshot on the layout's grid and profile: what every
// coarse-graining applies to a snapshot (gouge cg and the in-run fields alike). Without
// `with_grid` the grid's sums are left empty (the profile alone costs a fraction).
struct SnapshotSums {
  FieldSums grid, profile;
};
SnapshotSums snapshot_sums(const CoarseGrainLayout& layout, const dem::Snapshot& s, double cell_length, double density,
                           const SumGroups& groups, bool with_grid = true);

// Whether any of `fields` reads the snapshots' contacts (else a run file's contacts
// need not be read, read_run_input).
bool needs_contacts(const FieldSet& fields);

// Snapshots given directly (tests, in-process users): `indices` selects which ones.
CoarseGrainResult coarse_grain(const std::vector<dem::Snapshot>& snapshots, const std::vector<std::size_t>& indices,
                               double cell_length, double density, const CoarseGrainOptions& options);

// A run file's snapshots, window from options.window. Throws io::InputError for an
// option the data cannot be coarse-grained with, std::runtime_error for broken data.
CoarseGrainResult coarse_grain(const RunInput& run, const CoarseGrainOptions& options);

}  // namespace gouge::homogenization
