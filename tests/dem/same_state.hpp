#pragma once
// Bitwise comparison of two runs' states, shared by the engine tests that claim a run
// does not depend on how it is computed (threads, the skin of the list).
#include <gtest/gtest.h>

#include <cstring>
#include <string>
#include <tuple>
#include <vector>

#include "dem/shear_cell.hpp"

namespace gouge::dem::test_scenes {

// Bitwise equality of two arrays (NaN-safe, -0 != +0).
template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

inline bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

// The pairs (i, j) of a list with a tangential history, with that history: what a
// list must carry whatever its skin.
inline std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> histories(const NeighborList& list) {
  std::vector<std::tuple<std::uint32_t, std::uint32_t, double>> h;
  for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
      if (list.history[k] != 0) h.emplace_back(i, list.partner[k], list.history[k]);
  return h;
}

// Every array and total of two cell states, bit for bit. With `same_list` the lists
// and the dissipation totals must be the same too; else only the history of each pair
// that has one, and the dissipation is left to the caller (its sums over the listed
// pairs group the same terms differently when other pairs are listed).
inline void expect_same_state(const CellState& a, const CellState& b, const std::string& label, bool same_list = true) {
  EXPECT_EQ(a.totals.steps, b.totals.steps) << label;
  for (auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::spin, &Particles::fx,
                      &Particles::fy, &Particles::torque})
    EXPECT_TRUE(same_bits(a.particles.*member, b.particles.*member)) << label;
  EXPECT_TRUE(same_bits(a.particles.image, b.particles.image)) << label;
  if (same_list) {
    EXPECT_TRUE(same_bits(a.list.history, b.list.history)) << label;
    EXPECT_TRUE(same_bits(a.list.skin, b.list.skin)) << label;
    EXPECT_EQ(a.list.builds, b.list.builds) << label;
  } else {
    EXPECT_TRUE(histories(a.list) == histories(b.list)) << label;
  }
  for (auto total : {&Totals::drive_work, &Totals::shear_strain})
    EXPECT_TRUE(same_bits(a.totals.*total, b.totals.*total)) << label;
  if (same_list) {
    for (auto total : {&Totals::frictional_dissipation, &Totals::viscous_dissipation})
      EXPECT_TRUE(same_bits(a.totals.*total, b.totals.*total)) << label;
  }
  EXPECT_TRUE(same_bits(a.walls.top_y, b.walls.top_y)) << label;
  EXPECT_TRUE(same_bits(a.walls.top_velocity, b.walls.top_velocity)) << label;
  EXPECT_TRUE(same_bits(a.plate_sums.tangential, b.plate_sums.tangential)) << label;
}

}  // namespace gouge::dem::test_scenes
