// The adaptive skin (dem/adaptive_skin.hpp) in the engine: a run with it is the same
// bit for bit as runs with fixed skins, since no trajectory depends on δ (the
// dissipation sums agree to rounding); no touching pair is ever missing from the list
// while δ changes; and δ follows how fast the disks move.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <random>
#include <vector>
#include <set>
#include <string>
#include <utility>

#include "dem/protocol.hpp"
#include "same_state.hpp"
#include "test_scenes.hpp"

namespace gouge::dem {
namespace {

using test_scenes::expect_same_state;
using test_scenes::same_bits;

SceneParameters scene_with(bool adaptive, double skin) {
  SceneParameters scene = test_scenes::small_scene(0.01, true);
  scene.loading.shear_velocity = 5e-3;  // rebuilds every few hundred steps in the shear
  scene.protocol.compression_time = 300;
  scene.protocol.relaxation_max_time = 300;
  scene.integration.adaptive_skin = adaptive;
  scene.integration.verlet_skin = skin;
  return scene;
}

// The state at the start of the shear (a step into it), after the full preparation of
// the small scene, so that the rattlers have settled.
CellState prepared_state() {
  SceneParameters scene = test_scenes::small_scene(1e9, true);
  Protocol run(scene);
  while (run.stage() != Stage::shear) run.advance(1);
  return run.cell().state();
}

Protocol run_with(bool adaptive, double skin) {
  Protocol run(scene_with(adaptive, skin));
  while (!run.finished()) run.advance(5000);
  return run;
}

// Compression, relaxation and shear with the adaptive skin and with two fixed skins, one
// below and one above those it picks. The frictional and viscous dissipation are sums
// over the listed pairs in vector lanes, so other listed pairs group their terms
// otherwise: they agree to rounding (3.7e-16 relative at skin 0.02), as do the power
// and heat columns derived from them; everything else is the same bit for bit.
TEST(AdaptiveSkin, RunIsBitIdenticalToRunsWithFixedSkins) {
  const Protocol adaptive = run_with(true, 0.1);
  const NeighborList& list = adaptive.cell().state().list;
  ASSERT_GT(list.builds, 20u);
  EXPECT_GT(std::abs(list.skin - 0.1), 0.01) << "the skin did not adapt";
  for (const double skin : {0.02, 0.4}) {
    const Protocol fixed = run_with(false, skin);
    ASSERT_NE(fixed.cell().state().list.builds, list.builds);
    const std::string label = "fixed skin " + std::to_string(skin);
    const CellState &a = adaptive.cell().state(), &b = fixed.cell().state();
    expect_same_state(a, b, label, false);
    for (auto total : {&Totals::frictional_dissipation, &Totals::viscous_dissipation})
      EXPECT_NEAR(a.totals.*total, b.totals.*total, 1e-13 * std::abs(a.totals.*total)) << label;
    ASSERT_EQ(adaptive.series().size(), fixed.series().size());
    for (const SeriesField& f : series_fields) {
      const std::vector<double> ca = column(adaptive.series(), f.member), cb = column(fixed.series(), f.member);
      if (std::string(f.name) != "power" && std::string(f.name) != "heat") {
        EXPECT_TRUE(same_bits(ca, cb)) << f.name << ", " << label;
        continue;
      }
      double scale = 0, worst = 0;
      for (std::size_t r = 0; r < ca.size(); ++r) {
        scale = std::max(scale, std::abs(ca[r]));
        worst = std::max(worst, std::abs(ca[r] - cb[r]));
      }
      EXPECT_LE(worst, 1e-12 * scale) << f.name << ", " << label;
    }
  }
}

// The touching pairs (brute force over all pairs but plate–plate) that the list lacks;
// adds the touching pairs seen to `checked`.
std::vector<std::pair<std::uint32_t, std::uint32_t>> unlisted_contacts(const ShearCell& cell, long& checked) {
  const Particles& p = cell.state().particles;
  const NeighborList& list = cell.state().list;
  std::set<std::pair<std::uint32_t, std::uint32_t>> listed;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) listed.emplace(i, list.partner[k]);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> missing;
  for (std::uint32_t i = 0; i < p.size(); ++i)
    for (std::uint32_t j = i + 1; j < p.size(); ++j) {
      if (p.kind[i] != DiskKind::free && p.kind[j] != DiskKind::free) continue;
      const double dx = cell.cell().minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double contact = p.radius[i] + p.radius[j];
      if (dx * dx + dy * dy >= contact * contact) continue;
      ++checked;
      if (!listed.count({i, j})) missing.emplace_back(i, j);
    }
  return missing;
}

// Every pair that touches after a step is in the list, through a fast shear that makes
// the skin grow and a slow one that makes it shrink.
TEST(AdaptiveSkin, ListHoldsEveryTouchingPairWhileTheSkinChanges) {
  ShearCell cell(scene_with(true, 0.1), prepared_state());
  std::set<double> skins;
  long checked = 0;
  for (const double v : {0.05, 1e-4})
    for (int s = 0; s < 2500; ++s) {
      if (s == 0) cell.set_drive_velocity(v);
      cell.step();
      skins.insert(cell.state().list.skin);
      const auto missing = unlisted_contacts(cell, checked);
      ASSERT_TRUE(missing.empty()) << "pair " << missing[0].first << ", " << missing[0].second << " touches at step "
                                   << s << " but is not listed (skin " << cell.state().list.skin << ")";
    }
  EXPECT_GT(checked, 100000);
  EXPECT_GE(skins.size(), 6u) << "the skin should have changed several times";
}

// The same in a gas: disks on a jittered lattice with random velocities, whose pairs
// close head-on at up to twice a disk's speed, while the skin grows from 0.02.
TEST(AdaptiveSkin, ListHoldsEveryTouchingPairInAGas) {
  SceneParameters scene = test_scenes::bare_scene(30);
  scene.integration.verlet_skin = 0.02;
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), radius(0.8, 1.0), speed(-0.04, 0.04);
  std::vector<std::array<double, 3>> disks;
  for (int row = 0; row < 12; ++row)
    for (int col = 0; col < 13; ++col)
      disks.push_back({col * 2.3 + 1 + jitter(rng), row * 2.3 + jitter(rng), radius(rng)});
  CellState state = test_scenes::free_state(disks, 1.0);
  for (std::size_t i = 0; i < disks.size(); ++i) {
    state.particles.vx[i] = speed(rng);
    state.particles.vy[i] = speed(rng);
  }
  ShearCell cell(scene, std::move(state));
  long checked = 0;
  for (int s = 0; s < 3000; ++s) {
    cell.step();
    const auto missing = unlisted_contacts(cell, checked);
    ASSERT_TRUE(missing.empty()) << "pair " << missing[0].first << ", " << missing[0].second << " touches at step " << s
                                 << " but is not listed (skin " << cell.state().list.skin << ")";
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(cell.state().list.skin, 0.08) << "the skin should have grown";
  EXPECT_GT(cell.state().list.builds, 20u);
}

// A skin per disk: a slow gas with one disk 20 × as fast in an empty lane (a rattler
// that never meets another disk). With one skin for all, that disk sets δ; with a skin
// of its own it takes a large skin, the others a small one, and the list lasts longer
// with fewer pairs. The two runs are the same bit for bit. (The list is checked against
// the touching pairs at every step, but this gas has hardly a contact: the list tests
// above, which run with a skin per disk too, check it in dense packings.)
TEST(AdaptiveSkin, ASkinPerDiskOutlastsOneFastDisk) {
  SceneParameters scene = test_scenes::bare_scene(30);
  scene.integration.verlet_skin = 0.1;
  std::mt19937_64 rng(9);
  std::uniform_real_distribution<double> jitter(-0.1, 0.1), radius(0.8, 1.0), speed(-1e-4, 1e-4);
  std::vector<std::array<double, 3>> disks;
  for (int row = 0; row < 12; ++row)
    for (int col = 0; col < 13; ++col)
      if (row != 6) disks.push_back({col * 2.3 + 1 + jitter(rng), row * 2.3 + jitter(rng), radius(rng)});
  disks.push_back({1.0, 6 * 2.3, 0.8});  // 1.1 clear of the rows beside it
  CellState state = test_scenes::free_state(disks, 1.0);
  const std::size_t fast = disks.size() - 1;
  for (std::size_t i = 0; i < fast; ++i) {
    state.particles.vx[i] = speed(rng);
    state.particles.vy[i] = speed(rng);
  }
  state.particles.vx[fast] = 2e-3;
  ShearCell own(scene, state);
  scene.integration.skin_per_disk = false;
  ShearCell one(scene, state);
  long checked = 0;
  std::size_t pairs_own = 0, pairs_one = 0;
  for (int s = 0; s < 12000; ++s) {
    own.step();
    one.step();
    pairs_own += own.state().list.pair_count();
    pairs_one += one.state().list.pair_count();
    const auto missing = unlisted_contacts(own, checked);
    ASSERT_TRUE(missing.empty()) << "pair " << missing[0].first << ", " << missing[0].second << " touches at step " << s
                                 << " but is not listed";
  }
  expect_same_state(own.state(), one.state(), "skin per disk against one skin", false);
  const auto& a = own.state().list;
  const auto& b = one.state().list;
  EXPECT_GT(a.extra_skin[fast], 0.2) << "the fast disk should have a skin of its own";
  // 6 against 11 when written; the skin starts at 0.1 and halves at most per rebuild.
  EXPECT_LT(3 * a.builds, 2 * b.builds) << "builds with a skin per disk " << a.builds << ", with one skin " << b.builds;
  EXPECT_LT(pairs_own, pairs_one) << "listed pairs summed over the steps";
}

// The skin follows the disks' speed: from the same state and the same first skin 0.1, a
// fast shear makes it grow and a shear 1000 times slower makes it shrink (δ* grows like
// the square root of the speed of the fastest disk, which the slow shear leaves to the
// rattlers).
TEST(AdaptiveSkin, FollowsTheShearRate) {
  const CellState prepared = prepared_state();
  ShearCell fast(scene_with(true, 0.1), prepared), slow(scene_with(true, 0.1), prepared);
  fast.set_drive_velocity(5e-2);
  slow.set_drive_velocity(5e-5);
  fast.advance(20000);
  slow.advance(60000);
  EXPECT_GT(fast.state().list.skin, 0.25) << "fast shear";
  EXPECT_LT(slow.state().list.skin, 0.06) << "slow shear";
  EXPECT_GT(slow.state().list.builds, prepared.list.builds + 50) << "too few rebuilds to adapt";
}

}  // namespace
}  // namespace gouge::dem
