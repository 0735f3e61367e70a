#pragma once
// Scenes and hand-built states shared by the engine tests.
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "dem/shear_cell.hpp"

namespace gouge::dem::test_scenes {

// Undamped contacts with the paper's stiffnesses and μ = 0.5; no body viscosity.
inline SceneParameters bare_scene(double length = 30) {
  SceneParameters s;
  s.cell.length = length;
  s.material.contact.normal_stiffness = 1.0;
  s.material.contact.tangential_stiffness = 0.1;
  s.material.contact.normal_damping = 0;
  s.material.contact.tangential_damping = 0;
  s.material.contact.friction = 0.5;
  s.material.contact.mean_radius = 1.0;
  s.material.body_viscosity = 0;
  s.material.rotation = true;
  s.integration.time_step = 0.05;
  s.integration.verlet_skin = 0.3;
  return s;
}

// Free disks {x, y, R} only; the walls are far away and inert.
inline CellState free_state(const std::vector<std::array<double, 3>>& disks, double density) {
  CellState st;
  for (const auto& d : disks) st.particles.add(d[0], d[1], d[2], density, DiskKind::free);
  st.particles.free_count = disks.size();
  st.particles.bottom_count = 0;
  st.walls.bottom_y = -100;
  st.walls.top_y = 100;
  st.walls.top_mass = 1;
  st.walls.load = 0;
  st.body_viscosity = 0;
  return st;
}

// History Δx_t of pair (i, j), i < j, or NaN when the pair is not listed.
inline double history(const NeighborList& list, std::uint32_t i, std::uint32_t j) {
  for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
    if (list.partner[k] == j) return list.history[k * list.history_size];
  return std::nan("");
}

// A small shear cell (200 disks, L = 30) prepared fast and sheared at v0 = 1e-3.
inline SceneParameters small_scene(double shear_strain, bool rotation, bool kinematics = true) {
  SceneParameters s;
  s.cell.disk_count = 200;
  s.cell.length = 30;
  s.loading.shear_velocity = 1e-3;
  s.protocol.preparation_viscosity = 1e-2;
  s.protocol.compression_time = 500;
  s.protocol.relaxation_max_time = 3000;
  s.protocol.shear_strain = shear_strain;
  s.material.rotation = rotation;
  s.output.contact_kinematics = kinematics;
  return s;
}

}  // namespace gouge::dem::test_scenes
