#include "in_run_fields.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/protocol.hpp"
#include "io/input_error.hpp"

namespace gouge::homogenization {

InRunFieldOptions in_run_field_options(const dem::SceneParameters& scene) {
  const dem::InRunFieldParameters& p = scene.output.in_run;
  InRunFieldOptions o;
  try {
    o.cg.kernel = parse_kernel_type(p.kernel);
  } catch (const std::invalid_argument&) {
    throw io::InputError("parameter", "In-run field kernel", p.kernel, "not a kernel: allowed gaussian, lucy, heaviside");
  }
  o.cg.width = p.width;
  o.cg.gaussian_cutoff = p.gaussian_cutoff;
  o.cg.nx = p.nx;
  o.cg.ny = p.ny;
  o.cg.profile_bins = p.profile_bins;
  o.cg.per_snapshot = false;
  o.strain_from = p.start_fraction * scene.protocol.shear_strain;
  o.strain_to = p.end_fraction * scene.protocol.shear_strain;
  o.batches = static_cast<std::size_t>(std::max(2, p.batches));
  o.interval = p.interval;
  o.grid_every = p.grid_every;
  return o;
}

InRunFields::InRunFields(InRunFieldOptions options, double cell_length, double density)
    : options_(std::move(options)),
      cell_length_(cell_length),
      density_(density),
      groups_(sum_groups(sums_needed(options_.cg.fields))) {}

InRunFields::InRunFields(InRunFieldOptions options, double cell_length, double density, InRunFieldState state)
    : InRunFields(std::move(options), cell_length, density) {
  state_ = std::move(state);
  if (!state_.started) return;
  const CoarseGrainLayout l = layout();
  const auto fits = [](const FieldSums& s, std::size_t nodes) {
    return s.nodes == nodes && s.value.size() == nodes * sum_count;
  };
  bool ok = fits(state_.grid_total, l.grid.size()) && fits(state_.profile_total, l.profile.size()) &&
            fits(state_.batch_profile, l.profile.size()) &&
            state_.batch_profiles.size() == state_.batch_counts.size() &&
            state_.batch_profiles.size() == state_.batch_info.size();
  for (const FieldSums& b : state_.batch_profiles) ok = ok && fits(b, l.profile.size());
  if (!ok) throw io::InputError("the in-run field state does not fit its grid and profile sizes");
}

CoarseGrainLayout InRunFields::layout() const {
  CoarseGrainLayout l;
  l.kernel = Kernel(options_.cg.kernel, state_.width, options_.cg.gaussian_cutoff);
  l.grid = Grid2D{cell_length_, state_.y_lo, state_.y_hi, state_.nx, state_.ny};
  l.profile = Profile{cell_length_, state_.y_lo, state_.y_hi, state_.profile_bins};
  l.mean_radius = state_.mean_radius;
  return l;
}

void InRunFields::add(const dem::Snapshot& s) {
  const double strain = s.shear_strain;
  if (strain < options_.strain_from || strain > options_.strain_to) return;
  if (!state_.started) {
    // The layout of cg for the layer as it is now, with headroom above it for the dilation.
    double lo = 1e300, hi = -1e300;
    for (std::size_t p = 0; p < s.y.size(); ++p) {
      lo = std::min(lo, s.y[p] - s.radius[p]);
      hi = std::max(hi, s.y[p] + s.radius[p]);
    }
    hi += options_.headroom * (hi - lo);
    const CoarseGrainLayout l = coarse_grain_layout(s, lo, hi, cell_length_, options_.cg);
    state_.started = true;
    state_.width = l.kernel.width();
    state_.mean_radius = l.mean_radius;
    state_.y_lo = l.grid.y_lo;
    state_.y_hi = l.grid.y_hi;
    state_.nx = l.grid.nx;
    state_.ny = l.grid.ny;
    state_.profile_bins = l.profile.n;
    state_.grid_total = FieldSums(l.grid.size());
    state_.profile_total = FieldSums(l.profile.size());
    state_.batch_profile = FieldSums(l.profile.size());
  }
  const double batch_strain = (options_.strain_to - options_.strain_from) / static_cast<double>(options_.batches);
  const auto batch = std::min(static_cast<std::int64_t>(options_.batches) - 1,
                              static_cast<std::int64_t>(std::floor((strain - options_.strain_from) / batch_strain)));
  if (batch != state_.batch) {
    if (state_.batch_samples > 0) close_batch();
    state_.batch = batch;
  }
  const bool grid_sample = state_.samples % std::max<std::int64_t>(1, options_.grid_every) == 0;
  const auto [grid, profile] = snapshot_sums(layout(), s, cell_length_, density_, groups_, grid_sample);
  if (grid_sample) {
    state_.grid_total.add(grid);
    ++state_.grid_samples;
  }
  state_.profile_total.add(profile);
  state_.batch_profile.add(profile);
  ++state_.samples;
  ++state_.batch_samples;
  state_.batch_step += static_cast<double>(s.step);
  state_.batch_time += s.time;
  state_.batch_strain += strain;
}

void InRunFields::close_batch() {
  const double n = static_cast<double>(state_.batch_samples);
  state_.batch_profiles.push_back(state_.batch_profile);
  state_.batch_counts.push_back(state_.batch_samples);
  state_.batch_info.push_back(SnapshotInfo{static_cast<std::size_t>(state_.batch),
                                           std::llround(state_.batch_step / n), state_.batch_time / n,
                                           state_.batch_strain / n, static_cast<int>(dem::Stage::shear)});
  state_.batch_profile = FieldSums(state_.batch_profile.nodes);
  state_.batch_samples = 0;
  state_.batch_step = state_.batch_time = state_.batch_strain = 0;
}

CoarseGrainResult InRunFields::result() const {
  if (state_.samples == 0) throw std::logic_error("InRunFields::result: no sample in the window");
  // The open batch counts when it is at least half as long as the closed ones on average.
  InRunFields closed = *this;
  const std::size_t done = closed.state_.batch_counts.size();
  double mean_count = 0;
  for (const std::int64_t c : closed.state_.batch_counts) mean_count += static_cast<double>(c);
  mean_count = done > 0 ? mean_count / static_cast<double>(done) : 0;
  if (closed.state_.batch_samples > 0 && static_cast<double>(closed.state_.batch_samples) >= 0.5 * mean_count)
    closed.close_batch();
  const InRunFieldState& st = closed.state_;

  const CoarseGrainLayout l = layout();
  CoarseGrainResult r;
  r.kernel = l.kernel;
  r.fields = options_.cg.fields;
  r.grid = l.grid;
  r.profile = l.profile;
  r.density = density_;
  r.mean_radius = l.mean_radius;
  FieldSums grid = st.grid_total, profile = st.profile_total;
  grid.scale(1.0 / static_cast<double>(st.grid_samples));
  profile.scale(1.0 / static_cast<double>(st.samples));
  r.grid_mean = derive_fields(grid, false, r.fields);
  r.profile_mean = derive_fields(profile, true, r.fields);
  std::vector<FieldSums> means;
  for (std::size_t b = 0; b < st.batch_profiles.size(); ++b) {
    FieldSums m = st.batch_profiles[b];
    m.scale(1.0 / static_cast<double>(st.batch_counts[b]));
    r.profile_snapshots.push_back(derive_fields(m, true, r.fields));
    r.window.push_back(st.batch_info[b]);
    means.push_back(std::move(m));
  }
  if (means.size() >= 2) {
    r.profile_noise = batch_means_noise(means, r.fields);
    r.has_profile_noise = true;
  }
  return r;
}

}  // namespace gouge::homogenization
