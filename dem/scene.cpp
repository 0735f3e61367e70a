#include "scene.hpp"

#include "disk.hpp"
#include "explicit_stability.hpp"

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
            << " and the smallest disks' mass m_min = " << m_min << ", and 'Time step' is "
            << integration.time_step / dt_limit << " times it (lower 'Normal stiffness' below "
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
