#pragma once
// Particle state in structure-of-arrays form. Free disks come first, then the disks
// attached to the bottom plate, then those attached to the top plate; the engine's
// loops run over these index ranges instead of testing a flag per disk.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "disk.hpp"

namespace gouge::dem {

enum class DiskKind : std::uint8_t { free = 0, bottom_plate = 1, top_plate = 2 };

struct Particles {
  std::vector<double> x, y;          // centre, x wrapped into [0, L)
  std::vector<double> vx, vy, spin;  // velocity and angular velocity ω (counter-clockwise > 0)
  std::vector<double> fx, fy, torque;
  std::vector<double> radius, mass, inertia;
  std::vector<double> rest_offset;  // plate disks: rest distance of the centre from the wall
  std::vector<std::int32_t> image;  // number of times x wrapped across the seam (+1 to the right)
  std::vector<DiskKind> kind;

  std::size_t free_count = 0;    // [0, free_count) free disks
  std::size_t bottom_count = 0;  // then the bottom plate's disks, then the top plate's

  std::size_t size() const { return x.size(); }
  std::size_t bottom_begin() const { return free_count; }
  std::size_t top_begin() const { return free_count + bottom_count; }

  void add(double x0, double y0, double r, double density, DiskKind k) {
    x.push_back(x0);
    y.push_back(y0);
    vx.push_back(0);
    vy.push_back(0);
    spin.push_back(0);
    fx.push_back(0);
    fy.push_back(0);
    torque.push_back(0);
    radius.push_back(r);
    const double m = disk_mass(density, r);
    mass.push_back(m);
    inertia.push_back(disk_inertia(m, r));
    rest_offset.push_back(r);
    image.push_back(0);
    kind.push_back(k);
  }
};

}  // namespace gouge::dem
