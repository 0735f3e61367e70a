// The Verlet list (dem/neighbor_list.cpp) against a brute-force O(N²) search with the
// minimum image: exact set equality after a build, containment of every touching pair
// at every step between builds, history carried over a rebuild, plate–plate pairs
// never listed. Pure combinatorics: no tolerance.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <random>
#include <set>
#include <stdexcept>
#include <string>
#include <utility>

#include "dem/neighbor_list.hpp"

namespace {

using namespace gouge::dem;
using Pair = std::pair<std::uint32_t, std::uint32_t>;

std::set<Pair> listed(const NeighborList& list) {
  std::set<Pair> s;
  for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) s.insert({i, list.partner[k]});
  return s;
}

std::map<Pair, double> histories(const NeighborList& list) {
  std::map<Pair, double> h;
  for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) h[{i, list.partner[k]}] = list.history[k];
  return h;
}

// Pairs with r < R_i + R_j + extra, plate–plate pairs left out.
std::set<Pair> brute_force(const Particles& p, const PeriodicCell& cell, double extra) {
  std::set<Pair> s;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.kind[i] != DiskKind::free && p.kind[j] != DiskKind::free) continue;
      const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double reach = p.radius[i] + p.radius[j] + extra;
      if (dx * dx + dy * dy < reach * reach) s.insert({i, j});
    }
  return s;
}

Particles random_disks(std::mt19937_64& rng, std::size_t n_free, std::size_t n_bottom, std::size_t n_top, double L,
                       double height) {
  std::uniform_real_distribution<double> ux(0, L), uy(0, height), ur(0.5, 1.5);
  Particles p;
  for (std::size_t i = 0; i < n_free; ++i) p.add(ux(rng), uy(rng), ur(rng), 1.0, DiskKind::free);
  for (std::size_t i = 0; i < n_bottom; ++i) p.add(ux(rng), 0.3 * uy(rng), ur(rng), 1.0, DiskKind::bottom_plate);
  for (std::size_t i = 0; i < n_top; ++i) p.add(ux(rng), height - 0.3 * uy(rng), ur(rng), 1.0, DiskKind::top_plate);
  p.free_count = n_free;
  p.bottom_count = n_bottom;
  return p;
}

// Every touching pair (brute force, minimum image, plate–plate left out) is in the list:
// a binary search in the pair's sorted CSR row. The first one missing fails.
testing::AssertionResult touching_pairs_listed(const NeighborList& list, const Particles& p, const PeriodicCell& cell) {
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.kind[i] != DiskKind::free && p.kind[j] != DiskKind::free) continue;
      const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double touch = p.radius[i] + p.radius[j];
      if (dx * dx + dy * dy >= touch * touch) continue;
      const auto first = list.partner.begin() + list.offsets[i], last = list.partner.begin() + list.offsets[i + 1];
      if (!std::binary_search(first, last, j))
        return testing::AssertionFailure() << "touching pair " << i << "-" << j << " missing from the list";
    }
  return testing::AssertionSuccess();
}

// Two free disks of radius 1 at (x0, 5) and (x1, 5).
Particles two_free_disks(double x0, double x1) {
  Particles p;
  p.add(x0, 5, 1, 1, DiskKind::free);
  p.add(x1, 5, 1, 1, DiskKind::free);
  p.free_count = 2;
  return p;
}

void expect_list_equals_brute_force(const NeighborList& list, const Particles& p, const PeriodicCell& cell) {
  const std::set<Pair> got = listed(list), want = brute_force(p, cell, list.skin);
  EXPECT_EQ(got, want);
  // CSR rows: partner > i and sorted.
  for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      EXPECT_GT(list.partner[k], i);
      if (k > list.offsets[i]) {
        EXPECT_LT(list.partner[k - 1], list.partner[k]);
      }
    }
}

TEST(NeighborList, BuildEqualsBruteForce) {
  for (const double L : {20.0, 7.0, 10.0}) {  // 7: only two cell columns; 10: three
    std::mt19937_64 rng(11);
    const PeriodicCell cell{L};
    Particles p = random_disks(rng, 120, 10, 10, L, 25);
    NeighborList list;
    list.skin = 0.3;
    list.build(p, cell);
    SCOPED_TRACE(L);
    expect_list_equals_brute_force(list, p, cell);
    EXPECT_FALSE(list.needs_rebuild(p, cell));
  }
}

TEST(NeighborList, RandomMovesAcrossTheSeamKeepTouchingPairsAndHistory) {
  std::mt19937_64 rng(3);
  const double L = 20;
  const PeriodicCell cell{L};
  Particles p = random_disks(rng, 150, 12, 12, L, 25);
  // Put a few disks right at the seam so that they cross it.
  for (std::size_t i = 0; i < 10; ++i) p.x[i] = i % 2 ? 0.01 * i : L - 0.01 * (i + 1);
  NeighborList list;
  list.skin = 0.2;
  list.build(p, cell);
  expect_list_equals_brute_force(list, p, cell);

  std::normal_distribution<double> step(0, 0.02);
  int rebuilds = 0, seam_crossings = 0;
  for (int s = 0; s < 400; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      const double dx = (i < 10 ? 2.5 : 1.0) * step(rng);
      p.x[i] += dx;
      p.y[i] += step(rng);
      if (p.x[i] >= L) {
        p.x[i] -= L;
        ++seam_crossings;
      } else if (p.x[i] < 0) {
        p.x[i] += L;
        ++seam_crossings;
      }
      ASSERT_GE(p.x[i], 0);
      ASSERT_LT(p.x[i], L);
    }
    if (list.needs_rebuild(p, cell)) {
      // Give every listed pair a distinct history, rebuild, and check what survives.
      for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
        for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k)
          list.history[k] = 1 + i * 1000.0 + list.partner[k];
      const std::map<Pair, double> before = histories(list);
      list.build(p, cell);
      ++rebuilds;
      expect_list_equals_brute_force(list, p, cell);
      for (const auto& [pair, h] : histories(list)) {
        const auto it = before.find(pair);
        EXPECT_EQ(h, it == before.end() ? 0.0 : it->second) << pair.first << "-" << pair.second;
      }
    }
    // Every touching pair (brute force, minimum image) is in the list.
    ASSERT_TRUE(touching_pairs_listed(list, p, cell)) << "step " << s;
  }
  EXPECT_GT(rebuilds, 10);
  EXPECT_GT(seam_crossings, 20);
}

// A skin per disk: disk i's own skin is δ + e_i, a pair is listed when its gap is below
// the mean of its disks' skins, and a rebuild is due when some disk moved beyond its own
// half skin. A few disks get large extra skins and move fast (up to 40 × as far per step
// as the rest, across the seam too); every touching pair stays listed, the build equals
// the brute force of the mean-skin rule, and the fast disks do not ask for every rebuild.
TEST(NeighborList, ExtraSkinsKeepTouchingPairsOfFastDisks) {
  std::mt19937_64 rng(5);
  const double L = 20;
  const PeriodicCell cell{L};
  Particles p = random_disks(rng, 150, 12, 12, L, 25);
  const std::size_t fast = 6;
  for (std::size_t i = 0; i < fast; ++i) p.x[i] = i % 2 ? 0.01 * i : L - 0.01 * (i + 1);
  NeighborList list;
  list.skin = 0.05;
  list.extra_skin.assign(p.size(), 0.0);
  for (std::size_t i = 0; i < fast; ++i) list.extra_skin[i] = 1.0 + 0.1 * static_cast<double>(i);
  list.build(p, cell);
  auto expect_mean_skin_rule = [&] {
    std::set<Pair> want;
    for (std::uint32_t i = 0; i < p.size(); ++i)
      for (std::uint32_t j = i + 1; j < p.size(); ++j) {
        if (p.kind[i] != DiskKind::free && p.kind[j] != DiskKind::free) continue;
        const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
        const double reach = p.radius[i] + p.radius[j] + list.skin + 0.5 * (list.extra_skin[i] + list.extra_skin[j]);
        if (dx * dx + dy * dy < reach * reach) want.insert({i, j});
      }
    EXPECT_EQ(listed(list), want);
  };
  expect_mean_skin_rule();
  EXPECT_EQ(list.largest_extra_skin, 1.5);

  std::normal_distribution<double> step(0, 0.004);
  int rebuilds = 0, fast_beyond_half_skin = 0;
  for (int s = 0; s < 400; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] += (i < fast ? 40.0 : 1.0) * step(rng);
      p.y[i] += (i < fast ? 40.0 : 1.0) * step(rng);
      p.x[i] = p.x[i] >= L ? p.x[i] - L : (p.x[i] < 0 ? p.x[i] + L : p.x[i]);
    }
    for (std::size_t i = 0; i < fast; ++i)
      fast_beyond_half_skin +=
          list.moved_too_far(cell.minimum_image(p.x[i] - list.x_at_build[i]), p.y[i] - list.y_at_build[i]);
    if (list.needs_rebuild(p, cell)) {
      list.build(p, cell);
      ++rebuilds;
      expect_mean_skin_rule();
    }
    ASSERT_TRUE(touching_pairs_listed(list, p, cell)) << "step " << s;
  }
  EXPECT_GT(rebuilds, 5);
  EXPECT_GT(fast_beyond_half_skin, 200) << "the fast disks should often be beyond δ/2 without a rebuild";
  // A disk beyond its own half skin asks for one.
  NeighborList one;
  one.skin = 0.4;
  Particles q = two_free_disks(5, 10);
  one.extra_skin = {0.6, 0.0};
  one.build(q, cell);
  q.x[0] = 5.45;  // 0.45 < (0.4 + 0.6) / 2
  EXPECT_FALSE(one.needs_rebuild(q, cell));
  q.x[0] = 5.55;
  EXPECT_TRUE(one.needs_rebuild(q, cell));
}

TEST(NeighborList, NeedsRebuildAtHalfTheSkin) {
  const PeriodicCell cell{20};
  Particles p = two_free_disks(0.05, 10);
  NeighborList list;
  list.skin = 0.4;
  list.build(p, cell);
  p.x[0] = 19.9;  // moved 0.15 < 0.2 across the seam: minimum image
  EXPECT_FALSE(list.needs_rebuild(p, cell));
  p.x[0] = 19.8;  // 0.25 > 0.2
  EXPECT_TRUE(list.needs_rebuild(p, cell));
  p.x[0] = 0.05;
  p.y[1] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(list.needs_rebuild(p, cell));
  EXPECT_THROW(list.build(p, cell), std::runtime_error);
}

// The build leaves the rows of plate disks empty because they come after the free ones;
// a state that breaks that order is refused, not listed wrongly.
TEST(NeighborList, RefusesPlateDisksBeforeFreeOnes) {
  const PeriodicCell cell{20};
  Particles p;
  p.add(5, 5, 1, 1, DiskKind::bottom_plate);
  p.add(6.5, 5, 1, 1, DiskKind::free);
  p.free_count = 1;
  NeighborList list;
  try {
    list.build(p, cell);
    FAIL() << "no error";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("disk 0 is out of order"), std::string::npos) << e.what();
  }
}

// A history of H values per pair (a contact law's Law::history_size; 3 here, more than
// any law has, so that a stride bug cannot hide): every value of a surviving pair is
// carried over by the rebuild, at its place, and a new pair starts at 0.
TEST(NeighborList, RebuildCarriesEveryValueOfAWideHistory) {
  std::mt19937_64 rng(11);
  const double L = 20;
  const PeriodicCell cell{L};
  Particles p = random_disks(rng, 150, 12, 12, L, 25);
  NeighborList list;
  list.skin = 0.2;
  list.history_size = 3;
  list.build(p, cell);
  ASSERT_EQ(list.history.size(), 3 * list.pair_count());
  std::normal_distribution<double> step(0, 0.05);
  int rebuilds = 0, kept = 0;
  for (int s = 0; s < 100; ++s) {
    for (std::size_t i = 0; i < p.size(); ++i) {
      p.x[i] = std::fmod(p.x[i] + step(rng) + L, L);
      p.y[i] += step(rng);
    }
    if (!list.needs_rebuild(p, cell)) continue;
    std::map<Pair, std::array<double, 3>> before;
    for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const double base = 1 + i * 1000.0 + list.partner[k];
        for (std::size_t c = 0; c < 3; ++c) list.history[3 * k + c] = base + 0.25 * static_cast<double>(c);
        before[{i, list.partner[k]}] = {base, base + 0.25, base + 0.5};
      }
    list.build(p, cell);
    ++rebuilds;
    ASSERT_EQ(list.history.size(), 3 * list.pair_count());
    for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
      for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
        const auto it = before.find({i, list.partner[k]});
        kept += it != before.end();
        for (std::size_t c = 0; c < 3; ++c)
          EXPECT_EQ(list.history[3 * k + c], it == before.end() ? 0.0 : it->second[c]) << i << "-" << list.partner[k];
      }
  }
  EXPECT_GT(rebuilds, 5);
  EXPECT_GT(kept, 1000);
}

}  // namespace
