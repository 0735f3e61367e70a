#pragma once
// Rolling resistance: the elastic–plastic spring-dashpot model ("type C") of Ai, Chen,
// Rotter & Ooi, Powder Technology 206 (2011) 269, on top of the paper's viscoelastic
// Coulomb contact (contact_law.hpp), which gives the force and the tangential history.
//
// Conventions (docs/physics.md, "Rolling resistance"): ω counter-clockwise, n from i to j.
//   relative rotation rate   θ̇_r = ω_i - ω_j           (in 2D)
//   rolling radius           R_r = R_i R_j / (R_i + R_j)
//   rolling stiffness        k_r = β kt R_r²           (β = 'Rolling stiffness'; Iwashita & Oda)
//   spring moment on i       M^k = -k_r θ_r, with the elastic rotation θ_r the history:
//     predictor θ_r^p = θ_r + θ̇_r dt (incremental), then the limit
//     |M^k| <= M_max = μ_r R_r kn Δx_n (with the elastic normal force, as the Coulomb
//     limit), i.e. θ_r = sign(θ_r^p) min(M_max / k_r, |θ_r^p|);
//   damping moment on i      M^d = -C_r θ̇_r below the limit, 0 at it (f = 0 in
//     Ai et al.'s notation, as LIGGGHTS's epsd), C_r = η_r 2 sqrt(I_r k_r), I_r = (1/(I_i + m_i R_i²) + 1/(I_j + m_j
//     R_j²))^-1;
//   moment M = M^k + M^d on i, -M on j.
// θ̇_r is objective: a pair in rigid rotation (ω_i = ω_j) builds no rolling moment. It is
// not the paper's rolling measure V_roll (contact_kinematics.hpp), which also sees the
// branch vector's rotation.
//
// Energy: the spring holds ½ k_r θ_r²; the plastic rolling work ½ k_r (θ_r^p - θ_r)
// (θ_r,before + θ_r,after) >= 0 is centred in time like the frictional work, so that the
// discrete balance telescopes; the damping's power C_r θ̇_r² is viscous.
#include <cmath>
#include <cstddef>
#include <span>

#include "contact_law.hpp"
#include "contact_pair.hpp"
#include "disk.hpp"

namespace gouge::dem {

struct RollingResistanceParameters {
  double friction = 0;          // μ_r; 0: no rolling resistance (the paper's rotating disks)
  double stiffness_factor = 1;  // β in k_r = β kt R_r²
  double damping_ratio = 0.3;   // η_r: C_r = η_r × the critical 2 sqrt(I_r k_r)
};

class RollingResistanceLaw {
 public:
  static constexpr std::size_t history_size = 2;  // {Δx_t, θ_r}
  static constexpr bool has_moment = true;
  static constexpr const char* name = "rolling resistance";

  RollingResistanceLaw(const ContactParameters& contact, const RollingResistanceParameters& rolling)
      : sliding_(contact),
        kn_(contact.normal_stiffness),
        stiffness_(rolling.stiffness_factor * contact.tangential_stiffness),
        friction_(rolling.friction),
        damping_(2 * rolling.damping_ratio) {}

  bool has_history() const { return true; }

  // The rolling radius R_r and stiffness k_r of a pair.
  static double rolling_radius(ContactPair c) { return c.radius_i * c.radius_j / (c.radius_i + c.radius_j); }
  double rolling_stiffness(ContactPair c) const {
    const double r = rolling_radius(c);
    return stiffness_ * r * r;
  }

  ContactResponse evaluate(ContactPair c, double dt, std::span<double, history_size> history) const {
    ContactResponse f = response_of(
        sliding_.evaluate(c.overlap, c.normal_velocity, c.tangential_velocity, c.effective_mass, dt, history[0]));
    const double radius = rolling_radius(c);
    const double kr = stiffness_ * radius * radius;
    const double rate = c.spin_i - c.spin_j;
    const double previous = history[1];
    const double predicted = previous + rate * dt;
    const double limit = friction_ * radius * kn_ * c.overlap / kr;  // M_max / k_r
    f.rolling_limit = std::abs(predicted) > limit;
    const double corrected = std::copysign(std::min(limit, std::abs(predicted)), predicted);
    history[1] = corrected;
    f.rolling_work = 0.5 * kr * (predicted - corrected) * (previous + corrected);
    const double inertia_i = disk_inertia(c.mass_i, c.radius_i) + c.mass_i * c.radius_i * c.radius_i;
    const double inertia_j = disk_inertia(c.mass_j, c.radius_j) + c.mass_j * c.radius_j * c.radius_j;
    const double inertia = inertia_i * inertia_j / (inertia_i + inertia_j);
    const double viscous = f.rolling_limit ? 0.0 : damping_ * std::sqrt(inertia * kr) * rate;
    f.moment = -(kr * corrected + viscous);
    f.viscous_power += viscous * rate;
    return f;
  }

  double elastic_energy(ContactPair c, std::span<const double, history_size> history) const {
    return sliding_.elastic_energy(c, history.first<1>()) + 0.5 * rolling_stiffness(c) * history[1] * history[1];
  }
  ReleasedEnergy released_on_opening(ContactPair c, std::span<const double, history_size> history) const {
    return {sliding_.released_on_opening(c, history.first<1>()).frictional,
            0.5 * rolling_stiffness(c) * history[1] * history[1]};
  }

 private:
  ContactLaw sliding_;
  double kn_, stiffness_, friction_, damping_;
};

}  // namespace gouge::dem
