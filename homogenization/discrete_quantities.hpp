#pragma once
// The per-disk and per-contact quantities of one snapshot that the coarse-graining
// spreads (docs/homogenization.md, "Discrete quantities"): masses, inertias, branch
// vectors, contact forces and the homothetic / antithetic split of each contact's
// couple of Cosserat rotations. Plain data, no I/O.
#include <cstdint>
#include <vector>

#include "dem/snapshot.hpp"

namespace gouge::homogenization {

struct DiskQuantities {
  std::vector<double> mass, inertia, area;  // ρπR², mR²/2, πR²
};

// One contact between disks i < j (n from i to j, t = z × n, as in docs/physics.md).
struct ContactQuantities {
  std::uint32_t i = 0, j = 0;
  double bx = 0, by = 0;        // branch vector x_j - x_i (minimum image along x)
  double fx = 0, fy = 0;        // F = f_n n + f_t t: the force of i on j (= -force on i)
  double tangential_force = 0;  // f_t (torques τ_i = -R_i f_t + M, τ_j = -R_j f_t - M)
  double moment = 0;            // M, the contact law's moment on i (rolling resistance; 0 without)
  double radius_i = 0, radius_j = 0;
  double cosserat_i = 0, cosserat_j = 0;      // W_ij, W_ji (paper Eq. cosserat)
  double homothetic_i = 0, homothetic_j = 0;  // W^h: the homothetic part of the couple
  double antithetic_i = 0, antithetic_j = 0;  // W^a = W - W^h: the pure-rolling part
  double rolling = 0, dislocation = 0, sliding_velocity = 0;
  bool sliding = false;
};

DiskQuantities disk_quantities(const dem::Snapshot& s, double density);

// Uses the snapshot's contact kinematics when it has them (the DEM's own classification,
// from its half-step velocities); otherwise computes them from the snapshot's velocities
// and spins with dem::contact_kinematics, and the sliding velocity is then unknown (NaN).
std::vector<ContactQuantities> contact_quantities(const dem::Snapshot& s, double cell_length);

// Split of a couple (W_ij, W_ji) into a homothetic and an antithetic (pure rolling)
// couple, from the objective velocities s_ij = R_i W_ij, s_ji = -R_j W_ji (Eq. theorem):
//   V_roll = min(|s_ij|, |s_ji|) sign(s_ij) if s_ij s_ji > 0 (antithetic), else 0;
//   W^a_ij = V_roll / R_i,  W^a_ji = -V_roll / R_j   (opposite senses, R_i W^a_ij + R_j W^a_ji = 0);
//   W^h = W - W^a         (same sense or one of them zero: no rolling).
struct CoupleSplit {
  double homothetic_i, homothetic_j, antithetic_i, antithetic_j, rolling;
};
CoupleSplit split_couple(double radius_i, double radius_j, double cosserat_i, double cosserat_j);

}  // namespace gouge::homogenization
