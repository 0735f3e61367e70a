#include "scene.hpp"

#include "disk.hpp"
#include "explicit_stability.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <utility>
#include <vector>

namespace gouge::dem {
namespace {

[[noreturn]] void fail(const std::string& name, double value, const std::string& allowed) {
  std::ostringstream text;
  text << value;
  throw ParameterError("parameter", name, text.str(), allowed);
}

std::string readable(double v) {
  std::ostringstream text;
  text << v;
  return text.str();
}

// The layer's height once compacted (solid fraction about 0.8), for the step counts.
double compacted_height(const SceneParameters& s) {
  const double a = s.cell.min_radius_factor, b = s.cell.max_radius_factor, r0 = s.material.contact.mean_radius;
  const double mean_square_radius = r0 * r0 * (a * a + a * b + b * b) / 3;
  return s.cell.disk_count * pi * mean_square_radius / (s.cell.length * 0.8);
}

// A scale the scene forms from `name`'s value (and others): within [smallest_scale,
// largest_scale], or the entry is refused with the scale's name and value.
void require_scale(const std::string& name, double value, const std::string& scale, double scale_value,
                   double smallest = smallest_scale) {
  if (scale_value >= smallest && scale_value <= largest_scale) return;
  fail(name, value,
       "makes " + scale + " = " + readable(scale_value) + ", outside [" + readable(smallest) + ", " +
           readable(largest_scale) +
           "], the range in which the run's products of such scales stay representable in double precision "
           "(docs/stability.md, 'Representable scales')");
}

// A product of two scales (an energy): its lower bound is the square of a scale's.
void require_product(const std::string& name, double value, const std::string& scale, double scale_value) {
  require_scale(name, value, scale, scale_value, smallest_scale * smallest_scale);
}

void require_steps(const std::string& name, double value, const std::string& what, double steps, double dt) {
  if (steps <= largest_stage_steps) return;
  fail(name, value,
       "makes " + what + " take " + readable(steps) + " time steps of 'Time step' = " + readable(dt) +
           ", more than the " + readable(largest_stage_steps) +
           " a stage may take (its counters are 64-bit integers, and 1e15 steps of 400 disks take about 300 years)");
}

// Every scale and step count the run will form, checked before any is formed in an
// integer or multiplied further (docs/stability.md, "Representable scales"). Only the
// entries that are positive are checked here; the checks below refuse the others.
void check_scales(const SceneParameters& s) {
  const auto& c = s.cell;
  const auto& law = s.material.contact;
  const double r0 = law.mean_radius, r_min = c.min_radius_factor * r0, r_max = c.max_radius_factor * r0;
  require_scale("Mean radius", r0, "the mean radius R0", r0);
  require_scale("Minimum radius factor", c.min_radius_factor, "the smallest radius", r_min);
  require_scale("Maximum radius factor", c.max_radius_factor, "the largest radius", r_max);
  // Each plate is a row of disks of radius >= r_min along L.
  if (!(c.length / (2 * r_min) <= 1e8))
    fail("Cell length", c.length,
         "must be at most 2e8 smallest radii r_min = 'Minimum radius factor' x 'Mean radius' = " + readable(r_min) +
             ", " + readable(2e8 * r_min) + ": each plate is a row of L / (2 r_min) disks, at most 1e8");
  const double m_min = disk_mass(s.material.density, r_min), m_max = disk_mass(s.material.density, r_max);
  require_scale("Density", s.material.density, "the smallest disk's mass rho pi r_min^2", m_min);
  require_product("Density", s.material.density, "the largest disk's moment of inertia m r_max^2 / 2",
                  0.5 * m_max * r_max * r_max);
  require_scale("Density", s.material.density, "the largest disk's mass rho pi r_max^2", m_max);
  require_scale("Normal stiffness", law.normal_stiffness, "the spring force kn r_max", law.normal_stiffness * r_max);
  require_product("Normal stiffness", law.normal_stiffness, "the spring energy kn r_max^2",
                  law.normal_stiffness * r_max * r_max);
  require_product("Tangential stiffness", law.tangential_stiffness, "the spring energy kt r_max^2",
                  law.tangential_stiffness * r_max * r_max);
  const double v0 = s.loading.shear_velocity, dt = s.integration.time_step;
  if (s.loading.pressure > 0) {
    require_scale("Pressure", s.loading.pressure, "the plate's load p0 L", s.loading.pressure * c.length);
    require_product("Pressure", s.loading.pressure, "the work p0 L r_max of the load over a radius",
                    s.loading.pressure * c.length * r_max);
  }
  if (v0 > 0) {
    require_scale("Shear velocity", v0, "the shear velocity v0", v0);
    require_product("Shear velocity", v0,
                    "with the largest disk's mass m_max = " + readable(m_max) +
                        " (from 'Density'), the kinetic energy m_max v0^2 of a disk at the plates' speed",
                    m_max * v0 * v0);
  }
  if (s.loading.plate_mass > 0) {
    require_scale("Plate mass", s.loading.plate_mass, "the plate's mass", s.loading.plate_mass);
    // A wall too heavy to move under its load p0 L within the preparation would start
    // the shear on a layer it never pressed (a run that finishes with mu_h undefined).
    // The bound is loose on purpose: a fall of one mean radius, from rest.
    const double available = s.protocol.compression_time + s.protocol.relaxation_max_time;
    const double heaviest = s.loading.pressure * c.length * available * available / (2 * r0);
    if (s.loading.pressure > 0 && !(s.loading.plate_mass <= heaviest))
      fail("Plate mass", s.loading.plate_mass,
           "must be at most p0 L t^2 / (2 R0) = " + readable(heaviest) +
               ": heavier, the plate does not move one mean radius under its load within t = 'Compression time' + "
               "'Relaxation maximum time' = " +
               readable(available) + ", and the shear would start on a layer it never pressed");
  }
  if (s.loading.plate_mass > 0) {
    if (v0 > 0)
      require_product("Plate mass", s.loading.plate_mass, "the plate's kinetic energy M v0^2",
                      s.loading.plate_mass * v0 * v0);
  }
  if (dt > 0) {
    require_scale("Time step", dt, "the time step", dt);
    require_steps("Compression time", s.protocol.compression_time, "the compression", s.protocol.compression_time / dt,
                  dt);
    require_steps("Relaxation maximum time", s.protocol.relaxation_max_time, "the relaxation",
                  s.protocol.relaxation_max_time / dt, dt);
    require_steps("Probe time", s.protocol.probe_time, "each phase of the elastic probe", s.protocol.probe_time / dt,
                  dt);
    require_steps("Preparation sample interval", s.output.preparation_sample_interval, "the sample interval",
                  s.output.preparation_sample_interval / dt, dt);
    if (v0 > 0) {
      const double steps_per_strain = compacted_height(s) / (2 * v0 * dt);
      require_steps("Shear velocity", v0, "each unit of shear strain (about the compacted layer's height / 2 v0)",
                    steps_per_strain, dt);
      require_steps("Shear strain", s.protocol.shear_strain, "the shear stage (about)",
                    steps_per_strain * s.protocol.shear_strain, dt);
    }
  }
  // The snapshot interval is counted in samples.
  if (s.output.snapshots_per_strain > 0 && !(s.output.samples_per_strain / s.output.snapshots_per_strain <= 1e15))
    fail("Samples per unit strain", s.output.samples_per_strain,
         "must be at most 1e15 times 'Snapshots per unit strain', " + readable(1e15 * s.output.snapshots_per_strain) +
             " (a snapshot is taken every so many samples, counted in a 64-bit integer)");
}

}  // namespace

void SceneParameters::validate() const {
  const InRunFieldParameters& f = output.in_run;
  if (f.enabled && !(f.end_fraction > f.start_fraction))
    fail("In-run field end fraction", f.end_fraction,
         "must be > 'In-run field start fraction' = " + std::to_string(f.start_fraction) +
             " (the window of the in-run fields is empty)");
  const auto& c = cell;
  const auto& law = material.contact;
  if (c.disk_count < 1) fail("Number of disks", c.disk_count, "must be at least 1");
  if (!(c.min_radius_factor > 0)) fail("Minimum radius factor", c.min_radius_factor, "must be > 0");
  if (!(c.max_radius_factor >= c.min_radius_factor))
    fail("Maximum radius factor", c.max_radius_factor,
         "must be >= 'Minimum radius factor' = " + std::to_string(c.min_radius_factor));
  if (!(law.mean_radius > 0)) fail("Mean radius", law.mean_radius, "must be > 0");
  const double r_max = c.max_radius_factor * law.mean_radius;
  const double reach = 2 * r_max + integration.verlet_skin;
  if (!(integration.verlet_skin <= largest_skin(c.length, r_max))) {
    std::ostringstream allowed;
    allowed << "the disks cannot fit the cell: it must be at least 3 × (largest diameter + "
               "'Verlet skin') = "
            << 3 * reach
            << " long, so that the plates hold several disks and the periodic "
               "neighbour search sees each pair once";
    fail("Cell length", c.length, allowed.str());
  }
  if (!(c.initial_solid_fraction > 0 && c.initial_solid_fraction <= 0.6))
    fail("Initial solid fraction", c.initial_solid_fraction, "must be in (0, 0.6]");
  if (!(law.normal_stiffness > 0)) fail("Normal stiffness", law.normal_stiffness, "must be > 0");
  if (!(law.tangential_stiffness > 0)) fail("Tangential stiffness", law.tangential_stiffness, "must be > 0");
  if (!(material.density > 0)) fail("Density", material.density, "must be > 0");
  const auto& rolling = material.rolling;
  if (!(rolling.friction >= 0)) fail("Rolling friction", rolling.friction, "must be >= 0");
  // A rolling moment needs disks that turn: without rotation it would never act, and a
  // scene that asks for it is more likely a mistake than a choice.
  if (rolling.friction > 0 && !material.rotation)
    fail("Rolling friction", rolling.friction,
         "must be 0 with 'Rotation' = false: the rolling moment acts on the disks' rotation only");
  if (rolling.friction > 0 && !(rolling.stiffness_factor > 0))
    fail("Rolling stiffness", rolling.stiffness_factor, "must be > 0 with 'Rolling friction' > 0");
  if (!(rolling.damping_ratio >= 0)) fail("Rolling damping ratio", rolling.damping_ratio, "must be >= 0");

  check_scales(*this);

  // Velocity Verlet is unstable for dt >= 2/ω; the stiffest oscillator is a pair of
  // the smallest disks, ω² = kn / m_eff with m_eff = m_min / 2.
  const double r_min = c.min_radius_factor * law.mean_radius;
  const double m_min = material.density * pi * r_min * r_min;
  double dt_limit = 2.0 / std::sqrt(law.normal_stiffness / (0.5 * m_min));
  // kn / m_eff overflows for the stiffest kn (1e308): the same limit, formed the other way.
  if (!(dt_limit > 0)) dt_limit = 2.0 * std::sqrt(0.5 * m_min) / std::sqrt(law.normal_stiffness);
  if (!(integration.time_step > 0 && integration.time_step < dt_limit)) {
    std::ostringstream allowed;
    allowed.precision(17);  // the printed limit itself is refused: it must read as refused
    allowed << "must be in (0, " << dt_limit
            << "): beyond, velocity Verlet is unstable for a contact between two of the smallest "
               "disks (accurate runs use about 1/40 of a contact duration)";
    allowed.precision(6);
    // The limit is that of the stiffness: name it, so that a stiffness beyond what the
    // time step allows is seen as the cause.
    if (integration.time_step > 0)
      allowed << "; the limit is 2 / sqrt(kn / (m_min / 2)) for 'Normal stiffness' kn = " << law.normal_stiffness
              << " and the smallest disks' mass m_min = " << m_min << " (from 'Density' = " << material.density
              << " and the smallest radius " << r_min << "), and 'Time step' is " << integration.time_step / dt_limit
              << " times it (lower 'Normal stiffness' below "
              << law.normal_stiffness * (dt_limit / integration.time_step) * (dt_limit / integration.time_step)
              << ", or 'Time step')";
    fail("Time step", integration.time_step, allowed.str());
  }
  // The rolling moment turns the spins alone (inertia I = ½ m r², not the ¾ m r² of a
  // disk rolling on its contact), a disk carries several rolling springs, and the damper
  // is explicit. Bound: a smallest disk, k_r <= β kt r² (R_r < r), z = 6 springs, its
  // neighbours counter-rotating or fixed: ω² <= 2 z β kt / m_min; explicit damping of
  // ratio ζ lowers velocity Verlet's limit dt < 2/ω by sqrt(1 + ζ²) - ζ, with ζ up to
  // √3 η_r (the damper is sized for ¾ m r² in rolling_resistance_law.hpp). Measured on
  // the 400-disk quick scene at dt = 0.05, η_r = 0.3: β = 300 closes the energy audit
  // (-9e-5), β = 1000 does not (-29 × the plate work); this bound is 386.
  if (rolling.friction > 0) {
    const double dt = integration.time_step;
    constexpr double springs_per_disk = 6;
    const double zeta = std::sqrt(3.0) * rolling.damping_ratio;
    const double damping_factor = std::sqrt(1 + zeta * zeta) - zeta;
    const double beta_limit = 4 * damping_factor * damping_factor * m_min /
                              (2 * springs_per_disk * law.tangential_stiffness * dt * dt);  // dt < 2/ω
    if (!(rolling.stiffness_factor < beta_limit)) {
      std::ostringstream allowed;
      allowed << "must be below " << beta_limit << " for 'Time step' = " << integration.time_step
              << " and 'Rolling damping ratio' = " << rolling.damping_ratio
              << ": beyond, velocity Verlet is unstable for the rolling springs of the smallest disks";
      fail("Rolling stiffness", rolling.stiffness_factor, allowed.str());
    }
  }
  // The explicit terms besides the contact spring (explicit_stability.hpp: dashpots, the
  // viscosities of the shear and of the preparation, a light top wall) beyond their
  // stable step blow a run up in its first steps (docs/stability.md): refused here. The
  // top row holds at least L / (2 r_max) plate disks.
  const auto top_plate_disks = static_cast<std::size_t>(c.length / (2 * r_max));
  for (const auto& [viscosity, name] : {std::pair<double, const char*>{material.body_viscosity, "Body viscosity"},
                                        {protocol.preparation_viscosity, "Preparation viscosity"}}) {
    const std::vector<ExplicitLimit> exceeded = explicit_limits_exceeded(*this, viscosity, name, top_plate_disks);
    if (exceeded.empty()) continue;
    const ExplicitLimit& e = exceeded.front();
    std::ostringstream allowed;
    allowed << "must keep its rate x 'Time step' below " << e.limit << ": it sets " << e.term
            << ", which velocity Verlet integrates explicitly, and its rate x 'Time step' is " << e.rate_dt << " ("
            << stable_alternative(e, integration.time_step) << ")";
    fail(e.parameter, e.value, allowed.str());
  }
  const auto& in = integration;
  if (!(in.verlet_skin > 0)) fail("Verlet skin", in.verlet_skin, "must be > 0");
  if (!(in.minimum_skin > 0)) fail("Minimum Verlet skin", in.minimum_skin, "must be > 0");
  if (!(in.maximum_skin >= in.minimum_skin))
    fail("Maximum Verlet skin", in.maximum_skin,
         "must be >= 'Minimum Verlet skin' = " + std::to_string(in.minimum_skin));
  if (in.adaptive_skin && !(in.verlet_skin >= in.minimum_skin && in.verlet_skin <= in.maximum_skin)) {
    std::ostringstream allowed;
    allowed << "must be in ['Minimum Verlet skin', 'Maximum Verlet skin'] = [" << in.minimum_skin << ", "
            << in.maximum_skin << "] with 'Adaptive skin' on (it is the first skin)";
    fail("Verlet skin", in.verlet_skin, allowed.str());
  }
  if (!(loading.pressure > 0)) fail("Pressure", loading.pressure, "must be > 0");
  if (!(loading.shear_velocity > 0)) fail("Shear velocity", loading.shear_velocity, "must be > 0");
  if (!(protocol.shear_strain > 0)) fail("Shear strain", protocol.shear_strain, "must be > 0");
  if (!(protocol.preparation_friction == -1 ||
        (protocol.preparation_friction >= 0 && std::isfinite(protocol.preparation_friction))))
    fail("Preparation friction", protocol.preparation_friction, "must be -1 (the material's) or >= 0");
  if (!(protocol.probe_shear_strain > 0 && protocol.probe_shear_strain <= 0.01))
    fail("Probe shear strain", protocol.probe_shear_strain, "must be in (0, 0.01] (the linear range)");
  if (!(protocol.probe_pressure_step > 0 && protocol.probe_pressure_step <= 0.5))
    fail("Probe pressure step", protocol.probe_pressure_step, "must be in (0, 0.5] (a fraction of 'Pressure')");
  // One sample per step at least: a phase holds probe_samples_per_phase samples.
  const double shortest_probe = 128 * integration.time_step;
  if (!(protocol.probe_time == 0 || protocol.probe_time >= shortest_probe)) {
    std::ostringstream allowed;
    allowed << "must be 0 (automatic) or at least 128 'Time step' = " << shortest_probe
            << " (each ramp and hold takes 128 samples)";
    fail("Probe time", protocol.probe_time, allowed.str());
  }
}

// The sizes behind estimate_memory, per disk (docs/stability.md, "Memory"). Measured:
// 0.5 kB per disk of peak RSS in the compression of 25 600 disks beside 1 600 (a loose
// packing, few pairs); a dense packing lists about twice the pairs. A snapshot holds 8
// numbers per disk and 16 per contact, about 2.2 contacts per disk, held twice (in
// memory and in run.h5's image); a sample holds about 40 numbers, also twice.
constexpr double bytes_per_disk = 1000, bytes_per_snapshot_disk = 2 * (8 * 8 + 2.2 * 16 * 8);
constexpr double bytes_per_sample = 2 * 40 * 8, fixed_bytes = 200e6;
// The in-run grid's sums (about 40 per node, two copies).
constexpr double bytes_per_grid_node = 2 * 40 * 8;

double MemoryEstimate::total() const {
  return fixed_bytes + state_bytes + stage_snapshot_bytes + snapshot_bytes + series_bytes + field_bytes;
}

std::string MemoryEstimate::parameter() const {
  const double with_disks = state_bytes + stage_snapshot_bytes;
  const double largest = std::max({with_disks, snapshot_bytes, series_bytes, field_bytes});
  if (largest == snapshot_bytes) return "Snapshots per unit strain";
  if (largest == series_bytes) return "Samples per unit strain";
  if (largest == field_bytes) return "In-run field grid nx";
  return plate_disks > disks - plate_disks ? "Cell length" : "Number of disks";
}

std::string MemoryEstimate::describe() const {
  const double gib = 1024.0 * 1024 * 1024;
  std::ostringstream text;
  text.precision(3);
  text << total() / gib << " GiB (" << state_bytes / gib << " GiB of state and neighbour list, "
       << (stage_snapshot_bytes + snapshot_bytes) / gib << " GiB of snapshots, " << series_bytes / gib
       << " GiB of time series, " << field_bytes / gib << " GiB of in-run fields)";
  return text.str();
}

MemoryEstimate estimate_memory(const SceneParameters& s) {
  MemoryEstimate m;
  const double r_min = s.cell.min_radius_factor * s.material.contact.mean_radius;
  m.plate_disks = 2 * s.cell.length / (2 * r_min);  // the plates' rows at most
  m.disks = s.cell.disk_count + m.plate_disks;
  m.state_bytes = bytes_per_disk * m.disks;
  const double stages = 4;  // one snapshot more at the end of each stage
  m.stage_snapshot_bytes = bytes_per_snapshot_disk * m.disks * stages;
  m.snapshot_bytes = bytes_per_snapshot_disk * m.disks * s.output.snapshots_per_strain * s.protocol.shear_strain;
  double preparation_samples = 0;
  if (s.output.preparation_sample_interval > 0)
    preparation_samples =
        (s.protocol.compression_time + s.protocol.relaxation_max_time) / s.output.preparation_sample_interval;
  m.series_bytes = bytes_per_sample * (s.output.samples_per_strain * s.protocol.shear_strain + preparation_samples);
  const InRunFieldParameters& f = s.output.in_run;
  if (f.enabled) {
    const double w = f.width > 0 ? f.width : s.material.contact.mean_radius;
    const double nx = f.nx > 0 ? f.nx : 2 * s.cell.length / w;
    const double ny = f.ny > 0 ? f.ny : 2.2 * compacted_height(s) / w;
    m.field_bytes = bytes_per_grid_node * nx * ny;
  }
  return m;
}

void check_memory(const SceneParameters& scene, double available_bytes) {
  const MemoryEstimate m = estimate_memory(scene);
  if (m.total() <= available_bytes) return;
  const std::string name = m.parameter();
  double value = scene.cell.disk_count;
  if (name == "Snapshots per unit strain") value = scene.output.snapshots_per_strain;
  if (name == "Samples per unit strain") value = scene.output.samples_per_strain;
  if (name == "In-run field grid nx") value = scene.output.in_run.nx;
  if (name == "Cell length") value = scene.cell.length;
  std::ostringstream allowed;
  allowed.precision(3);
  allowed << "makes a run of " << m.disks << " disks ('Number of disks' = " << scene.cell.disk_count
          << " and the plates') need about " << m.describe() << " of memory, more than this machine's "
          << available_bytes / (1024.0 * 1024 * 1024) << " GiB (docs/stability.md, 'Memory')";
  fail(name, value, allowed.str());
}

double contact_duration(const SceneParameters& scene) {
  const auto& law = scene.material.contact;
  const double m0 = disk_mass(scene.material.density, law.mean_radius);
  return pi * std::sqrt(0.5 * m0 / law.normal_stiffness);
}

double probe_phase_time(const SceneParameters& scene) {
  if (scene.protocol.probe_time > 0) return scene.protocol.probe_time;
  return probe_contact_durations * contact_duration(scene);
}

}  // namespace gouge::dem
