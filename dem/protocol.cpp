#include "protocol.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "disk.hpp"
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
  }
  return "?";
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
}

void Protocol::begin_stage(Stage s) {
  const double dt = scene_.integration.time_step;
  state_.stage = s;
  state_.stage_start_time = cell_.state().totals.time;
  state_.samples_in_stage = 0;
  state_.tracer = disk_nearest_centre();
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
  } else if (s != Stage::finished) {
    cell_.set_drive_velocity(0);
    cell_.set_body_viscosity(scene_.protocol.preparation_viscosity);
    state_.sample_interval = std::max<std::int64_t>(1, std::llround(scene_.output.preparation_sample_interval / dt));
  }
  state_.next_sample_step = cell_.state().totals.steps + state_.sample_interval;
  state_.record_contacts_next = s != Stage::shear || state_.samples_per_snapshot == 1;
}

std::int64_t Protocol::advance(std::int64_t max_steps) {
  std::int64_t done = 0;
  while (done < max_steps && !finished()) {
    // The steps before the next sample at once (ShearCell::advance), then the sample step.
    const std::int64_t before_sample = state_.next_sample_step - 1 - cell_.state().totals.steps;
    if (before_sample > 0) {
      const std::int64_t k = std::min(before_sample, max_steps - done);
      cell_.advance(k);
      done += k;
      continue;
    }
    const bool sample = cell_.state().totals.steps + 1 == state_.next_sample_step;
    const Recording rec = !sample                       ? Recording::none
                          : state_.record_contacts_next ? Recording::contacts
                                                        : Recording::statistics;
    cell_.step(rec);
    ++done;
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
  s.stage = static_cast<double>(std::min(state_.stage, Stage::shear));
  s.shear_strain = state_.stage == Stage::shear || state_.stage == Stage::finished ? st.totals.shear_strain : 0;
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
      begin_stage(Stage::shear);
      // The shear stage's first row: the same instant with the plates now driven,
      // the reference of the energy audit.
      Sample start = s;
      start.stage = 2;
      start.shear_strain = 0;
      start.kinetic_energy = cell_.kinetic_energy();
      series_.push_back(start);
    }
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
    case Stage::finished:
      return 1.0;
  }
  return 1.0;
}

}  // namespace gouge::dem
