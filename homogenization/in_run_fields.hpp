#pragma once
// The in-run fields (docs/homogenization.md, "In-run fields"): the time average of gouge
// cg's kernel sums over samples taken inside the DEM's shear stage every k steps, instead
// of over the snapshots, which are too far apart and alias the layer's ringing. Each
// sample goes through snapshot_sums (coarse_grain.hpp), the function gouge cg applies to
// a snapshot, and the fields are derived from the mean sums by derive_fields, as cg's:
// the same kernels, fields and names. The window is cut into batches of equal strain;
// the batches' means give the errors (batch_means_noise) and stand in fields.h5 where
// cg's snapshots stand. Plain data, no I/O (in_run_fields_hdf5.hpp).
#include <cstddef>
#include <cstdint>
#include <vector>

#include "coarse_grain.hpp"
#include "dem/scene.hpp"
#include "dem/snapshot.hpp"

namespace gouge::homogenization {

struct InRunFieldOptions {
  CoarseGrainOptions cg;  // kernel, width, cutoff, grid, bins, fields; its window is not used
  double strain_from = 1, strain_to = 2;  // the window (inclusive)
  std::size_t batches = 50;               // of equal strain over the window
  // Above the layer's top at the first sample, this fraction of its height is added to the
  // grid's extent, so that the dilating layer stays on the grid.
  double headroom = 0.1;
  std::int64_t interval = 0;  // steps between samples (the DEM's; recorded in fields.h5)
  // The 2D grid takes every grid_every-th sample (the first of the window and each
  // grid_every-th after it); the profile, which calibrate and compare read and whose
  // errors are written, takes every sample. The grid's sums cost several times the
  // profile's (benchmarks/in_run_fields_cost.cpp).
  std::int64_t grid_every = 10;
};

// The options of a scene's Output/In-run field* entries (dem::InRunFieldParameters).
// Throws io::InputError naming the parameter for a kernel name it does not know.
InRunFieldOptions in_run_field_options(const dem::SceneParameters& scene);

// What a checkpoint must hold to continue the accumulation bit for bit
// (in_run_fields_hdf5.hpp writes and reads it).
struct InRunFieldState {
  bool started = false;  // the layout is fixed at the first sample in the window
  double width = 0, mean_radius = 0;
  double y_lo = 0, y_hi = 0;
  int nx = 0, ny = 0, profile_bins = 0;
  std::int64_t samples = 0, grid_samples = 0;
  FieldSums grid_total, profile_total;  // Σ over the samples (the grid's over its own)
  // The batch being filled: its index, sample count, sums, and Σ step, time, strain.
  std::int64_t batch = -1, batch_samples = 0;
  FieldSums batch_profile;
  double batch_step = 0, batch_time = 0, batch_strain = 0;
  // The closed batches: profile sums (Σ over their samples) and sample-mean step,
  // time and strain.
  std::vector<FieldSums> batch_profiles;
  std::vector<std::int64_t> batch_counts;
  std::vector<SnapshotInfo> batch_info;
};

class InRunFields {
 public:
  InRunFields(InRunFieldOptions options, double cell_length, double density);
  // A run resumed from a checkpoint's state. Throws io::InputError for a state that
  // does not fit the options (sizes of the sums).
  InRunFields(InRunFieldOptions options, double cell_length, double density, InRunFieldState state);

  // One sample: ignored outside the strain window.
  void add(const dem::Snapshot& s);

  std::int64_t samples() const { return state_.samples; }
  const InRunFieldState& state() const { return state_; }
  const InRunFieldOptions& options() const { return options_; }

  // The fields of the samples so far, in gouge cg's shapes: the mean over every sample;
  // the window and the per-"snapshot" profiles are the batches' (grid_snapshots stay
  // empty); /profile_error from the batch means when 2 or more batches are closed (a last
  // batch with at least half the mean count of the others counts as closed). Needs a sample.
  CoarseGrainResult result() const;

 private:
  CoarseGrainLayout layout() const;
  void close_batch();
  InRunFieldOptions options_;
  double cell_length_, density_;
  SumGroups groups_;
  InRunFieldState state_;
};

}  // namespace gouge::homogenization
