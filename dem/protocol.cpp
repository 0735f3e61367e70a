#include "protocol.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "disk.hpp"
#include "explicit_stability.hpp"
#include "packing.hpp"

namespace gouge::dem {

const char* stage_name(Stage s) {
  switch (s) {
    case Stage::compression:
      return "compression";
    case Stage::relaxation:
      return "relaxation";
    case Stage::shear:
      return "shear";
    case Stage::finished:
      return "finished";
    case Stage::probe:
      return "probe";
  }
  return "?";
}

ProbeResult probe_result(const std::array<ProbeHold, probe_hold_count>& holds, double shear_strain,
                         double pressure_step, double pressure) {
  const ProbeHold &reference = holds[0], &sheared = holds[1], &reversed = holds[2], &loaded = holds[3],
                  &restored = holds[4];
  ProbeResult r;
  r.measured = true;
  r.shear_strain = shear_strain;
  r.pressure_step = pressure_step;
  r.pressure = pressure;
  r.gap = reference.gap.mean;
  auto squared = [](double x) { return x * x; };
  // τ = G γ (engineering shear strain γ = Δx / h). The mean of the holds before and
  // after the shear is the reference, so a slow drift of the packing cancels to first order.
  const double stress_ref = 0.5 * (reference.stress.mean + reversed.stress.mean);
  const double stress_step = sheared.stress.mean - stress_ref;
  r.shear_modulus = stress_step / shear_strain;
  r.shear_modulus_err = std::sqrt(squared(sheared.stress.error) +
                                  0.25 * (squared(reference.stress.error) + squared(reversed.stress.error))) /
                        shear_strain;
  r.hysteresis = stress_step != 0 ? std::abs(reversed.stress.mean - reference.stress.mean) / std::abs(stress_step) : 0;
  // Δσ_yy = M Δε_yy with ε_yy = -Δh / h (compression > 0): the layer cannot strain along
  // x (periodic, rough plates), so this is the constrained (oedometric) modulus.
  const double gap_ref = 0.5 * (reversed.gap.mean + restored.gap.mean);
  const double gap_step = gap_ref - loaded.gap.mean;  // > 0: the layer shortens under the larger load
  const double pressure_change = pressure_step * pressure;
  r.constrained_modulus = pressure_change * gap_ref / gap_step;
  // h_ref's error counts relative to h, Δh's relative to Δh = δ p0 h / M, so only Δh's matters.
  const double gap_step_err =
      std::sqrt(squared(loaded.gap.error) + 0.25 * (squared(reversed.gap.error) + squared(restored.gap.error)));
  r.constrained_modulus_err = std::abs(r.constrained_modulus) * gap_step_err / std::abs(gap_step);
  // Plane strain, M = λ + 2G = 2G (1 - ν) / (1 - 2ν)  ⇔  ν = (M - 2G) / (2 (M - G)), with
  // ∂ν/∂M = G / (2 (M - G)²) and ∂ν/∂G = -M / (2 (M - G)²).
  const double G = r.shear_modulus, M = r.constrained_modulus;
  r.poisson_ratio = (M - 2 * G) / (2 * (M - G));
  r.poisson_ratio_err =
      std::sqrt(squared(G * r.constrained_modulus_err) + squared(M * r.shear_modulus_err)) / (2 * squared(M - G));
  r.void_ratio_change = restored.void_ratio - reference.void_ratio;
  r.coordination_change = restored.coordination - reference.coordination;
  return r;
}

namespace {
SceneParameters validated(const SceneParameters& scene) {
  scene.validate();
  return scene;
}
}  // namespace

Protocol::Protocol(const SceneParameters& scene) : scene_(validated(scene)), cell_(scene_, make_loose_packing(scene_)) {
  solid_area_ = cell_.solid_area();
  state_.initial_top_y = cell_.state().walls.top_y;
  apply_stage_friction();
  cell_.compute_forces(Recording::contacts);
  begin_stage(Stage::compression);
  series_.push_back(measure());
}

Protocol::Protocol(const SceneParameters& scene, CellState cell, ProtocolState protocol, TimeSeries series)
    : scene_(validated(scene)),
      cell_(scene_, std::move(cell)),
      state_(std::move(protocol)),
      series_(std::move(series)) {
  solid_area_ = cell_.solid_area();
  apply_stage_friction();
}

void Protocol::apply_stage_friction() {
  const bool preparing = state_.stage == Stage::compression || state_.stage == Stage::relaxation;
  const double prepared = scene_.protocol.preparation_friction;
  cell_.set_friction(preparing && prepared >= 0 ? prepared : scene_.material.contact.friction);
}

void Protocol::begin_stage(Stage s) {
  const double dt = scene_.integration.time_step;
  state_.stage = s;
  state_.stage_start_time = cell_.state().totals.time;
  state_.samples_in_stage = 0;
  state_.tracer = disk_nearest_centre();
  apply_stage_friction();
  if (s == Stage::shear) {
    const double v0 = scene_.loading.shear_velocity;
    cell_.set_drive_velocity(v0);
    cell_.set_body_viscosity(scene_.material.body_viscosity);
    cell_.state().totals.shear_strain = 0;
    const double strain_per_step = 2 * v0 * dt / cell_.state().walls.gap();
    state_.sample_interval =
        std::max<std::int64_t>(1, std::llround(1.0 / (scene_.output.samples_per_strain * strain_per_step)));
    state_.samples_per_snapshot =
        std::max<std::int64_t>(1, std::llround(scene_.output.samples_per_strain / scene_.output.snapshots_per_strain));
    const Particles& p = cell_.state().particles;
    state_.reference_x = unwrapped_x(p, cell_.cell().length);
    state_.reference_y = p.y;
  } else if (s == Stage::probe) {
    // The preparation's viscosity: it damps the ramps' transients and, the disks being at
    // rest in the holds, adds no force to what they measure.
    cell_.set_drive_velocity(0);
    cell_.set_body_viscosity(scene_.protocol.preparation_viscosity);
    cell_.state().totals.shear_strain = 0;
    const double phase_steps = probe_phase_time(scene_) / dt;
    state_.sample_interval =
        std::max<std::int64_t>(1, std::llround(phase_steps / static_cast<double>(probe_samples_per_phase)));
    state_.probe_start_step = cell_.state().totals.steps;
    state_.probe_load = cell_.state().walls.load;
    state_.probe_holds = {};
    state_.probe = {};
  } else if (s != Stage::finished) {
    cell_.set_drive_velocity(0);
    cell_.set_body_viscosity(scene_.protocol.preparation_viscosity);
    state_.sample_interval = std::max<std::int64_t>(1, std::llround(scene_.output.preparation_sample_interval / dt));
  }
  state_.next_sample_step = cell_.state().totals.steps + state_.sample_interval;
  // The probe's samples need the contact statistics (coordination), not the contacts.
  state_.record_contacts_next = (s != Stage::shear && s != Stage::probe) || state_.samples_per_snapshot == 1;
}

// The loading of the next step, a function of the step count alone (so that a resumed
// run drives it the same). The plates are driven as in the shear, at -v (bottom) and +v
// (top), with v for this step such that the offset ∫ 2 v dt follows
// U (1 - cos(π s)) / 2 exactly at every step (s: the fraction of the ramp done); the load
// follows the same curve from p0 L to p0 L (1 + δ).
bool Protocol::drive_probe() {
  const std::int64_t phase_steps = probe_phase_steps();
  const std::int64_t in_probe = cell_.state().totals.steps - state_.probe_start_step;
  const std::int64_t phase = std::min<std::int64_t>(in_probe / phase_steps, probe_phases - 1);
  const std::int64_t n = in_probe - phase * phase_steps;  // steps done in the phase
  const double N = static_cast<double>(phase_steps);
  const auto curve = [N](std::int64_t k) { return 0.5 * (1 - std::cos(pi * static_cast<double>(k) / N)); };
  const double load0 = state_.probe_load, delta = scene_.protocol.probe_pressure_step;
  Walls& w = cell_.state().walls;
  double drive = 0;
  double load = phase == 6 ? load0 * (1 + delta) : load0;
  const bool ramp = phase % 2 == 1;
  if (phase == 1 || phase == 3) {
    const double offset = scene_.protocol.probe_shear_strain * state_.probe_holds[0].gap.mean;
    const double sign = phase == 1 ? 1.0 : -1.0;
    drive = sign * offset * (curve(n + 1) - curve(n)) / (2 * scene_.integration.time_step);
  } else if (phase == 5) {
    load = load0 * (1 + delta * curve(n + 1));
  } else if (phase == 7) {
    load = load0 * (1 + delta * (1 - curve(n + 1)));
  }
  if (drive != w.drive_velocity) cell_.set_drive_velocity(drive);
  w.load = load;
  return ramp;
}

// At the end of a phase: a hold is measured over the second half of its samples (the last
// rows of the series); after the last one the shear starts.
void Protocol::end_probe_phase(std::int64_t phase) {
  if (phase % 2 == 0) {
    const std::size_t count = static_cast<std::size_t>(probe_samples_per_phase / 2);
    const double L = cell_.cell().length;
    std::vector<double> stress, gap;
    double void_ratio = 0, coordination = 0;
    for (std::size_t k = series_.size() - count; k < series_.size(); ++k) {
      stress.push_back(series_[k].force_tangential / L);
      gap.push_back(series_[k].plate_top_y - series_[k].plate_bottom_y);
      void_ratio += series_[k].void_ratio;
      coordination += series_[k].coordination;
    }
    ProbeHold& hold = state_.probe_holds[static_cast<std::size_t>(phase / 2)];
    hold.stress = stats::block_average(stress);
    hold.gap = stats::block_average(gap);
    hold.void_ratio = void_ratio / static_cast<double>(count);
    hold.coordination = coordination / static_cast<double>(count);
  }
  if (phase + 1 < probe_phases) return;
  const double L = cell_.cell().length;
  state_.probe = probe_result(state_.probe_holds, scene_.protocol.probe_shear_strain,
                              scene_.protocol.probe_pressure_step, state_.probe_load / L);
  const ProbeResult& r = state_.probe;
  if (!(r.shear_modulus > 0 && r.constrained_modulus > r.shear_modulus)) {
    std::ostringstream msg;
    msg << "the elastic probe measured G = " << r.shear_modulus << " +- " << r.shear_modulus_err
        << " and M = " << r.constrained_modulus << " +- " << r.constrained_modulus_err
        << ", not 0 < G < M: the packing is not at rest or 'Probe time' is too short for a quasi-static probe";
    warnings.push_back(msg.str());
  } else if (r.hysteresis > 0.01) {
    std::ostringstream msg;
    msg << "the elastic probe's hysteresis is " << r.hysteresis << " of the stress step (G = " << r.shear_modulus
        << "): contacts slipped, the probe left the linear range; a smaller 'Probe shear strain' than "
        << r.shear_strain << " measures the small-strain modulus";
    warnings.push_back(msg.str());
  }
  start_shear(series_.back());
}

void Protocol::start_shear(const Sample& s) {
  begin_stage(Stage::shear);
  // Pairs of two plate disks exert no force on each other (neighbor_list.hpp): a layer
  // too thin to keep the plates' disks apart is not a granular layer, and its mu* is
  // that of a plate resting on a few disks.
  const Particles& p = cell_.state().particles;
  double bottom_reach = -1e300, top_reach = 1e300;
  for (std::size_t k = p.bottom_begin(); k < p.top_begin(); ++k)
    bottom_reach = std::max(bottom_reach, p.y[k] + p.radius[k]);
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) top_reach = std::min(top_reach, p.y[k] - p.radius[k]);
  const double diameter = 2 * scene_.material.contact.mean_radius;
  constexpr double fewest_diameters = 2;
  if (p.top_begin() > p.bottom_begin() && p.size() > p.top_begin() &&
      top_reach - bottom_reach < fewest_diameters * diameter) {
    std::ostringstream msg;
    msg << "the layer between the plates' disks is " << (top_reach - bottom_reach) / diameter << " mean diameters ("
        << p.free_count << " free disks): thinner than " << fewest_diameters
        << ", it is not a granular layer (the plates' disks exert no force on each other), and mu* is that of a "
           "plate resting on a few disks";
    warnings.push_back(msg.str());
  }
  // The shear stage's first row: the same instant with the plates now driven,
  // the reference of the energy audit.
  Sample start = s;
  start.stage = stage_value(Stage::shear);
  start.shear_strain = 0;
  start.kinetic_energy = cell_.kinetic_energy();
  series_.push_back(start);
}

std::int64_t Protocol::advance(std::int64_t max_steps) {
  try {
    return advance_steps(max_steps);
  } catch (const InstabilityError& e) {
    const std::string cause = likely_cause();
    if (cause.empty()) throw;
    throw InstabilityError(std::string(e.what()) + " " + cause);
  }
}

// What the engine's diagnosis (an overlap, a speed, a blow-up) cannot see: the explicit
// terms beyond their stable time step (explicit_stability.hpp), and a shear started
// from a packing that never came to rest.
std::string Protocol::likely_cause() const {
  const bool shearing = state_.stage == Stage::shear || state_.stage == Stage::finished;
  const Particles& p = cell_.state().particles;
  std::string cause = explicit_limits_diagnosis(
      explicit_limits_exceeded(scene_, cell_.state().body_viscosity,
                               shearing ? "Body viscosity" : "Preparation viscosity", p.size() - p.top_begin()),
      scene_.integration.time_step);
  if (cause.empty() && shearing && !state_.relaxed) {
    std::ostringstream msg;
    msg << "Likely cause: the shear started from a packing that had not come to rest (the relaxation reached "
           "'Relaxation maximum time' = "
        << scene_.protocol.relaxation_max_time << ", at a void ratio of " << series_.back().void_ratio
        << "); lengthen 'Compression time' or 'Relaxation maximum time', or raise 'Initial solid fraction'.";
    cause = msg.str();
  }
  return cause;
}

std::int64_t Protocol::advance_steps(std::int64_t max_steps) {
  std::int64_t done = 0;
  while (done < max_steps && !finished()) {
    // The steps before the next sample at once (ShearCell::advance), then the sample step;
    // in a ramp of the probe one at a time (its loading changes every step).
    const bool ramp = state_.stage == Stage::probe && drive_probe();
    const std::int64_t steps = cell_.state().totals.steps;
    const bool observe_stage = observing();
    const std::int64_t before_observation =
        observe_stage ? observer_interval_ - 1 - steps % observer_interval_ : state_.next_sample_step;
    const std::int64_t before_event = std::min(state_.next_sample_step - 1 - steps, before_observation);
    if (before_event > 0) {
      const std::int64_t k = std::min(ramp ? 1 : before_event, max_steps - done);
      cell_.advance(k);
      done += k;
      continue;
    }
    const bool sample = steps + 1 == state_.next_sample_step;
    // Outside the window by more than two steps' strain (2 v0 dt / gap each) the step
    // cannot be one the observer keeps: no snapshot, no contact list.
    const double strain = cell_.state().totals.shear_strain;
    const double step_strain =
        2 * scene_.loading.shear_velocity * scene_.integration.time_step / cell_.state().walls.gap();
    const bool observe = observe_stage && (steps + 1) % observer_interval_ == 0 &&
                         strain + 2 * step_strain >= observer_from_ && strain <= observer_to_;
    const Recording rec = observe || (sample && state_.record_contacts_next) ? Recording::contacts
                          : sample                                           ? Recording::statistics
                                                                             : Recording::none;
    cell_.step(rec);
    ++done;
    if (observe)
      observer_(take_snapshot(cell_, scene_.output.contact_kinematics, static_cast<int>(Stage::shear),
                              cell_.state().totals.shear_strain, state_.reference_x, state_.reference_y));
    if (sample) on_sample();
  }
  return done;
}

std::uint32_t Protocol::disk_nearest_centre() const {
  const Particles& p = cell_.state().particles;
  const Walls& w = cell_.state().walls;
  const double cx = 0.5 * cell_.cell().length, cy = 0.5 * (w.bottom_y + w.top_y);
  std::uint32_t best = 0;
  double best_d2 = 1e300;
  for (std::size_t i = 0; i < p.free_count; ++i) {
    const double dx = p.x[i] - cx, dy = p.y[i] - cy;
    if (dx * dx + dy * dy < best_d2) {
      best_d2 = dx * dx + dy * dy;
      best = static_cast<std::uint32_t>(i);
    }
  }
  return best;
}

Sample Protocol::measure() const {
  const CellState& st = cell_.state();
  const Particles& p = st.particles;
  const ContactStatistics& c = cell_.statistics();
  Sample s;
  s.time = st.totals.time;
  s.stage = state_.stage == Stage::finished ? 2.0 : static_cast<double>(state_.stage);
  // In the probe: the probe's own strain, offset / gap (reset when the shear starts).
  const bool strained = state_.stage == Stage::shear || state_.stage == Stage::finished || state_.stage == Stage::probe;
  s.shear_strain = strained ? st.totals.shear_strain : 0;
  const PlateForceSums& sums = st.plate_sums;
  if (sums.steps > 0) {
    s.force_tangential = sums.tangential / static_cast<double>(sums.steps);
    s.force_normal = sums.normal / static_cast<double>(sums.steps);
    const double previous_heat = series_.empty() ? 0.0 : series_.back().heat;
    s.power = (st.totals.frictional_dissipation - previous_heat) /
              (static_cast<double>(sums.steps) * scene_.integration.time_step);
  } else if (!series_.empty()) {
    s.force_tangential = series_.back().force_tangential;
    s.force_normal = series_.back().force_normal;
    s.power = series_.back().power;
  }
  s.mu_eff = s.force_normal > 0 ? s.force_tangential / s.force_normal : 0;
  const double area = cell_.cell().length * st.walls.gap();
  s.void_ratio = (area - solid_area_) / solid_area_;
  s.heat = st.totals.frictional_dissipation;
  s.kinetic_energy = cell_.kinetic_energy();
  s.elastic_energy = c.elastic_energy;
  s.viscous_dissipation = st.totals.viscous_dissipation;
  s.rolling_dissipation = st.totals.rolling_dissipation;
  s.drive_work = st.totals.drive_work;
  s.load_work = cell_.load_work(state_.initial_top_y);
  const std::uint32_t k = state_.tracer;
  s.acoustic_emission = std::hypot(p.fx[k], p.fy[k]) / p.mass[k];
  s.coordination = p.free_count > 0 ? (2.0 * c.free_free + c.free_plate) / static_cast<double>(p.free_count) : 0;
  s.sliding_fraction = c.contacts > 0 ? static_cast<double>(c.sliding) / static_cast<double>(c.contacts) : 0;
  s.plate_top_y = st.walls.top_y;
  s.plate_bottom_y = st.walls.bottom_y;
  s.plate_offset_x = st.totals.plate_offset;
  if (scene_.output.dissipation_budget) {
    const DissipationBudget& b = st.budget;
    s.budget_friction_free_free = b.friction_free_free;
    s.budget_friction_bottom_plate = b.friction_bottom_plate;
    s.budget_friction_top_plate = b.friction_top_plate;
    s.budget_released_on_opening = b.released_on_opening;
    s.budget_viscous_normal = b.viscous_normal;
    s.budget_viscous_tangential = b.viscous_tangential;
    s.budget_viscous_coupling = b.viscous_coupling;
    s.budget_viscous_body_translation = b.viscous_body_translation;
    s.budget_viscous_body_spin = b.viscous_body_spin;
    s.budget_elastic_normal = b.elastic_normal;
    s.budget_elastic_tangential = b.elastic_tangential;
    s.budget_sampled_power = b.sampled_power;
  }
  if (scene_.output.contact_kinematics && c.contacts > 0) {
    const double count = static_cast<double>(c.contacts);
    s.mean_abs_rolling = c.abs_rolling / count;
    s.mean_abs_dislocation = c.abs_dislocation / count;
    s.mean_abs_sliding = c.abs_sliding / count;
    s.mean_abs_rigid_body = c.abs_rigid_body / count;
    s.antithetic_fraction = static_cast<double>(c.antithetic) / count;
    s.homothetic_fraction = 1 - s.antithetic_fraction;
  }
  return s;
}

void Protocol::check_sound(const Sample& s) const {
  const Particles& p = cell_.state().particles;
  const auto& law = scene_.material.contact;
  const double m0 = disk_mass(scene_.material.density, law.mean_radius);
  const double wave_speed = law.mean_radius * std::sqrt(law.normal_stiffness / m0);
  const double limit = scene_.stability.max_speed * wave_speed;
  std::ostringstream msg;
  if (!std::isfinite(s.kinetic_energy) || !std::isfinite(s.elastic_energy) || !std::isfinite(s.plate_top_y)) {
    msg << "the state became non-finite at time " << s.time << " (kinetic energy " << s.kinetic_energy
        << ", elastic energy " << s.elastic_energy << "); reduce 'Time step'.";
    throw InstabilityError(msg.str());
  }
  for (std::size_t i = 0; i < p.free_count; ++i) {
    const double v = std::hypot(p.vx[i], p.vy[i]);
    if (v > limit) {
      msg << "disk " << i << " moves at " << v << " at time " << s.time
          << ", beyond 'Maximum speed' = " << scene_.stability.max_speed
          << " × the wave speed R0 sqrt(kn/m0) = " << limit
          << ": the kinetic energy is blowing up. Reduce 'Time step' or 'Shear velocity'.";
      throw InstabilityError(msg.str());
    }
  }
}

void Protocol::on_sample() {
  const bool contacts_recorded = state_.record_contacts_next;
  Sample s = measure();
  check_sound(s);
  cell_.state().plate_sums = {};
  series_.push_back(s);
  ++state_.samples_in_stage;

  const Stage before = state_.stage;
  const double in_stage = s.time - state_.stage_start_time;
  bool stage_snapshot = false;
  if (before == Stage::compression && in_stage >= scene_.protocol.compression_time) {
    begin_stage(Stage::relaxation);
    stage_snapshot = true;
  } else if (before == Stage::relaxation) {
    const double per_disk = cell_.free_kinetic_energy() / static_cast<double>(cell_.state().particles.free_count);
    const bool timed_out = in_stage >= scene_.protocol.relaxation_max_time;
    if (per_disk < scene_.protocol.relaxation_kinetic_energy || timed_out) {
      if (timed_out && !(per_disk < scene_.protocol.relaxation_kinetic_energy)) {
        state_.relaxed = false;
        std::ostringstream msg;
        msg << "relaxation reached 'Relaxation maximum time' = " << scene_.protocol.relaxation_max_time
            << " with kinetic energy " << per_disk
            << " per disk, above 'Relaxation kinetic energy' = " << scene_.protocol.relaxation_kinetic_energy
            << "; shearing a packing that is not at rest";
        warnings.push_back(msg.str());
      }
      stage_snapshot = true;
      if (scene_.protocol.elastic_probe)
        begin_stage(Stage::probe);
      else
        start_shear(s);
    }
  } else if (before == Stage::probe) {
    if (state_.samples_in_stage % probe_samples_per_phase == 0)
      end_probe_phase(state_.samples_in_stage / probe_samples_per_phase - 1);
  } else if (before == Stage::shear && s.shear_strain >= scene_.protocol.shear_strain) {
    state_.stage = Stage::finished;
    stage_snapshot = true;
  }

  const bool regular = before == Stage::shear && state_.samples_in_stage % state_.samples_per_snapshot == 0;
  if ((stage_snapshot || regular) && contacts_recorded)
    pending_snapshots.push_back(take_snapshot(cell_, scene_.output.contact_kinematics,
                                              static_cast<int>(std::min(before, Stage::shear)), s.shear_strain,
                                              state_.reference_x, state_.reference_y));

  if (state_.stage == Stage::shear && before == Stage::shear) {
    state_.next_sample_step += state_.sample_interval;
    const double per_sample = series_.size() >= 2 ? s.shear_strain - series_[series_.size() - 2].shear_strain : 0;
    const bool next_regular = (state_.samples_in_stage + 1) % state_.samples_per_snapshot == 0;
    const bool may_finish = s.shear_strain + 1.5 * per_sample >= scene_.protocol.shear_strain;
    state_.record_contacts_next = next_regular || may_finish;
  } else if (state_.stage == before && before != Stage::finished) {
    state_.next_sample_step += state_.sample_interval;
  }
}

double Protocol::stage_progress() const {
  const double t = cell_.state().totals.time - state_.stage_start_time;
  switch (state_.stage) {
    case Stage::compression:
      return std::min(1.0, t / scene_.protocol.compression_time);
    case Stage::relaxation:
      return std::min(1.0, t / scene_.protocol.relaxation_max_time);
    case Stage::shear:
      return std::min(1.0, cell_.state().totals.shear_strain / scene_.protocol.shear_strain);
    case Stage::probe:
      return std::min(1.0, static_cast<double>(cell_.state().totals.steps - state_.probe_start_step) /
                               static_cast<double>(probe_phases * probe_phase_steps()));
    case Stage::finished:
      return 1.0;
  }
  return 1.0;
}

}  // namespace gouge::dem
