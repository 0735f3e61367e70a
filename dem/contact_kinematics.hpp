#pragma once
// Kinematic decomposition of a contact (paper, section "Measure of rolling"), computed
// from the same half-step velocities and the same tangential-history update as the
// contact law, inside the engine's contact loop.
//
// Conventions (docs/physics.md, "Contact kinematics"): n from i to j, t = z × n, all
// velocities tangential components along t.
//   objective velocities (Eq. obj)  s_ij =  ω_i R_i + R_i/(R_i+R_j) (v_i - v_j)·t
//                                   s_ji = -ω_j R_j + R_j/(R_i+R_j) (v_j - v_i)·t
//   rigid-body velocity (Eq. rb)    V_rb = (R_j v_i + R_i v_j)·t / (R_i+R_j)
//   branch rotation rate            Ω    = (v_j - v_i)·t / (R_i+R_j)
//   Cosserat rotations (Eq. cosserat) W_ij = ω_i - Ω,  W_ji = ω_j - Ω
// so that s_ij = R_i W_ij and s_ji = -R_j W_ji hold exactly (Eq. theorem). The paper's
// Eq. "omega" prints (v_i - v_j) in Ω, which contradicts its Eq. theorem and would give
// a pair in rigid rotation a Cosserat rotation of twice its rate; we use the rotation
// rate of the branch vector. Like the contact law's v_t, these use the paper's lever
// arms R_i, R_j (n ≈ (x_j - x_i)/(R_i+R_j)), so for an overlapping pair in rigid
// rotation at Ω0 they read W = Ω0 δ/(R_i+R_j), V_dis = Ω0 δ instead of 0: objective to
// O(δ/(R_i+R_j)), about 1e-3 under the paper's load.
//   class: antithetic if s_ij s_ji > 0 (W_ij and W_ji of opposite sense), homothetic
//          otherwise; a zero value counts as homothetic (its rolling, min(|s|), is 0
//          either way).
//   rolling     V_roll = antithetic ? min(|s_ij|, |s_ji|) sign(s_ij) : 0
//   dislocation V_dis  = s_ij - s_ji  (= v_t of the contact law)
//   sliding     V_slid = V_dis - dΔx_t/dt = slip / dt (the Coulomb correction's slip)
#include <algorithm>
#include <cmath>

namespace gouge::dem {

struct ContactKinematics {
  double objective_i = 0, objective_j = 0;  // s_ij, s_ji
  double rigid_body = 0;                    // V_rb
  double branch_rotation = 0;               // Ω
  double cosserat_i = 0, cosserat_j = 0;    // W_ij, W_ji
  double rolling = 0, dislocation = 0, sliding = 0;
  bool antithetic = false;
};

// The rolling rule (paper, "Measure of rolling"): an antithetic couple (s_ij s_ji > 0)
// rolls at the smaller of its objective velocities, with the sign of s_ij; a homothetic
// one does not roll. The one definition, used by the engine and the coarse-graining.
inline bool is_antithetic(double objective_i, double objective_j) { return objective_i * objective_j > 0; }
inline double rolling_velocity(double objective_i, double objective_j) {
  return is_antithetic(objective_i, objective_j)
             ? std::copysign(std::min(std::abs(objective_i), std::abs(objective_j)), objective_i)
             : 0.0;
}

// vt_i = v_i·t, vt_j = v_j·t; slip = Δx_t^p - Δx_t of this step.
inline ContactKinematics contact_kinematics(double radius_i, double radius_j, double spin_i, double spin_j, double vt_i,
                                            double vt_j, double slip, double dt) {
  ContactKinematics k;
  const double sum = radius_i + radius_j;
  const double relative = vt_i - vt_j;
  k.objective_i = spin_i * radius_i + radius_i * relative / sum;
  k.objective_j = -spin_j * radius_j - radius_j * relative / sum;
  k.rigid_body = (radius_j * vt_i + radius_i * vt_j) / sum;
  k.branch_rotation = -relative / sum;
  k.cosserat_i = spin_i - k.branch_rotation;
  k.cosserat_j = spin_j - k.branch_rotation;
  k.antithetic = is_antithetic(k.objective_i, k.objective_j);
  k.rolling = rolling_velocity(k.objective_i, k.objective_j);
  k.dislocation = k.objective_i - k.objective_j;
  k.sliding = slip / dt;
  return k;
}

}  // namespace gouge::dem
