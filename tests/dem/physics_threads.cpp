// Threads share a step in fixed chunks of disks and sum in a fixed order
// (docs/performance.md, "Threads"): a run must be the same bit for bit on 1, 2 and 3
// threads, through compression, relaxation, shear, list rebuilds and recorded samples.
#include <gtest/gtest.h>

#include <cstring>

#include "dem/protocol.hpp"
#include "test_scenes.hpp"

namespace gouge::dem {
namespace {

// Bitwise equality of two arrays of doubles (NaN-safe, -0 != +0).
template <typename T>
bool same_bits(const std::vector<T>& a, const std::vector<T>& b) {
  return a.size() == b.size() && (a.empty() || std::memcmp(a.data(), b.data(), a.size() * sizeof(T)) == 0);
}

bool same_bits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Protocol run_on(int threads) {
  // 1200 disks: 20 chunks of 64, so that two and three threads split the work and some
  // gathers wait for another thread's rows.
  SceneParameters scene = test_scenes::small_scene(0.01, true);
  scene.cell.disk_count = 1200;
  scene.cell.length = 60;
  scene.protocol.compression_time = 150;
  scene.protocol.relaxation_max_time = 100;
  Protocol run(scene);
  run.set_threads(threads);
  while (!run.finished()) run.advance(5000);
  return run;
}

TEST(Threads, RunIsBitIdenticalOnOneTwoAndThreeThreads) {
  const Protocol one = run_on(1);
  ASSERT_GT(one.cell().state().list.builds, 10u);
  ASSERT_GT(one.series().size(), 10u);
  for (int threads : {2, 3}) {
    const Protocol other = run_on(threads);
    const CellState& a = one.cell().state();
    const CellState& b = other.cell().state();
    EXPECT_EQ(a.totals.steps, b.totals.steps) << threads;
    for (auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::spin, &Particles::fx,
                        &Particles::fy, &Particles::torque})
      EXPECT_TRUE(same_bits(a.particles.*member, b.particles.*member)) << threads << " threads";
    EXPECT_TRUE(same_bits(a.particles.image, b.particles.image)) << threads;
    EXPECT_TRUE(same_bits(a.list.tangential_displacement, b.list.tangential_displacement)) << threads;
    EXPECT_TRUE(same_bits(a.totals.frictional_dissipation, b.totals.frictional_dissipation)) << threads;
    EXPECT_TRUE(same_bits(a.totals.viscous_dissipation, b.totals.viscous_dissipation)) << threads;
    EXPECT_TRUE(same_bits(a.totals.drive_work, b.totals.drive_work)) << threads;
    EXPECT_TRUE(same_bits(a.walls.top_y, b.walls.top_y)) << threads;
    ASSERT_EQ(one.series().size(), other.series().size());
    for (const SeriesField& f : series_fields)
      EXPECT_TRUE(same_bits(column(one.series(), f.member), column(other.series(), f.member)))
          << f.name << ", " << threads << " threads";
  }
}

// More threads than chunks of disks and than cores: some threads have no chunk, the
// plates' chunks are shared out beyond the last thread's run, and waiting threads yield.
// From the sheared state of a one-thread run, 300 more steps with rebuilds and recorded
// contacts on 1 and on 24 threads.
TEST(Threads, MoreThreadsThanChunksGiveTheSameSteps) {
  const Protocol one = run_on(1);
  const SceneParameters& scene = one.cell().scene();
  ShearCell a(scene, one.cell().state()), b(scene, one.cell().state());
  a.set_drive_velocity(50 * scene.loading.shear_velocity);  // fast enough to rebuild the list
  b.set_drive_velocity(50 * scene.loading.shear_velocity);
  b.set_threads(24);
  const std::uint64_t builds = a.state().list.builds;
  for (int s = 0; s < 300; ++s) {
    const Recording r = s % 50 == 49 ? Recording::contacts : Recording::none;
    a.step(r);
    b.step(r);
  }
  ASSERT_GT(a.state().list.builds, builds + 2);
  const CellState& x = a.state();
  const CellState& y = b.state();
  for (auto member : {&Particles::x, &Particles::y, &Particles::vx, &Particles::vy, &Particles::spin, &Particles::fx,
                      &Particles::fy, &Particles::torque})
    EXPECT_TRUE(same_bits(x.particles.*member, y.particles.*member));
  EXPECT_TRUE(same_bits(x.list.tangential_displacement, y.list.tangential_displacement));
  EXPECT_TRUE(same_bits(x.totals.frictional_dissipation, y.totals.frictional_dissipation));
  EXPECT_TRUE(same_bits(x.totals.viscous_dissipation, y.totals.viscous_dissipation));
  EXPECT_TRUE(same_bits(x.walls.top_y, y.walls.top_y));
  EXPECT_TRUE(same_bits(a.statistics().elastic_energy, b.statistics().elastic_energy));
  ASSERT_EQ(a.contacts().size(), b.contacts().size());
  ASSERT_GT(a.contacts().size(), 100u);
  for (std::size_t k = 0; k < a.contacts().size(); ++k)
    EXPECT_TRUE(same_bits(a.contacts()[k].normal_force, b.contacts()[k].normal_force)) << k;
}

}  // namespace
}  // namespace gouge::dem
