#include "explicit_stability.hpp"

#include <cmath>
#include <sstream>

#include "disk.hpp"

namespace gouge::dem {

std::vector<ExplicitLimit> explicit_limits_exceeded(const SceneParameters& scene, double viscosity,
                                                    const std::string& viscosity_parameter,
                                                    std::size_t top_plate_disks) {
  const auto& law = scene.material.contact;
  const double dt = scene.integration.time_step;
  std::vector<ExplicitLimit> out;
  auto check = [&](const std::string& parameter, double value, double rate, double limit, const std::string& term) {
    if (rate * dt >= limit) out.push_back({parameter, value, rate * dt, limit, term});
  };
  // Body viscosity: force -gamma m v (rate gamma) and torque -gamma m R^2 omega on
  // I = m R^2 / 2 (rate 2 gamma).
  if (scene.material.rotation)
    check(viscosity_parameter, viscosity, 2 * viscosity, 2,
          "the viscous torque -gamma m R^2 omega (rate 2 gamma on a disk's spin)");
  else
    check(viscosity_parameter, viscosity, viscosity, 2, "the viscous force -gamma m v (rate gamma)");
  // The plate coupling f_b = kn delta + gamma_n m v_n: rate gamma_n on a plate disk, with
  // its spring; measured stable at gamma_n dt = 1, unstable at 1.5.
  check("Normal damping", law.normal_damping, law.normal_damping, 1.2,
        "the dashpot gamma_n m v_n holding each plate disk to its wall (rate gamma_n)");
  // The contact dashpots delta0 m_eff gamma v: rate delta0 gamma on the pair's reduced mass,
  // delta0 up to 'Maximum overlap fraction' of the smallest radius; tangentially the
  // spins add to the pair's mobility (up to 3 times, two equal disks).
  const double delta0 =
      scene.stability.max_overlap_fraction * scene.cell.min_radius_factor;  // overlap / R0 at the largest
  check("Normal damping", law.normal_damping, delta0 * law.normal_damping, 2,
        "the contact dashpot delta0 m_eff gamma_n v_n (rate delta0 gamma_n, delta0 up to the largest overlap the run "
        "allows)");
  check("Tangential damping", law.tangential_damping,
        (scene.material.rotation ? 3 : 1) * delta0 * law.tangential_damping, 2,
        "the contact dashpot delta0 m_eff gamma_t v_t (rate up to 3 delta0 gamma_t with the spins)");
  // The top wall: mass M on the springs kn of its disks, omega^2 ~ n kn / M (a light
  // wall; a heavy one is bounded by its disks' own springs, which validate() checks).
  const double plate_mass = scene.loading.plate_mass;
  if (plate_mass > 0 && top_plate_disks > 0) {
    const double omega = std::sqrt(static_cast<double>(top_plate_disks) * law.normal_stiffness / plate_mass);
    check("Plate mass", plate_mass, omega, 2,
          "the top wall's vertical motion on the springs kn of its " + std::to_string(top_plate_disks) +
              " disks (rate sqrt(n kn / M))");
  }
  return out;
}

std::string stable_alternative(const ExplicitLimit& e, double time_step) {
  const double ratio = e.rate_dt / e.limit;  // >= 1
  // The rate is proportional to the parameter, except the wall's: 1 / sqrt(M).
  const bool mass = e.parameter == "Plate mass";
  std::ostringstream msg;
  msg << (mass ? "raise" : "lower") << " '" << e.parameter << "' to " << (mass ? "above " : "below ")
      << (mass ? e.value * ratio * ratio : e.value / ratio) << ", or 'Time step' below " << time_step / ratio;
  return msg.str();
}

std::string explicit_limits_diagnosis(const std::vector<ExplicitLimit>& exceeded, double time_step) {
  if (exceeded.empty()) return {};
  std::ostringstream msg;
  msg << "Likely cause (docs/stability.md): ";
  for (std::size_t k = 0; k < exceeded.size(); ++k) {
    const ExplicitLimit& e = exceeded[k];
    msg << (k == 0 ? "" : "; ") << "'" << e.parameter << "' = " << e.value << " sets " << e.term
        << ", which velocity Verlet integrates explicitly: its rate x 'Time step' is " << e.rate_dt
        << ", beyond the stable " << e.limit << " (" << stable_alternative(e, time_step) << ")";
  }
  msg << ".";
  return msg.str();
}

}  // namespace gouge::dem
