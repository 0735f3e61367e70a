#pragma once
// Viscoelastic frictional contact between two disks (paper Eq. "contact force",
// Eqs. for the tangential predictor and the Coulomb correction "dxt").
//
// Conventions (docs/physics.md): n points from disk i to disk j, t = z × n.
// The force on i is  f_i = -(f_n n + f_t t),  the force on j is -f_i, and the
// torques are  tau_i = R_i f_i·t = -R_i f_t,  tau_j = -R_j f_t.  With
//   v_n = (v_i - v_j)·n                         (> 0 when the disks approach)
//   v_t = w_i R_i + w_j R_j + (v_i - v_j)·t      (slip of i's contact point past j's)
// the elastic parts kn Δx_n and kt Δx_t push the disks apart and against the slip,
// and the viscous parts δ0 m (γn v_n, γt v_t) oppose the relative motion.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>

#include "contact_pair.hpp"

namespace gouge::dem {

struct ContactParameters {
  double normal_stiffness = 1.0;       // kn
  double tangential_stiffness = 0.1;   // kt
  double normal_damping = 0.001;       // γn
  double tangential_damping = 0.0001;  // γt
  double friction = 0.5;               // μ
  double mean_radius = 1.0;            // R0, sets δ0 = Δx_n / R0
};

// The law with its coefficients folded once (the step loop multiplies instead of
// dividing). One contact for one time step: `tangential_displacement` is the contact's
// history Δx_t, on entry its value after the previous step, on exit the corrected
// value. `overlap` must be positive (the caller resets the history of open contacts).
//
// As a contact law of the engine (contact_pair.hpp, docs/contact-laws.md): a history of
// one double per pair, Δx_t; no contact moment; the energy bookkeeping of the audit
// (docs/physics.md, "Energy audit") in elastic_energy() and released_on_opening().
class ContactLaw {
 public:
  static constexpr std::size_t history_size = 1;  // Δx_t
  static constexpr bool has_moment = false;
  static constexpr const char* name = "Coulomb";

  explicit ContactLaw(const ContactParameters& p)
      : kn_(p.normal_stiffness),
        kt_(p.tangential_stiffness),
        gamma_n_(p.normal_damping),
        gamma_t_(p.tangential_damping),
        coulomb_(p.friction * p.normal_stiffness / p.tangential_stiffness),
        inv_mean_radius_(1.0 / p.mean_radius) {}

  ContactForce evaluate(double overlap, double normal_velocity, double tangential_velocity, double effective_mass,
                        double dt, double& tangential_displacement) const {
    ContactForce f;
    const double previous = tangential_displacement;
    const double predicted = previous + tangential_velocity * dt;
    const double limit = coulomb_ * overlap;  // μ kn Δx_n / kt
    const double magnitude = std::min(limit, std::abs(predicted));
    f.sliding = std::abs(predicted) > limit;
    const double corrected = std::copysign(magnitude, predicted);
    tangential_displacement = corrected;
    f.slip = predicted - corrected;
    f.frictional_work = 0.5 * kt_ * f.slip * (previous + corrected);

    const double damping = overlap * inv_mean_radius_ * effective_mass;  // δ0 m
    const double viscous_n = damping * gamma_n_ * normal_velocity;
    const double viscous_t = damping * gamma_t_ * tangential_velocity;
    f.elastic_tangential = kt_ * corrected;
    f.normal = kn_ * overlap + viscous_n;
    f.tangential = f.elastic_tangential + viscous_t;
    f.viscous_power = viscous_n * normal_velocity + viscous_t * tangential_velocity;
    return f;
  }

  // The engine's form: the pair's history is {Δx_t}.
  ContactResponse evaluate(ContactPair c, double dt, std::span<double, history_size> history) const {
    return response_of(evaluate(c.overlap, c.normal_velocity, c.tangential_velocity, c.effective_mass, dt, history[0]));
  }
  // Without friction the history stays 0, and the engine need not keep it.
  bool has_history() const { return coulomb_ > 0; }
  // ½ kn Δx_n² + ½ kt Δx_t², the springs of a touching pair with its history.
  double elastic_energy(ContactPair c, std::span<const double, history_size> history) const {
    return 0.5 * kn_ * c.overlap * c.overlap + 0.5 * kt_ * history[0] * history[0];
  }
  // ½ kt Δx_t²: what the tangential spring of an opening pair still holds, counted as
  // frictional dissipation. Up to ½ (μ kn Δx_n)² / kt for a sticking pair that opens
  // within a step: 57 % of the heat at μ = 8 (docs/physics.md, "Energy audit").
  ReleasedEnergy released_on_opening(ContactPair, std::span<const double, history_size> history) const {
    return {0.5 * kt_ * history[0] * history[0], 0.0};
  }

  double normal_stiffness() const { return kn_; }
  double tangential_stiffness() const { return kt_; }
  double normal_damping() const { return gamma_n_; }

 private:
  double kn_, kt_, gamma_n_, gamma_t_, coulomb_, inv_mean_radius_;
};

inline ContactForce evaluate_contact(const ContactParameters& p, double overlap, double normal_velocity,
                                     double tangential_velocity, double effective_mass, double dt,
                                     double& tangential_displacement) {
  return ContactLaw(p).evaluate(overlap, normal_velocity, tangential_velocity, effective_mass, dt,
                                tangential_displacement);
}

}  // namespace gouge::dem
