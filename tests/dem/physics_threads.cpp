// Threads share a step in fixed chunks of disks and sum in a fixed order
// (docs/performance.md, "Threads"): a run must be the same bit for bit on 1, 2 and 3
// threads, through compression, relaxation, shear, list rebuilds and recorded samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <string>

#include "dem/protocol.hpp"
#include "same_state.hpp"
#include "test_scenes.hpp"

namespace gouge::dem {
namespace {

using test_scenes::expect_same_state;
using test_scenes::same_bits;

// The protocol of a small scene with `disks` disks in a cell of length L, run to its end.
Protocol run_to_end(int disks, double length, double compression_time, int threads) {
  SceneParameters scene = test_scenes::small_scene(0.01, true);
  scene.cell.disk_count = disks;
  scene.cell.length = length;
  scene.protocol.compression_time = compression_time;
  scene.protocol.relaxation_max_time = 100;
  Protocol run(scene);
  run.set_threads(threads);
  while (!run.finished()) run.advance(5000);
  return run;
}

// 1200 disks: 20 chunks of 64, so that two and three threads split the work and some
// gathers wait for another thread's rows.
Protocol run_on(int threads) { return run_to_end(1200, 60, 150, threads); }

TEST(Threads, RunIsBitIdenticalOnOneTwoAndThreeThreads) {
  const Protocol one = run_on(1);
  ASSERT_GT(one.cell().state().list.builds, 10u);
  ASSERT_GT(one.series().size(), 10u);
  for (int threads : {2, 3}) {
    const Protocol other = run_on(threads);
    expect_same_state(one.cell().state(), other.cell().state(), std::to_string(threads) + " threads");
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
  expect_same_state(a.state(), b.state(), "24 threads");
  EXPECT_TRUE(same_bits(a.statistics().elastic_energy, b.statistics().elastic_energy));
  ASSERT_EQ(a.contacts().size(), b.contacts().size());
  ASSERT_GT(a.contacts().size(), 100u);
  for (std::size_t k = 0; k < a.contacts().size(); ++k)
    EXPECT_TRUE(same_bits(a.contacts()[k].normal_force, b.contacts()[k].normal_force)) << k;
}

// The bottom plate is gathered and moved by the thread whose run starts at chunk 0, after
// waiting for its pairs in rows beyond that run. A wide, low cell puts the bottom
// layer in several chunks; on 8 threads the first run is one chunk, so the wait matters.
TEST(Threads, BottomPlateWithRowsBeyondTheFirstRunGivesTheSameSteps) {
  const Protocol run = run_to_end(640, 200, 1500, 1);  // a longer compression: the cell is 10 x wider
  const SceneParameters& scene = run.cell().scene();
  const CellState& state = run.cell().state();
  const Particles& p = state.particles;
  std::size_t last_row = 0;
  for (std::size_t k = 0; k < state.list.pair_count(); ++k)
    if (state.list.partner[k] >= p.bottom_begin() && state.list.partner[k] < p.top_begin())
      last_row = std::max<std::size_t>(last_row, state.list.first[k]);
  const std::size_t chunks = (p.size() + ShearCell::disk_chunk - 1) / ShearCell::disk_chunk;
  ASSERT_GE(last_row, ShearCell::disk_chunk) << "the bottom plate's rows lie in chunk 0 alone";
  ASSERT_LT(chunks, 2 * 8u) << "the first of 8 threads' runs holds more than one chunk";

  ShearCell a(scene, state), b(scene, state);
  for (ShearCell* c : {&a, &b}) c->set_drive_velocity(50 * scene.loading.shear_velocity);
  b.set_threads(8);
  for (int s = 0; s < 6; ++s) {
    a.advance(50, Recording::statistics);
    b.advance(50, Recording::statistics);
  }
  expect_same_state(a.state(), b.state(), "8 threads");
  EXPECT_TRUE(same_bits(a.state().totals.viscous_dissipation, b.state().totals.viscous_dissipation));
  EXPECT_TRUE(same_bits(a.state().totals.drive_work, b.state().totals.drive_work));
}

// ShearCell::advance fuses each step's closing kick with the next step's opening kick
// and drift: 300 steps at once, on 1 and on 2 threads, must equal 300 calls of step().
// With a body viscosity, so that the kicks' work sums count too.
TEST(Threads, AdvanceEqualsRepeatedSteps) {
  const Protocol one = run_on(1);
  const SceneParameters& scene = one.cell().scene();
  const double gamma = 1e-3;
  ShearCell stepped(scene, one.cell().state());
  stepped.set_drive_velocity(50 * scene.loading.shear_velocity);
  stepped.set_body_viscosity(gamma);
  const std::uint64_t builds = stepped.state().list.builds;
  for (int s = 0; s < 300; ++s) stepped.step();
  ASSERT_GT(stepped.state().list.builds, builds + 2);
  for (int threads : {1, 2}) {
    ShearCell advanced(scene, one.cell().state());
    advanced.set_drive_velocity(50 * scene.loading.shear_velocity);
    advanced.set_body_viscosity(gamma);
    advanced.set_threads(threads);
    advanced.advance(120);
    advanced.advance(180);
    expect_same_state(stepped.state(), advanced.state(), std::to_string(threads) + " threads");
  }
}

}  // namespace
}  // namespace gouge::dem
