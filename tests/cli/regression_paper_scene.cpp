// examples/shear_cell_paper.prm at reduced size: the paper's values (v0 = 1e-6, the
// paper's body viscosity in the preparation too) on a 150-disk cell, sheared to a strain
// of 2e-4. Checks that the scene parses, runs through every stage and writes finite data.
#include <gtest/gtest.h>

#include <cmath>

#include "cli_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "dem/io/run_file.hpp"

namespace gouge::testing {
namespace {

TEST(PaperScene, RunsAtReducedSize) {
  const auto dir = fresh_directory("paper_scene");
  const auto scene = source_dir() / "examples" / "shear_cell_paper.prm";
  const auto r = run_dem({scene.string(), "--output", (dir / "out").string(), "--set", "Cell/Number of disks=150",
                          "--set", "Cell/Cell length=24", "--set", "Protocol/Compression time=1000", "--set",
                          "Protocol/Relaxation maximum time=2000", "--set", "Protocol/Shear strain=2e-4", "--set",
                          "Output/Progress interval=0"});
  ASSERT_EQ(r.code, 0) << r.err;
  const auto summary = io::open_file_read(dir / "out" / "run.h5").open_group("summary");
  EXPECT_EQ(summary.attribute_string("status"), "finished");
  const auto series = io::read_time_series(dir / "out" / "run.h5");
  ASSERT_GT(series.size(), 20u);
  for (const auto& s : series)
    for (const auto& f : dem::series_fields) ASSERT_TRUE(std::isfinite(s.*(f.member))) << f.name;
  EXPECT_GE(series.back().shear_strain, 2e-4);
  EXPECT_EQ(series.back().stage, 2);
  // At v0 = 1e-6 the plates move 1e-6 per unit time: the offset after the shear stage
  // is 2 v0 times its duration.
  std::size_t first = 0;
  while (series[first].stage < 2) ++first;
  const double duration = series.back().time - series[first].time;
  EXPECT_NEAR(series.back().plate_offset_x, 2e-6 * duration, 1e-9 * duration);
}

}  // namespace
}  // namespace gouge::testing
