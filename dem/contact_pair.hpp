#pragma once
// The seam between the engine and a contact law (docs/contact-laws.md): what a law
// sees of one touching pair for one step, and what it gives back. The engine's pair
// pass fills a ContactPair for every listed pair (touching or not: it selects, it does
// not branch) and calls Law::evaluate with the pair's history, Law::history_size
// doubles that the neighbour list keeps beside the pair and carries over rebuilds.
//
// Conventions (docs/physics.md): n from i to j, t = z × n, ω counter-clockwise. The force
// on i is -(f_n n + f_t t), on j its opposite; the torques are
//   τ_i = -R_i f_t + M,   τ_j = -R_j f_t - M,
// with M the law's contact moment on i (0 for a law without one, Law::has_moment).
#include <cstddef>

namespace gouge::dem {

struct ContactPair {
  double overlap = 0;              // Δx_n = R_i + R_j - r_ij (> 0 while touching)
  double normal_velocity = 0;      // v_n = (v_i - v_j)·n
  double tangential_velocity = 0;  // v_t = ω_i R_i + ω_j R_j + (v_i - v_j)·t
  double effective_mass = 0;       // m_i m_j / (m_i + m_j)
  double radius_i = 0, radius_j = 0;
  double spin_i = 0, spin_j = 0;  // ω (0 when the scene does not rotate)
  double mass_i = 0, mass_j = 0;
};

struct ContactForce {
  double normal = 0;              // f_n: kn Δx_n + δ0 m γn v_n
  double tangential = 0;          // f_t: kt Δx_t + δ0 m γt v_t
  double elastic_tangential = 0;  // kt Δx_t, the part that does frictional work
  double slip = 0;                // Δx_t^p - Δx_t over the step: sliding displacement (same sign as Δx_t)
  // kt · slip · ½(Δx_t before + after the step) >= 0: the energy the Coulomb correction
  // removes, centred in time so that the discrete energy balance of velocity Verlet
  // telescopes (docs/physics.md, "Energy audit").
  double frictional_work = 0;
  double viscous_power = 0;  // δ0 m (γn v_n² + γt v_t²) >= 0
  bool sliding = false;      // the Coulomb correction was active
};

// What a law gives back for a pair and a step: ContactForce's fields (but the elastic
// part of f_t, which the engine does not need), and the moment part of a law that has one. Flat (no base, the flags
// last), so that the compiler keeps it in registers in the vectorised pair loop.
struct ContactResponse {
  double normal = 0, tangential = 0, slip = 0, frictional_work = 0, viscous_power = 0;
  double moment = 0;        // M: the contact moment on i (-M on j)
  double rolling_work = 0;  // energy the rolling limit removed this step (>= 0)
  bool sliding = false;
  bool rolling_limit = false;  // the moment is at its limit (fully mobilised)
};

inline ContactResponse response_of(const ContactForce& f) {
  ContactResponse r;
  r.normal = f.normal;
  r.tangential = f.tangential;
  r.slip = f.slip;
  r.frictional_work = f.frictional_work;
  r.viscous_power = f.viscous_power;
  r.sliding = f.sliding;
  return r;
}

// The energy a pair's history still holds when the pair opens and the engine resets the
// history to 0: counted as dissipated, by kind, so that the energy audit closes.
struct ReleasedEnergy {
  double frictional = 0;  // of the tangential spring: added to the frictional dissipation
  double rolling = 0;     // of a rolling spring: added to the rolling dissipation
};

}  // namespace gouge::dem
