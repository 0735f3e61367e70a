// The force half of a step (ShearCell::compute_forces) in three passes; see
// docs/performance.md, "The force passes", for why it is split this way.
//   pair pass:        every listed pair, branch-free, vectorised: force, torques and
//                     tangential history of the pair, into per-pair arrays.
//   gather pass:      every disk sums the forces of its pairs in ascending pair order,
//                     plus its body viscosity.
//   observation pass: on recorded steps only, before the pair pass: the statistics,
//                     contact list and kinematics, from the same pair geometry and
//                     the history before the step.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <thread>

#include "contact_law.hpp"
#include "shear_cell.hpp"

namespace gouge::dem {

namespace {

// The geometry and relative velocity of a listed pair (conventions of contact_law.hpp).
// Computed for every pair, touching or not, so that the pair pass has no branch.
struct PairGeometry {
  bool touching;
  double nx, ny;  // unit normal from i to j; t = (-ny, nx)
  double overlap;
  double normal_velocity, tangential_velocity;
};

struct StateView {
  const double* x;
  const double* y;
  const double* vx;
  const double* vy;
  const double* spin;
  const double* radius;
};

template <bool Rotation>
inline PairGeometry pair_geometry(const StateView& s, const PeriodicCell& cell, std::uint32_t i, std::uint32_t j) {
  PairGeometry g;
  const double dx = cell.minimum_image(s.x[j] - s.x[i]);
  const double dy = s.y[j] - s.y[i];
  const double r2 = dx * dx + dy * dy;
  const double touch = s.radius[i] + s.radius[j];
  g.touching = r2 < touch * touch;
  const double r = std::sqrt(r2);  // > 0: two listed disks never share a centre
  const double inv_r = 1.0 / r;
  g.nx = dx * inv_r;
  g.ny = dy * inv_r;
  g.overlap = touch - r;
  const double dvx = s.vx[i] - s.vx[j], dvy = s.vy[i] - s.vy[j];
  g.normal_velocity = dvx * g.nx + dvy * g.ny;
  g.tangential_velocity = dvy * g.nx - dvx * g.ny;
  if constexpr (Rotation) g.tangential_velocity += s.spin[i] * s.radius[i] + s.spin[j] * s.radius[j];
  return g;
}

StateView view(const Particles& p) {
  return {p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.spin.data(), p.radius.data()};
}

}  // namespace

template <bool Rotation, bool Friction>
ShearCell::PairSums ShearCell::pair_pass(std::size_t begin, std::size_t end) {
  const auto& p = state_.particles;
  auto& list = state_.list;
  const ContactLaw law(scene_.material.contact);
  const double dt = scene_.integration.time_step;
  const double overlap_limit = scene_.stability.max_overlap_fraction;
  const double kt = law.tangential_stiffness();
  const StateView s = view(p);
  const PeriodicCell cell = cell_;
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* partner = list.partner.data();
  const double* effective_mass = list.effective_mass.data();
  double* history = list.tangential_displacement.data();
  double* out_fx = pair_fx_.data();
  double* out_fy = pair_fy_.data();
  double* out_ti = pair_torque_i_.data();
  double* out_tj = pair_torque_j_.data();
  double* plate_fx = plate_fx_.data();
  double* plate_fy = plate_fy_.data();
  double* plate_torque = plate_torque_.data();
  const std::size_t mask = ring_mask_;
  const std::uint32_t free = static_cast<std::uint32_t>(p.free_count);

  double friction = 0, viscous = 0;
  int exceeded = 0;
  // In segments that do not cross a multiple of the ring's size, so that each stores
  // to consecutive slots; the segments, hence the order of the sums, are the same for
  // every thread count (which only changes where the slots are).
  for (std::size_t a = begin; a < end;) {
    const std::size_t b = std::min(end, (a | (ring_size_ - 1)) + 1), base = a & mask;
    double segment_friction = 0, segment_viscous = 0;
    int segment_exceeded = 0;
    // Each pair writes only its own slots, so the iterations are independent.
#pragma omp simd reduction(+ : segment_friction, segment_viscous) reduction(| : segment_exceeded)
    for (std::size_t k = a; k < b; ++k) {
      const std::uint32_t i = first[k], j = partner[k];
      const PairGeometry g = pair_geometry<Rotation>(s, cell, i, j);
      const double ri = s.radius[i], rj = s.radius[j];
      segment_exceeded |= g.touching & (g.overlap > overlap_limit * std::min(ri, rj));
      const double previous = Friction ? history[k] : 0.0;
      double corrected = previous;
      const ContactForce f = law.evaluate(g.overlap, g.normal_velocity, g.tangential_velocity, effective_mass[k], dt,
                                          corrected);
      // An open pair has no force; its history is reset, and the little elastic energy
      // its tangential spring still held is counted as frictional dissipation.
      segment_friction += g.touching ? f.frictional_work : 0.5 * kt * previous * previous;
      segment_viscous += g.touching ? f.viscous_power : 0.0;
      if constexpr (Friction) history[k] = g.touching ? corrected : 0.0;
      const double fn = g.touching ? f.normal : 0.0, ft = g.touching ? f.tangential : 0.0;
      const double fx = ft * g.ny - fn * g.nx, fy = -(fn * g.ny + ft * g.nx);  // on i: -(f_n n + f_t t)
      const std::size_t slot = base + (k - a);
      out_fx[slot] = fx;
      out_fy[slot] = fy;
      if constexpr (Rotation) {
        out_ti[slot] = -ri * ft;
        out_tj[slot] = -rj * ft;
      }
      if (j >= free) {
        plate_fx[k] = fx;
        plate_fy[k] = fy;
        if constexpr (Rotation) plate_torque[k] = -rj * ft;
      }
    }
    friction += segment_friction;
    viscous += segment_viscous;
    exceeded |= segment_exceeded;
    a = b;
  }
  return {friction, viscous, exceeded};
}

template <bool Rotation, bool Plates>
void ShearCell::gather_pass(std::size_t begin, std::size_t end, double body_viscosity, ForceSpan out) {
  auto& p = state_.particles;
  const auto& list = state_.list;
  const std::uint32_t* offsets = list.offsets.data();
  const std::uint32_t* in_offsets = list.incoming_offsets.data();
  const std::uint32_t* incoming = list.incoming.data();
  // A plate disk's pairs are all in earlier rows and in the plate arrays at slot k.
  const double* pfx = Plates ? plate_fx_.data() : pair_fx_.data();
  const double* pfy = Plates ? plate_fy_.data() : pair_fy_.data();
  const double* pti = pair_torque_i_.data();
  const double* ptj = Plates ? plate_torque_.data() : pair_torque_j_.data();
  const std::size_t mask = Plates ? ~std::size_t{0} : ring_mask_;
  const double* mass = p.mass.data();
  const double* radius = p.radius.data();
  const double* vx = p.vx.data();
  const double* vy = p.vy.data();
  const double* spin = p.spin.data();
  for (std::size_t d = begin; d < end; ++d) {
    // The pairs (i, d) with i < d come before the row of d in pair order.
    double fx = 0, fy = 0, torque = 0;
    for (std::uint32_t q = in_offsets[d]; q < in_offsets[d + 1]; ++q) {
      const std::size_t k = incoming[q] & mask;
      fx -= pfx[k];
      fy -= pfy[k];
      if constexpr (Rotation) torque += ptj[k];
    }
    for (std::uint32_t q = offsets[d]; q < offsets[d + 1]; ++q) {  // empty for a plate disk
      const std::size_t k = q & mask;
      fx += pfx[k];
      fy += pfy[k];
      if constexpr (Rotation) torque += pti[k];
    }
    if (body_viscosity > 0) {  // paper: f = -γ m v, τ = -γ m R² ω; its work is counted in half_kick()
      const double gm = body_viscosity * mass[d];
      fx -= gm * vx[d];
      fy -= gm * vy[d];
      if constexpr (Rotation) torque -= gm * radius[d] * radius[d] * spin[d];
    }
    out.fx[d - out.first] = fx;
    out.fy[d - out.first] = fy;
    out.torque[d - out.first] = torque;
  }
}

// The pair and gather passes, shared among the threads of an enclosing parallel region
// (alone on the calling thread outside one). Each thread takes a contiguous run of
// chunks, the same run as in its kick and drift. For each chunk it computes the pairs
// of the chunk's rows, publishes that (pair_done_), and then, where it can, gathers and
// kicks the chunk's disks at once, while the pair forces are still in its cache: it can
// when every pair of those disks lies in a row of its own run (first_row_chunk_). The
// first chunks of a run may need the previous run's last rows: they are gathered at the
// end, after waiting for those rows alone, and so that the wait is short every thread
// computes those rows of its run first. The bottom plate is gathered, coupled to its
// wall, kicked and drifted by the thread whose run starts at chunk 0 (bottom_plate()),
// because its pairs lie in that thread's rows and those rows read its positions. The
// plates' chunks (the last free disks and the top plate) need rows from everywhere: the
// last thread gathers them once every pair is done, and then runs finish_forces
// (advance()), which waits for the bottom plate's sums. No barrier is needed: a chunk's
// disks change only after every pair that reads them has been computed. A disk sums the
// same pairs in the same order whoever gathers it, so the result is that of one thread.
void ShearCell::force_passes(bool kick, bool next, std::uint64_t pass) {
  const auto& p = state_.particles;
  const std::size_t n = p.size();
  const bool rotation = scene_.material.rotation;
  const bool friction = scene_.material.contact.friction > 0;
  const std::uint32_t* offsets = state_.list.offsets.data();
  const double gamma = state_.body_viscosity;
  const std::size_t free = p.free_count;
  const std::size_t plates = free / disk_chunk;  // the first chunk with a plate disk
  const auto gather_and_kick = [&](std::size_t c) {
    const std::size_t begin = c * disk_chunk, end = std::min(n, begin + disk_chunk);
    const std::size_t split = std::clamp(free, begin, end);  // free disks feel the body viscosity
    // The plates' forces are always stored: finish_forces adds their wall coupling.
    double buffer[3][disk_chunk];
    const bool used_at_once = kick && next && c < plates;
    const ForceSpan forces = used_at_once ? ForceSpan{buffer[0], buffer[1], buffer[2], begin} : stored_forces(begin);
    const std::size_t top = std::clamp(p.top_begin(), split, end);  // [split, top): bottom_plate()'s
    if (rotation) {
      gather_pass<true, false>(begin, split, gamma, forces);
      gather_pass<true, true>(top, end, 0.0, stored_forces(top));
    } else {
      gather_pass<false, false>(begin, split, gamma, forces);
      gather_pass<false, true>(top, end, 0.0, stored_forces(top));
    }
    // The plates' chunks wait for finish_forces before their next kick and drift.
    if (used_at_once) sweep_chunk<true, true>(c, pass, forces);
    else if (kick) sweep_chunk<true, false>(c, pass, forces);
  };
  const auto pairs_of = [&](std::size_t c) {
    const std::size_t begin = offsets[c * disk_chunk], end = offsets[std::min(n, (c + 1) * disk_chunk)];
    pair_sums_[c] = rotation ? (friction ? pair_pass<true, true>(begin, end) : pair_pass<true, false>(begin, end))
                             : (friction ? pair_pass<false, true>(begin, end) : pair_pass<false, false>(begin, end));
    if (pair_sums_[c].overlap_exceeded) find_worst_overlap(c);  // before any disk it reads can move
    pair_done_[c].pass.store(pass, std::memory_order_release);
  };
  const ChunkRange run = thread_chunks(), ahead = thread_chunks(1);
  const auto own_rows = [&](std::size_t c) { return c < plates && first_row_chunk_[c] >= run.begin; };
  if (run.begin == run.end) return;
  // The rows the next run's first chunks need, [early, run.end), go first.
  std::size_t early = run.end;
  for (std::size_t c = ahead.begin; c < std::min(ahead.end, plates) && first_row_chunk_[c] < ahead.begin; ++c)
    early = std::min(early, std::max(first_row_chunk_[c], run.begin));
  for (std::size_t c = early; c < run.end; ++c) pairs_of(c);
  for (std::size_t c = run.begin; c < early; ++c) {
    pairs_of(c);
    if (own_rows(c)) gather_and_kick(c);
  }
  for (std::size_t c = early; c < run.end; ++c)
    if (own_rows(c)) gather_and_kick(c);
  for (std::size_t c = run.begin; c < std::min(run.end, plates); ++c)
    if (!own_rows(c)) {
      for (std::size_t r = first_row_chunk_[c]; r < run.begin; ++r) wait_for_pairs(r, pass);
      gather_and_kick(c);
    }
  if (bottom_owner()) {
    for (std::size_t r = run.end; r < bottom_rows_end_; ++r) wait_for_pairs(r, pass);
    bottom_plate(kick, next, pass);
  }
  if (run.end == chunk_count()) {
    for (std::size_t r = 0; r < chunk_count(); ++r) wait_for_pairs(r, pass);
    for (std::size_t c = plates; c < chunk_count(); ++c) gather_and_kick(c);
  }
}

void ShearCell::bottom_plate(bool kick, bool next, std::uint64_t pass) {
  auto& p = state_.particles;
  const std::size_t begin = p.bottom_begin(), end = p.top_begin();
  if (scene_.material.rotation) gather_pass<true, true>(begin, end, 0.0, stored_forces(begin));
  else gather_pass<false, true>(begin, end, 0.0, stored_forces(begin));
  double drive_power = 0;  // before the coupling, as for the top plate in finish_forces
  for (std::size_t k = begin; k < end; ++k) drive_power -= p.fx[k] * p.vx[k];
  // Wall coupling f_b = kn δ + γn m v_n (finish_forces); the bottom wall is fixed.
  const ContactLaw law(scene_.material.contact);
  const double kn = law.normal_stiffness(), gn = law.normal_damping();
  const double bottom_y = state_.walls.bottom_y;
  double elastic = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const double delta = (bottom_y + p.rest_offset[k]) - p.y[k];
    const double vn = -p.vy[k];
    p.fy[k] += kn * delta + gn * p.mass[k] * vn;
    bottom_viscous_[k - begin] = gn * p.mass[k] * vn * vn;
    elastic += 0.5 * kn * delta * delta;
  }
  bottom_drive_power_ = drive_power;
  bottom_elastic_ = elastic;
  if (kick) kick_plates(begin, end);
  if (next) drift_bottom_plate(pass + 1);
  bottom_done_.pass.store(pass, std::memory_order_release);
}

void ShearCell::wait_for_pairs(std::size_t chunk, std::uint64_t pass) const { wait_for(pair_done_[chunk], pass); }

void ShearCell::wait_for(const PairsDone& flag, std::uint64_t pass) {
  for (int spins = 0; flag.pass.load(std::memory_order_acquire) != pass; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
    if (spins < 4096) {
      __builtin_ia32_pause();
      continue;
    }
#endif
    std::this_thread::yield();  // more threads than cores, or no pause instruction
  }
}

// The serial rest: the chunk sums in order, the top plate, its wall coupling, the totals
// (with the bottom plate's sums, once bottom_plate() has done them), and with
// `kick_plates_too` the closing half kick of the top plate's disks.
void ShearCell::finish_forces(Recording recording, bool kick_plates_too, std::uint64_t pass) {
  auto& p = state_.particles;
  const std::size_t n = p.size();
  PairSums sums;
  for (const PairSums& c : pair_sums_) {
    sums.friction += c.friction;
    sums.viscous_power += c.viscous_power;
    sums.overlap_exceeded |= c.overlap_exceeded;
  }
  if (sums.overlap_exceeded) report_overlap();

  // Forces of the gouge on the plates, before the wall coupling is added.
  auto& w = state_.walls;
  auto& plate = state_.plate_sums;
  if (chunk_count() > 0) wait_for(bottom_done_, pass);  // no thread owns the bottom plate of no disks
  double drive_power = bottom_drive_power_;
  for (std::size_t k = p.top_begin(); k < n; ++k) drive_power -= p.fx[k] * p.vx[k];
  for (std::size_t k = p.top_begin(); k < n; ++k) {
    plate.tangential -= p.fx[k];
    plate.normal += p.fy[k];
  }
  ++plate.steps;

  // Wall coupling f_b = kn δ + γn m v_n, δ the disk's displacement into its wall
  // from rest, v_n its approach velocity; bilateral (the disks are attached).
  const ContactLaw law(scene_.material.contact);
  const double kn = law.normal_stiffness(), gn = law.normal_damping();
  double viscous_power = sums.viscous_power;
  for (const double v : bottom_viscous_) viscous_power += v;
  plate_elastic_ = bottom_elastic_;
  w.top_force = 0;
  for (std::size_t k = p.top_begin(); k < n; ++k) {
    const double delta = p.y[k] - (w.top_y - p.rest_offset[k]);
    const double vn = p.vy[k] - w.top_velocity;
    const double fb = kn * delta + gn * p.mass[k] * vn;
    p.fy[k] -= fb;
    w.top_force += fb;
    viscous_power += gn * p.mass[k] * vn * vn;
    plate_elastic_ += 0.5 * kn * delta * delta;
  }

  if (recording != Recording::none) statistics_.elastic_energy += plate_elastic_;
  const double dt = scene_.integration.time_step;
  if (kick_plates_too) kick_plates(p.top_begin(), n);
  auto& t = state_.totals;
  t.frictional_dissipation += sums.friction;
  t.viscous_dissipation += viscous_power * dt;
  t.drive_work += drive_power * dt;
}

void ShearCell::observe_contacts(bool list_contacts) {
  const auto& p = state_.particles;
  const auto& list = state_.list;
  const ContactLaw law(scene_.material.contact);
  const double dt = scene_.integration.time_step;
  const bool kinematics = scene_.output.contact_kinematics;
  const StateView s = view(p);
  const std::size_t n = p.size();
  if (list_contacts) {
    contacts_.clear();
    if (kinematics) {
      mean_cosserat_.assign(n, 0.0);
      contact_count_.assign(n, 0);
    }
  }
  ContactStatistics stats;
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const PairGeometry g = scene_.material.rotation ? pair_geometry<true>(s, cell_, i, j)
                                                      : pair_geometry<false>(s, cell_, i, j);
      if (!g.touching) continue;
      double dxt = list.tangential_displacement[k];  // before the step: the pair pass has not run
      const ContactForce f =
          law.evaluate(g.overlap, g.normal_velocity, g.tangential_velocity, list.effective_mass[k], dt, dxt);
      stats.elastic_energy +=
          0.5 * law.normal_stiffness() * g.overlap * g.overlap + 0.5 * law.tangential_stiffness() * dxt * dxt;
      ++stats.contacts;
      if (p.kind[i] == DiskKind::free && p.kind[j] == DiskKind::free) ++stats.free_free;
      else ++stats.free_plate;
      if (f.sliding) ++stats.sliding;
      ContactKinematics kin;
      if (kinematics) {
        const double tx = -g.ny, ty = g.nx;
        kin = contact_kinematics(p.radius[i], p.radius[j], p.spin[i], p.spin[j], p.vx[i] * tx + p.vy[i] * ty,
                                 p.vx[j] * tx + p.vy[j] * ty, f.slip, dt);
        stats.abs_rolling += std::abs(kin.rolling);
        stats.abs_dislocation += std::abs(kin.dislocation);
        stats.abs_sliding += std::abs(kin.sliding);
        stats.abs_rigid_body += std::abs(kin.rigid_body);
        if (kin.antithetic) ++stats.antithetic;
        if (list_contacts) {
          mean_cosserat_[i] += kin.cosserat_i;
          mean_cosserat_[j] += kin.cosserat_j;
          ++contact_count_[i];
          ++contact_count_[j];
        }
      }
      if (list_contacts) contacts_.push_back({i, j, f.normal, f.tangential, dxt, f.sliding, kin});
    }
  if (list_contacts && kinematics)
    for (std::size_t i = 0; i < n; ++i)
      if (contact_count_[i] > 0) mean_cosserat_[i] /= contact_count_[i];
  statistics_ = stats;  // finish_forces() adds the plate couplings' elastic energy
}

void ShearCell::find_worst_overlap(std::size_t chunk) {
  // Rare: the chunk's rows again, for the diagnosis.
  const auto& p = state_.particles;
  const auto& list = state_.list;
  PairSums& sums = pair_sums_[chunk];
  sums.worst_overlap = 0;
  const std::size_t end = std::min(p.size(), (chunk + 1) * disk_chunk);
  for (std::size_t i = chunk * disk_chunk; i < end; ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const double dx = cell_.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double fraction =
          (p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy)) / std::min(p.radius[i], p.radius[j]);
      if (fraction > sums.worst_overlap) {
        sums.worst_overlap = fraction;
        sums.worst_i = static_cast<std::uint32_t>(i);
        sums.worst_j = j;
      }
    }
}

void ShearCell::report_overlap() const {
  PairSums worst;
  for (const PairSums& c : pair_sums_)
    if (c.overlap_exceeded && c.worst_overlap > worst.worst_overlap) worst = c;
  const auto& t = state_.totals;
  std::ostringstream msg;
  msg << "disks " << worst.worst_i << " and " << worst.worst_j << " overlap by " << worst.worst_overlap
      << " of the smaller radius at time " << t.time << " (step " << t.steps
      << "), beyond 'Maximum overlap fraction' = " << scene_.stability.max_overlap_fraction
      << ". The contacts are too soft for the load or the time step is too large: reduce "
         "'Time step' or 'Pressure', or raise 'Normal stiffness'.";
  throw InstabilityError(msg.str());
}

void ShearCell::compute_forces(Recording recording) {
  prepare_pair_arrays();
  if (recording != Recording::none) observe_contacts(recording == Recording::contacts);
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  force_passes(false, false, force_evaluations_ + 1);
  ++force_evaluations_;
  finish_forces(recording, false, force_evaluations_);
}

}  // namespace gouge::dem
