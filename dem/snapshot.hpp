#pragma once
// A picture of the cell at one step: every disk and every contact, as recorded by
// the contact loop of that step.
#include <cstdint>
#include <vector>

#include "shear_cell.hpp"

namespace gouge::dem {

struct Snapshot {
  std::int64_t step = 0;
  double time = 0;
  double shear_strain = 0;
  int stage = 0;
  // disks (free, then bottom plate, then top plate)
  std::vector<double> x, y, radius, vx, vy, spin;
  std::vector<double> displacement_x, displacement_y;  // since the reference (shear start)
  std::vector<std::uint8_t> kind;
  // contacts
  std::vector<std::uint32_t> contact_i, contact_j;
  std::vector<double> normal_force, tangential_force, tangential_displacement;
  std::vector<std::uint8_t> sliding;
  // The contact law's moment M on i (-M on j), contact_pair.hpp; empty for a law without
  // one ('Rolling friction' = 0), where it is 0.
  std::vector<double> contact_moment;
  // Contact kinematics (empty when switched off): per contact, and per disk the mean
  // Cosserat rotation over its contacts.
  std::vector<double> objective_i, objective_j, rigid_body, branch_rotation, cosserat_i, cosserat_j;
  std::vector<double> rolling, dislocation, sliding_velocity;
  std::vector<std::uint8_t> antithetic;
  std::vector<double> cosserat_rotation;
};

// Appends one contact's kinematics to the snapshot's per-contact columns.
void append_kinematics(Snapshot& s, const ContactKinematics& k);

// Unwrapped positions x + image L, the reference for displacements.
std::vector<double> unwrapped_x(const Particles& p, double length);

// The contact moments are taken when the scene's law has them (contact_laws.hpp).
Snapshot take_snapshot(const ShearCell& cell, bool kinematics, int stage, double shear_strain,
                       const std::vector<double>& reference_x, const std::vector<double>& reference_y);

}  // namespace gouge::dem
