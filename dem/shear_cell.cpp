#include "shear_cell.hpp"

#include <algorithm>
#include <cmath>
#include <exception>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <string>

#include <omp.h>

#include "adaptive_skin.hpp"
#include "contact_laws.hpp"
#include "disk.hpp"

namespace gouge::dem {

ShearCell::ShearCell(const SceneParameters& scene, CellState state)
    : scene_(scene), cell_{scene.cell.length}, state_(std::move(state)) {
  const Particles& p = state_.particles;
  inv_mass_.resize(p.size());
  inv_inertia_.resize(p.size());
  double r_max = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    inv_mass_[i] = 1.0 / p.mass[i];
    inv_inertia_[i] = 1.0 / p.inertia[i];
    r_max = std::max(r_max, p.radius[i]);
  }
  const auto& in = scene_.integration;
  maximum_skin_ = std::max(in.minimum_skin, std::min(in.maximum_skin, largest_skin(cell_.length, r_max)));
  // The list keeps the history the scene's law needs; a state kept with another law's
  // history (a checkpoint of another scene) cannot go on with this one.
  NeighborList& list = state_.list;
  const std::size_t history_size = contact_history_size(scene_.material);
  if (!list.partner.empty() && list.history_size != history_size) {
    std::ostringstream msg;
    msg << "the state's contact history has " << list.history_size
        << " value(s) per pair, but the scene's contact law (" << contact_law_name(scene_.material)
        << ", 'Material/Rolling friction' = " << scene_.material.rolling.friction << ") keeps " << history_size
        << ": the state was made with another contact law; continue it with the scene it was made with";
    throw ParameterError(msg.str());
  }
  if (list.history.size() != list.partner.size() * list.history_size)
    throw std::logic_error("the neighbour list holds " + std::to_string(list.history.size()) + " history values for " +
                           std::to_string(list.partner.size()) + " pairs of " + std::to_string(list.history_size) +
                           " each");
  list.history_size = history_size;
  list.keep_history = !in.drop_history_on_rebuild;
  // The drift compares with the positions at the last build, so a list is always there,
  // built with the skin the drift tests against. A run that goes on keeps its adapted skin.
  const bool listed = list.offsets.size() == p.size() + 1 && list.x_at_build.size() == p.size();
  const double skin =
      in.adaptive_skin && listed ? std::clamp(list.skin, in.minimum_skin, maximum_skin_) : in.verlet_skin;
  if (!listed || skin != list.skin) {
    list.skin = skin;
    list.build(state_.particles, cell_);
    list.built_at_step = state_.totals.steps;
  }
  if (!state_.list.indexed()) state_.list.index_pairs(state_.particles);
  // A resumed run keeps the memory its checkpoint held.
  if (scene_.output.dissipation_budget && std::isnan(state_.budget.previous_time)) start_budget_memory();
  for (int parity : {0, 1}) {  // the disks, hence the chunks, are fixed for a run
    opening_sums_[parity].resize(chunk_count());
    closing_sums_[parity].resize(chunk_count());
  }
  pair_sums_.resize(chunk_count());
  for (auto& m : moved_) m.resize(chunk_count() + 1);
  bottom_viscous_.resize(p.bottom_count);
  pair_done_.resize(chunk_count());
  prepare_pair_arrays();
}

void ShearCell::set_drive_velocity(double v) {
  auto& p = state_.particles;
  state_.walls.drive_velocity = v;
  for (std::size_t k = p.bottom_begin(); k < p.top_begin(); ++k) p.vx[k] = -v;
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) p.vx[k] = v;
}

// Work of a run is shared among threads in fixed chunks of disks (and the pairs of
// their rows); sums are kept per chunk and added in chunk order (docs/performance.md,
// "Threads"), so the result does not depend on the number of threads. Inside step()'s
// parallel region each thread takes the same contiguous run of chunks in every pass
// (thread_chunks), so a chunk's data stays in the cache of one core; outside a region
// the calling thread takes them all. A chunk's disks (the dozen arrays of disk_chunk
// disks) stay in the first-level cache between its passes.

// The serial rest of a half kick: the top wall and the body-viscosity work.
void ShearCell::finish_kick(const std::vector<double>& body_sums) {
  const double h = 0.5 * scene_.integration.time_step;
  auto& w = state_.walls;
  w.top_velocity += h * (w.top_force - w.load) / w.top_mass;
  double body = 0;
  for (const double c : body_sums) body += c;
  state_.totals.viscous_dissipation += state_.body_viscosity * h * 0.5 * body;
}

namespace {
// One disk's drift, with selects instead of branches so that the loops vectorise; true
// when it moved too far for the Verlet list.
inline bool drift_disk(double& x, double& y, std::int32_t& image, double vx, double vy, double dt,
                       const PeriodicCell& cell, const NeighborList& list, double x_at_build, double y_at_build) {
  const double L = cell.length;
  double xi = x + vx * dt;
  const bool right = xi >= L, left = xi < 0;
  xi = right ? xi - L : (left ? xi + L : xi);
  xi = xi >= L ? 0.0 : xi;  // -1e-17 + L rounds to L, which is the seam itself
  image += static_cast<std::int32_t>(right) - static_cast<std::int32_t>(left);
  x = xi;
  y += vy * dt;
  return list.moved_too_far(cell.minimum_image(xi - x_at_build), y - y_at_build);
}
}  // namespace

// The body-viscosity force of a step, -γ m v_h, is evaluated with the half-step
// velocity v_h and acts in two half kicks: the closing kick of its step and the opening
// kick of the next. Each kick's work is counted as it happens, (dt/2) F·(v_before +
// v_after)/2, so the audit of this term is exact at every sample. In the opening kick
// v_h is recovered from the full-step velocity: v_h = v_n - (dt/2) F/m.
// One sweep over a chunk: with Closing the closing half kick of force evaluation
// `pass`, with Opening the opening half kick of evaluation pass + 1 and the drift, both
// when the chunk holds only free disks (advance()); the arithmetic is the same either
// way, so fusing them changes no bit. Each kick sums m v_h·(v_before + v_after)/2 (and
// the same for the spin) over the chunk's free disks into closing_sums_ or
// opening_sums_; the opening kick also kicks the chunk's plate disks (horizontal
// velocity imposed, no rotation, vertical motion free). The kinds are template
// arguments so that every loop vectorises (as a run-time flag, one of them did not).
template <bool Closing, bool Opening>
void ShearCell::sweep_chunk(std::size_t c, std::uint64_t pass, ForceSpan forces) {
  auto& p = state_.particles;
  const double dt = scene_.integration.time_step, h = 0.5 * dt;
  const std::size_t free = p.free_count, all = p.size();
  const PeriodicCell cell = cell_;
  const NeighborList& list = state_.list;
  const double* inv_mass = inv_mass_.data();
  const double* inv_inertia = inv_inertia_.data();
  const double* mass = p.mass.data();
  const double* radius = p.radius.data();
  const double* fx = forces.fx;  // at i - base
  const double* fy = forces.fy;
  const double* torque = forces.torque;
  const std::size_t base = forces.first;
  const double* xb = list.x_at_build.data();
  const double* yb = list.y_at_build.data();
  double* vx = p.vx.data();
  double* vy = p.vy.data();
  double* spin = p.spin.data();
  double* x = p.x.data();
  double* y = p.y.data();
  std::int32_t* image = p.image.data();
  const std::size_t begin = std::min(free, c * disk_chunk), end = std::min(free, begin + disk_chunk);
  double closing = 0, opening = 0;
  int rebuild = 0;
#pragma omp simd reduction(+ : closing, opening) reduction(| : rebuild)
  for (std::size_t i = begin; i < end; ++i) {
    const double s = h * inv_mass[i];
    const double ux = vx[i], uy = vy[i];
    const double wx = Closing ? ux + s * fx[i - base] : ux, wy = Closing ? uy + s * fy[i - base] : uy;
    if constexpr (Closing) closing += mass[i] * (ux * (ux + wx) + uy * (uy + wy));
    const double zx = Opening ? wx + s * fx[i - base] : wx, zy = Opening ? wy + s * fy[i - base] : wy;
    if constexpr (Opening) {
      const double hx = wx - s * fx[i - base], hy = wy - s * fy[i - base];  // v_h recovered
      opening += mass[i] * (hx * (wx + zx) + hy * (wy + zy));
    }
    vx[i] = zx;
    vy[i] = zy;
    if constexpr (Opening) rebuild |= drift_disk(x[i], y[i], image[i], zx, zy, dt, cell, list, xb[i], yb[i]);
  }
  if (scene_.material.rotation) {
#pragma omp simd reduction(+ : closing, opening)
    for (std::size_t i = begin; i < end; ++i) {
      const double s = h * inv_inertia[i];
      const double w = spin[i];
      const double v = Closing ? w + s * torque[i - base] : w;
      if constexpr (Closing) closing += mass[i] * radius[i] * radius[i] * w * (w + v);
      const double z = Opening ? v + s * torque[i - base] : v;
      if constexpr (Opening) opening += mass[i] * radius[i] * radius[i] * (v - s * torque[i - base]) * (v + z);
      spin[i] = z;
    }
  }
  if constexpr (Opening) {
    // A disk with a skin of its own that moved beyond δ/2 asks for a rebuild only beyond
    // its own δ_i/2 (rare: a few disks in a chunk or two).
    if (rebuild != 0 && list.largest_extra_skin > 0) {
      rebuild = 0;
      for (std::size_t i = begin; i < end; ++i)
        rebuild |= list.moved_beyond_own_skin(i, cell.minimum_image(x[i] - xb[i]), y[i] - yb[i]);
    }
    // The bottom plate's disks are drift_bottom_plate()'s.
    const std::size_t plates_end = std::min(all, (c + 1) * disk_chunk);
    const std::size_t plates_begin = std::clamp(p.top_begin(), c * disk_chunk, plates_end);
    rebuild |= kick_and_drift_plates(plates_begin, plates_end);
    opening_sums_[(pass + 1) & 1][c] = opening;
    moved_[(pass + 1) & 1][c] = rebuild != 0;
  }
  if constexpr (Closing) closing_sums_[pass & 1][c] = closing;
}
template void ShearCell::sweep_chunk<true, false>(std::size_t, std::uint64_t, ForceSpan);
template void ShearCell::sweep_chunk<true, true>(std::size_t, std::uint64_t, ForceSpan);

void ShearCell::kick_and_drift_chunk(std::size_t c, std::uint64_t pass) {
  sweep_chunk<false, true>(c, pass - 1, stored_forces(c * disk_chunk));
}

void ShearCell::kick_and_drift(std::uint64_t pass) {
  const ChunkRange run = thread_chunks();
  for (std::size_t c = run.begin; c < run.end; ++c) kick_and_drift_chunk(c, pass);
  if (bottom_owner()) drift_bottom_plate(pass);
}

void ShearCell::drift_bottom_plate(std::uint64_t pass) {
  const auto& p = state_.particles;
  moved_[pass & 1][chunk_count()] = kick_and_drift_plates(p.bottom_begin(), p.top_begin());
}

bool ShearCell::kick_and_drift_plates(std::size_t begin, std::size_t end) {
  auto& p = state_.particles;
  const NeighborList& list = state_.list;
  const double dt = scene_.integration.time_step;
  kick_plates(begin, end);
  bool rebuild = false;
  for (std::size_t i = begin; i < end; ++i)
    rebuild |= drift_disk(p.x[i], p.y[i], p.image[i], p.vx[i], p.vy[i], dt, cell_, list, list.x_at_build[i],
                          list.y_at_build[i]);
  return rebuild;
}

// Serial, between the drift and the forces: the wall and the clock.
void ShearCell::finish_drift() {
  auto& w = state_.walls;
  const double dt = scene_.integration.time_step;
  w.top_y += w.top_velocity * dt;
  auto& t = state_.totals;
  t.time += dt;
  ++t.steps;
  const double offset = 2 * w.drive_velocity * dt;
  t.plate_offset += offset;
  t.shear_strain += offset / w.gap();
}

// With the adaptive skin, the skin of the new list is chosen from what the old one
// measured (adaptive_skin.hpp); only here, where a disk's displacement asked for the
// build, so that the interval is the time the fastest disk took to move δ/2.
void ShearCell::start_rebuild() {
  NeighborList& list = state_.list;
  const auto& in = scene_.integration;
  const std::int64_t steps = state_.totals.steps - list.built_at_step;
  const bool per_disk = in.adaptive_skin && in.skin_per_disk;
  if (in.adaptive_skin && list.built_at_step >= 0 && steps > 0) {
    if (per_disk)
      choose_skins(steps);
    else
      list.skin = next_skin({list.skin, steps, list.pairs_per_disk_slope()}, list.displacement_rate, in.minimum_skin,
                            maximum_skin_);
  }
  if (!per_disk) std::fill(list.extra_skin.begin(), list.extra_skin.end(), 0.0);
  list.built_at_step = state_.totals.steps;
  try {
    list.start_build(state_.particles, cell_);
  } catch (const std::runtime_error& e) {
    throw InstabilityError(std::string("the state blew up: ") + e.what() + " at time " +
                           std::to_string(state_.totals.time) + "; reduce 'Time step'.");
  }
}

// A skin per disk (docs/performance.md, "A skin per disk"). The 1 in 256 fastest free
// disks are left out of the rate that sets δ: the bulk's rate is the largest displacement
// since the build among the others and the plates, per step. δ then follows the cost
// model of adaptive_skin.hpp with that rate, and the list should last T = δ / (2 u)
// steps. Each of the fastest disks gets e_i such that at its own rate it would take
// twice T to move δ_i/2 (e_i = 4 u_i T - δ, within [0, maximum - δ]); the others none.
void ShearCell::choose_skins(std::int64_t steps) {
  NeighborList& list = state_.list;
  const Particles& p = state_.particles;
  const std::size_t n = p.size(), free = p.free_count;
  const auto& in = scene_.integration;
  displacement_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = cell_.minimum_image(p.x[i] - list.x_at_build[i]), dy = p.y[i] - list.y_at_build[i];
    displacement_[i] = std::sqrt(dx * dx + dy * dy);
  }
  const std::size_t own = free > 1 ? std::max<std::size_t>(1, free / 256) : 0;
  ranked_.assign(displacement_.begin(), displacement_.begin() + static_cast<std::ptrdiff_t>(free));
  double bulk = 0;  // the largest displacement of the disks without a skin of their own
  if (own < free) {
    std::nth_element(ranked_.begin(), ranked_.begin() + static_cast<std::ptrdiff_t>(own), ranked_.end(),
                     std::greater<>());
    bulk = ranked_[own];
  }
  for (std::size_t i = free; i < n; ++i) bulk = std::max(bulk, displacement_[i]);
  const double lasted = static_cast<double>(steps);
  // The steps the bulk would have taken to move δ/2, for the cost model's measurement.
  const double bulk_steps = bulk > 0 ? std::min(1e15, 0.5 * list.skin * lasted / bulk) : 1e15;
  list.skin = next_skin({list.skin, static_cast<std::int64_t>(std::max(1.0, bulk_steps)), list.pairs_per_disk_slope()},
                        list.displacement_rate, in.minimum_skin, maximum_skin_);
  const double expected_steps = 0.5 * list.skin / std::max(list.displacement_rate, 1e-300);
  list.extra_skin.assign(n, 0.0);
  for (std::size_t i = 0; i < free; ++i) {
    if (!(displacement_[i] > bulk)) continue;
    const double extra = 4 * (displacement_[i] / lasted) * expected_steps - list.skin;
    list.extra_skin[i] = std::clamp(extra, 0.0, maximum_skin_ - list.skin);
  }
}

void ShearCell::kick_plates(std::size_t begin, std::size_t end) {
  auto& p = state_.particles;
  const double h = 0.5 * scene_.integration.time_step;
  for (std::size_t k = begin; k < end; ++k) p.vy[k] += h * p.fy[k] * inv_mass_[k];
}

void ShearCell::after_drift(Recording recording, std::uint64_t pass, bool closing_too, std::exception_ptr& error) {
  const bool record = recording != Recording::none;
  const bool last = omp_get_thread_num() == omp_get_num_threads() - 1;
  const auto& moved = moved_[pass & 1];
  const bool rebuild = std::any_of(moved.begin(), moved.end(), [](char f) { return f != 0; });
  // The budget reads the whole state before the pair pass: the serial path, as a recorded step.
  const bool budget = scene_.output.dissipation_budget;
  if (record || rebuild || budget) {
#pragma omp single
    {
      try {
        if (closing_too) finish_kick(closing_sums_[(pass - 1) & 1]);
        finish_kick(opening_sums_[pass & 1]);
        finish_drift();
        if (rebuild) start_rebuild();
      } catch (...) {
        error = std::current_exception();
      }
    }
    if (error) return;                                             // set before the single's barrier
    if (rebuild) state_.list.build_rows(state_.particles, cell_);  // shared rows, then a barrier
#pragma omp single
    {
      try {
        if (rebuild) state_.list.finish_build(state_.particles);
        prepare_pair_arrays();
        if (record) observe_contacts(recording == Recording::contacts);
        if (budget) accumulate_budget();
      } catch (...) {
        error = std::current_exception();
      }
    }
  } else if (last) {
    if (closing_too) finish_kick(closing_sums_[(pass - 1) & 1]);
    finish_kick(opening_sums_[pass & 1]);
    finish_drift();
  }
}

void ShearCell::step(Recording recording) { advance(1, recording); }

// One parallel region with one barrier per step: the kick and drift of the first step,
// then per step the serial part and the force passes, which synchronise per chunk
// (force_passes); the force pass of step s ends, chunk by chunk, with the closing kick
// of s and the opening kick and drift of s + 1, and the last thread runs finish_forces
// and does the same for the plates' chunks.
void ShearCell::advance(std::int64_t steps, Recording last_recording) {
  if (steps <= 0) return;
  prepare_pair_arrays();
  std::exception_ptr error, force_error;
  std::int64_t evaluated = 0;  // force evaluations done (written by the last thread)
  const std::uint64_t first_pass = force_evaluations_ + 1;
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  {
    const bool last = omp_get_thread_num() == omp_get_num_threads() - 1;
    kick_and_drift(first_pass);
    for (std::int64_t s = 0;; ++s) {
      const std::uint64_t pass = first_pass + static_cast<std::uint64_t>(s);
      const bool next = s + 1 < steps;
      const Recording recording = next ? Recording::none : last_recording;
#pragma omp barrier
      if (force_error) break;  // set before the barrier: every thread sees it
      after_drift(recording, pass, s > 0, error);
      if (error) break;  // set in a single, before its barrier
      force_passes(true, next, pass);
      if (last) {
        evaluated = s + 1;
        try {
          finish_forces(recording, true, pass);
          if (next)
            for (std::size_t c = state_.particles.free_count / disk_chunk; c < chunk_count(); ++c)
              kick_and_drift_chunk(c, pass + 1);
        } catch (...) {
          force_error = std::current_exception();
        }
      }
      if (!next) break;
    }
  }
  force_evaluations_ += static_cast<std::uint64_t>(evaluated);
  if (error) std::rethrow_exception(error);
  if (force_error) std::rethrow_exception(force_error);
  finish_kick(closing_sums_[force_evaluations_ & 1]);
}

double ShearCell::disk_kinetic_energy(std::size_t end) const {
  const auto& p = state_.particles;
  double e = 0;
  for (std::size_t i = 0; i < end; ++i)
    e += 0.5 * p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]) + 0.5 * p.inertia[i] * p.spin[i] * p.spin[i];
  return e;
}

double ShearCell::kinetic_energy() const {
  const auto& w = state_.walls;
  return disk_kinetic_energy(state_.particles.size()) + 0.5 * w.top_mass * w.top_velocity * w.top_velocity;
}

double ShearCell::free_kinetic_energy() const { return disk_kinetic_energy(state_.particles.free_count); }

double ShearCell::solid_area() const {
  const auto& p = state_.particles;
  double a = 0;
  for (std::size_t i = 0; i < p.size(); ++i) a += disk_area(p.radius[i]);
  return a;
}

namespace {
template <typename... V>
std::size_t capacity_bytes(const V&... v) {
  return (... + (v.capacity() * sizeof(typename V::value_type)));
}
}  // namespace

std::size_t ShearCell::memory_bytes() const {
  const Particles& p = state_.particles;
  const NeighborList& l = state_.list;
  return capacity_bytes(p.x, p.y, p.vx, p.vy, p.spin, p.fx, p.fy, p.torque, p.radius, p.mass, p.inertia, p.rest_offset,
                        p.image, p.kind) +
         capacity_bytes(l.offsets, l.partner, l.history, l.effective_mass, l.first, l.incoming_offsets, l.incoming,
                        l.x_at_build, l.y_at_build, l.extra_skin) +
         l.scratch_bytes() +
         capacity_bytes(inv_mass_, inv_inertia_, pair_fx_, pair_fy_, pair_torque_i_, pair_torque_j_, plate_fx_,
                        plate_fy_, plate_torque_, first_row_chunk_, bottom_viscous_, opening_sums_[0], opening_sums_[1],
                        closing_sums_[0], closing_sums_[1], pair_sums_, moved_[0], moved_[1], contact_count_,
                        mean_cosserat_, displacement_, ranked_) +
         contacts_.capacity() * sizeof(ContactRecord);
}

}  // namespace gouge::dem
