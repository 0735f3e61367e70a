#pragma once
// The Verlet skin that makes a step cheapest, chosen again at every rebuild of the list
// (docs/performance.md, "Adaptive skin"). With skin δ the list holds N (P0 + s δ) pairs,
// s being the pairs per disk it gains per unit of skin near δ, and a rebuild is due
// every δ / (2 u) steps, u being the displacement per step of the fastest disk. A listed
// pair costs c_p per step whether it touches or not, a rebuild c_b per disk, so a step
// costs c_p N s δ + c_b N 2 u / δ plus what δ does not change; that is least at
//   δ* = sqrt(2 β u / s),  β = c_b / c_p.
// The skin changes no trajectory: the forces are those of the touching pairs, whatever
// else the list holds, and only the dissipation sums group their terms otherwise, to
// rounding (tests/dem/physics_adaptive_skin.cpp). So δ is a matter of speed alone.
#include <algorithm>
#include <cmath>
#include <cstdint>

namespace gouge::dem {

// β: a rebuild per disk against a listed pair per step, fitted to the cost of a step
// against the skin measured in the shear stage (docs/performance.md, "Adaptive skin").
// In isolation a build is ~180 ns per disk (gouge_bench_kernels, neighbor_build) and a
// listed pair ~6 ns per step, a ratio of 30; inside the run a build also evicts the
// step's working set and renews the ring of pair forces, and the fit gives about 50.
inline constexpr double rebuild_cost_in_pair_steps = 50;

// What the list being replaced measured.
struct SkinMeasurement {
  double skin;                  // δ of that list
  std::int64_t steps;           // steps it lasted: its fastest disk moved δ/2 in them
  double pairs_per_disk_slope;  // s: pairs per disk with gap in [δ/2, δ), per unit of skin
};

// The skin of the next list, within [minimum, maximum] and within a factor 2 of the last
// one (so that one odd interval cannot throw it far). `rate` is u smoothed over the
// rebuilds (a geometric mean with weight 0.3 for the newest; 0 when there is none yet),
// updated here.
inline double next_skin(const SkinMeasurement& m, double& rate, double minimum, double maximum) {
  const double u = 0.5 * m.skin / static_cast<double>(std::max<std::int64_t>(1, m.steps));
  rate = rate > 0 ? std::pow(rate, 0.7) * std::pow(u, 0.3) : u;
  const double best =
      m.pairs_per_disk_slope > 0 ? std::sqrt(2 * rebuild_cost_in_pair_steps * rate / m.pairs_per_disk_slope) : maximum;
  return std::clamp(std::clamp(best, 0.5 * m.skin, 2 * m.skin), minimum, maximum);
}

}  // namespace gouge::dem
