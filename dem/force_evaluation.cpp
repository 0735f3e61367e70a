// The force half of a step (ShearCell::compute_forces) in three passes; see
// docs/performance.md, "The force passes", for why it is split this way. How the
// threads share them (chunks, the ring of pair slots, the flags they wait on) is in
// thread_schedule.cpp.
//   pair pass:        every listed pair, branch-free, vectorised: force, torques and
//                     history of the pair (the scene's contact law, contact_laws.hpp),
//                     into per-pair arrays.
//   gather pass:      every disk sums the forces of its pairs in ascending pair order,
//                     plus its body viscosity.
//   observation pass: on recorded steps only, before the pair pass: the statistics,
//                     contact list and kinematics, from the same pair geometry and
//                     the history before the step.
// Then the plates' wall couplings and the totals (bottom_plate, finish_forces).
#include <algorithm>
#include <array>
#include <cmath>
#include <span>
#include <sstream>
#include <type_traits>
#include <utility>

#include "contact_laws.hpp"
#include "pair_geometry.hpp"
#include "shear_cell.hpp"
#include "wall_coupling.hpp"

namespace gouge::dem {

namespace {

// A pair's history into registers and back, element by element with constant indices
// (no loop, no array in memory), so that the pair loop still vectorises.
template <std::size_t H, bool History, std::size_t... q>
inline std::array<double, H> load_history(const double* h, std::index_sequence<q...>) {
  return {{(History ? h[q] : 0.0)...}};
}
template <std::size_t H, bool History>
inline std::array<double, H> load_history(const double* h) {
  return load_history<H, History>(h, std::make_index_sequence<H>());
}
// An open pair's history is reset.
template <std::size_t H, std::size_t... q>
inline void store_history(double* h, const std::array<double, H>& value, bool touching, std::index_sequence<q...>) {
  ((h[q] = touching ? value[q] : 0.0), ...);
}
template <std::size_t H>
inline void store_history(double* h, const std::array<double, H>& value, bool touching) {
  store_history<H>(h, value, touching, std::make_index_sequence<H>());
}

// One pair's step: the law on the pair and its history, the history written back (reset
// when the pair is open), and the forces and energies selected by whether it touches. A
// function of its own, so that its locals (the pair, the history copies, the response)
// stay registers of the vectorised loop instead of per-lane arrays.
struct PairStep {
  double normal, tangential, moment;  // 0 when open
  double frictional, rolling, viscous_power;
};

template <class Law, bool History>
inline PairStep pair_step(const Law& law, const PairGeometry& g, const StateView& s, double effective_mass,
                          std::uint32_t i, std::uint32_t j, double* history, double dt) {
  constexpr std::size_t H = Law::history_size;
  const ContactPair c = contact_pair(g, s, effective_mass, i, j);
  const std::array<double, H> previous = load_history<H, History>(history);
  std::array<double, H> updated = previous;  // advanced by the law
  const ContactResponse f = law.evaluate(c, dt, std::span<double, H>(updated));
  if constexpr (History) store_history(history, updated, g.touching);
  // An open pair has no force; its history is reset, and the little elastic energy its
  // springs still held is counted as dissipated (the law says of which kind).
  const ReleasedEnergy released = law.released_on_opening(c, std::span<const double, H>(previous));
  PairStep out;
  out.normal = g.touching ? f.normal : 0.0;
  out.tangential = g.touching ? f.tangential : 0.0;
  out.moment = Law::has_moment && g.touching ? f.moment : 0.0;
  out.frictional = g.touching ? f.frictional_work : released.frictional;
  out.rolling = Law::has_moment ? (g.touching ? f.rolling_work : released.rolling) : 0.0;
  out.viscous_power = g.touching ? f.viscous_power : 0.0;
  return out;
}

}  // namespace

template <class Law, bool Rotation, bool History>
ShearCell::PairSums ShearCell::pair_pass(std::size_t begin, std::size_t end) {
  constexpr std::size_t H = Law::history_size;
  // Constructed here, not passed in: its coefficients are then this function's, and the
  // compiler arranges the arithmetic as it did before the seam (the same bits).
  const Law law = make_contact_law<Law>(scene_.material);
  const auto& p = state_.particles;
  auto& list = state_.list;
  const double dt = scene_.integration.time_step;
  const double overlap_limit = scene_.stability.max_overlap_fraction;
  const StateView s = view(p);
  const PeriodicCell cell = cell_;
  const std::uint32_t* first = list.first.data();
  const std::uint32_t* partner = list.partner.data();
  const double* effective_mass = list.effective_mass.data();
  double* history = list.history.data();
  double* out_fx = pair_fx_.data();
  double* out_fy = pair_fy_.data();
  double* out_ti = pair_torque_i_.data();
  double* out_tj = pair_torque_j_.data();
  double* plate_fx = plate_fx_.data();
  double* plate_fy = plate_fy_.data();
  double* plate_torque = plate_torque_.data();
  const std::size_t mask = ring_mask_;
  const std::uint32_t free = static_cast<std::uint32_t>(p.free_count);

  double friction = 0, rolling = 0, viscous = 0;
  int exceeded = 0;
  // In segments that do not cross a multiple of the ring's size, so that each stores
  // to consecutive slots; the segments, hence the order of the sums, are the same for
  // every thread count (which only changes where the slots are).
  for (std::size_t a = begin; a < end;) {
    const std::size_t b = std::min(end, (a | (ring_size_ - 1)) + 1), base = a & mask;
    double segment_friction = 0, segment_rolling = 0, segment_viscous = 0;
    int segment_exceeded = 0;
    // Each pair writes only its own slots, so the iterations are independent.
#pragma omp simd reduction(+ : segment_friction, segment_rolling, segment_viscous) reduction(| : segment_exceeded)
    for (std::size_t k = a; k < b; ++k) {
      const std::uint32_t i = first[k], j = partner[k];
      const PairGeometry g = pair_geometry<Rotation>(s, cell, i, j);
      const double ri = s.radius[i], rj = s.radius[j];
      segment_exceeded |= g.touching & (g.overlap > overlap_limit * std::min(ri, rj));
      const PairStep step = pair_step<Law, History>(law, g, s, effective_mass[k], i, j, history + k * H, dt);
      segment_friction += step.frictional;
      if constexpr (Law::has_moment) segment_rolling += step.rolling;
      segment_viscous += step.viscous_power;
      const double fn = step.normal, ft = step.tangential;
      const double fx = ft * g.ny - fn * g.nx, fy = -(fn * g.ny + ft * g.nx);  // on i: -(f_n n + f_t t)
      const std::size_t slot = base + (k - a);
      out_fx[slot] = fx;
      out_fy[slot] = fy;
      double torque_i = -ri * ft, torque_j = -rj * ft;
      if constexpr (Law::has_moment) {
        torque_i += step.moment;  // on i, -moment on j
        torque_j -= step.moment;
      }
      if constexpr (Rotation) {
        out_ti[slot] = torque_i;
        out_tj[slot] = torque_j;
      }
      if (j >= free) {
        plate_fx[k] = fx;
        plate_fy[k] = fy;
        if constexpr (Rotation) plate_torque[k] = torque_j;
      }
    }
    friction += segment_friction;
    rolling += segment_rolling;
    viscous += segment_viscous;
    exceeded |= segment_exceeded;
    a = b;
  }
  return {friction, rolling, viscous, exceeded};
}

template <class Law>
ShearCell::PairSums ShearCell::pairs_with(std::size_t begin, std::size_t end, bool history) {
  const bool rotation = scene_.material.rotation;
  if (rotation) return history ? pair_pass<Law, true, true>(begin, end) : pair_pass<Law, true, false>(begin, end);
  return history ? pair_pass<Law, false, true>(begin, end) : pair_pass<Law, false, false>(begin, end);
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

// The instances the schedule (thread_schedule.cpp) runs.
template ShearCell::PairSums ShearCell::pairs_with<ContactLaw>(std::size_t, std::size_t, bool);
template ShearCell::PairSums ShearCell::pairs_with<RollingResistanceLaw>(std::size_t, std::size_t, bool);
template void ShearCell::gather_pass<true, false>(std::size_t, std::size_t, double, ForceSpan);
template void ShearCell::gather_pass<true, true>(std::size_t, std::size_t, double, ForceSpan);
template void ShearCell::gather_pass<false, false>(std::size_t, std::size_t, double, ForceSpan);
template void ShearCell::gather_pass<false, true>(std::size_t, std::size_t, double, ForceSpan);

void ShearCell::bottom_plate(bool kick, bool next, std::uint64_t pass) {
  auto& p = state_.particles;
  const std::size_t begin = p.bottom_begin(), end = p.top_begin();
  if (scene_.material.rotation)
    gather_pass<true, true>(begin, end, 0.0, stored_forces(begin));
  else
    gather_pass<false, true>(begin, end, 0.0, stored_forces(begin));
  double drive_power = 0;  // before the coupling, as for the top plate in finish_forces
  for (std::size_t k = begin; k < end; ++k) drive_power -= p.fx[k] * p.vx[k];
  // The bottom wall is fixed: the approach velocity is the disk's own.
  const double kn = scene_.material.contact.normal_stiffness, gn = scene_.material.contact.normal_damping;
  const double bottom_y = state_.walls.bottom_y;
  double elastic = 0;
  for (std::size_t k = begin; k < end; ++k) {
    const WallCoupling b = wall_coupling(kn, gn, p.mass[k], (bottom_y + p.rest_offset[k]) - p.y[k], -p.vy[k]);
    p.fy[k] += b.force;
    bottom_viscous_[k - begin] = b.viscous_power;
    elastic += b.elastic_energy;
  }
  bottom_drive_power_ = drive_power;
  bottom_elastic_ = elastic;
  if (kick) kick_plates(begin, end);
  if (next) drift_bottom_plate(pass + 1);
  bottom_done_.pass.store(pass, std::memory_order_release);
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
    sums.rolling += c.rolling;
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

  // The top wall's coupling (wall_coupling.hpp), relative to the moving wall.
  const double kn = scene_.material.contact.normal_stiffness, gn = scene_.material.contact.normal_damping;
  double viscous_power = sums.viscous_power;
  for (const double v : bottom_viscous_) viscous_power += v;
  plate_elastic_ = bottom_elastic_;
  w.top_force = 0;
  for (std::size_t k = p.top_begin(); k < n; ++k) {
    const WallCoupling b =
        wall_coupling(kn, gn, p.mass[k], p.y[k] - (w.top_y - p.rest_offset[k]), p.vy[k] - w.top_velocity);
    p.fy[k] -= b.force;
    w.top_force += b.force;
    viscous_power += b.viscous_power;
    plate_elastic_ += b.elastic_energy;
  }

  if (recording != Recording::none) statistics_.elastic_energy += plate_elastic_;
  const double dt = scene_.integration.time_step;
  if (kick_plates_too) kick_plates(p.top_begin(), n);
  auto& t = state_.totals;
  t.frictional_dissipation += sums.friction;
  t.viscous_dissipation += viscous_power * dt;
  t.drive_work += drive_power * dt;
  t.rolling_dissipation += sums.rolling;
}

void ShearCell::observe_contacts(bool list_contacts) {
  with_contact_law(scene_.material, [&]<class Law>(std::type_identity<Law>) {
    observe_contacts_with<Law>(list_contacts);
    if (scene_.output.dissipation_budget) observe_budget_with<Law>();
  });
}

template <class Law>
void ShearCell::observe_contacts_with(bool list_contacts) {
  const Law law = make_contact_law<Law>(scene_.material);  // local, as in the pair pass
  const auto& p = state_.particles;
  const auto& list = state_.list;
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
      const PairGeometry g =
          scene_.material.rotation ? pair_geometry<true>(s, cell_, i, j) : pair_geometry<false>(s, cell_, i, j);
      if (!g.touching) continue;
      // The history before the step (the pair pass has not run), advanced on a copy.
      double history[Law::history_size];
      for (std::size_t q = 0; q < Law::history_size; ++q) history[q] = list.history[k * Law::history_size + q];
      const ContactPair c = contact_pair(g, s, list.effective_mass[k], i, j);
      const ContactResponse f = law.evaluate(c, dt, std::span<double, Law::history_size>(history));
      const double dxt = history[0];
      stats.elastic_energy += law.elastic_energy(c, std::span<const double, Law::history_size>(history));
      ++stats.contacts;
      if (p.kind[i] == DiskKind::free && p.kind[j] == DiskKind::free)
        ++stats.free_free;
      else
        ++stats.free_plate;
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
      if (list_contacts) contacts_.push_back({i, j, f.normal, f.tangential, dxt, f.sliding, kin, f.moment});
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
  if (scene_.output.dissipation_budget) accumulate_budget();
#pragma omp parallel num_threads(threads_) if (threads_ > 1)
  force_passes(false, false, force_evaluations_ + 1);
  ++force_evaluations_;
  finish_forces(recording, false, force_evaluations_);
}

}  // namespace gouge::dem
