#pragma once
// What the engine's passes (force_evaluation.cpp) and the dissipation budget
// (dissipation_budget.cpp) compute of a listed pair: its geometry and relative velocity,
// and the ContactPair its law sees. One definition, so that the budget reads each pair
// as the pair pass does.
#include <cmath>
#include <cstdint>

#include "contact_pair.hpp"
#include "particles.hpp"
#include "periodic_cell.hpp"

namespace gouge::dem {

// The geometry and relative velocity of a listed pair (conventions of contact_law.hpp).
// Computed for every pair, touching or not, so that the pair pass has no branch.
struct PairGeometry {
  bool touching;
  double nx, ny;  // unit normal from i to j; t = (-ny, nx)
  double overlap;
  double normal_velocity, tangential_velocity;
};

struct StateView {
  const double* x;
  const double* y;
  const double* vx;
  const double* vy;
  const double* spin;
  const double* radius;
  const double* mass;
};

template <bool Rotation>
inline PairGeometry pair_geometry(const StateView& s, const PeriodicCell& cell, std::uint32_t i, std::uint32_t j) {
  PairGeometry g;
  const double dx = cell.minimum_image(s.x[j] - s.x[i]);
  const double dy = s.y[j] - s.y[i];
  const double r2 = dx * dx + dy * dy;
  const double touch = s.radius[i] + s.radius[j];
  g.touching = r2 < touch * touch;
  const double r = std::sqrt(r2);  // > 0: two listed disks never share a centre
  const double inv_r = 1.0 / r;
  g.nx = dx * inv_r;
  g.ny = dy * inv_r;
  g.overlap = touch - r;
  const double dvx = s.vx[i] - s.vx[j], dvy = s.vy[i] - s.vy[j];
  g.normal_velocity = dvx * g.nx + dvy * g.ny;
  g.tangential_velocity = dvy * g.nx - dvx * g.ny;
  if constexpr (Rotation) g.tangential_velocity += s.spin[i] * s.radius[i] + s.spin[j] * s.radius[j];
  return g;
}

inline StateView view(const Particles& p) {
  return {p.x.data(), p.y.data(), p.vx.data(), p.vy.data(), p.spin.data(), p.radius.data(), p.mass.data()};
}

// What the law sees of pair (i, j): its geometry and the disks' radii, spins and masses.
// Fields a law does not read cost nothing: the loads are dropped.
inline ContactPair contact_pair(const PairGeometry& g, const StateView& s, double effective_mass, std::uint32_t i,
                                std::uint32_t j) {
  return {g.overlap,      g.normal_velocity, g.tangential_velocity,
          effective_mass, s.radius[i],       s.radius[j],
          s.spin[i],      s.spin[j],         s.mass[i],
          s.mass[j]};
}

}  // namespace gouge::dem
