// The HDF5 layer: round trips, atomic writes, checkpoints.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <tuple>

#include "cli_helpers.hpp"
#include "dem/io/run_file.hpp"
#include "io/hdf5_file.hpp"
#include "dem/io/scene_prm.hpp"

namespace gouge::testing {
namespace {

TEST(Hdf5, DatasetsAndAttributesRoundTrip) {
  const auto dir = fresh_directory("hdf5_roundtrip");
  const std::vector<double> d{1.5, -2.25, 3e-300, 4};
  const std::vector<std::uint32_t> u{1, 2, 3, 4, 5, 6};
  {
    const auto f = io::create_file(dir / "a.h5");
    const auto g = f.create_group("a/b");
    g.write("d", d);
    g.write("pairs", u, 2);
    g.set_attribute("x", 0.125);
    g.set_attribute("n", std::int64_t{-7});
    g.set_attribute("s", std::string("critical state"));
    g.write_string("text", "line 1\nline 2");
    g.write_string("empty", "");
  }
  const auto f = io::open_file_read(dir / "a.h5");
  ASSERT_TRUE(f.exists("a/b/d"));
  EXPECT_FALSE(f.exists("a/c/d"));
  const auto g = f.open_group("a/b");
  EXPECT_EQ(g.read<double>("d"), d);
  EXPECT_EQ(g.read<std::uint32_t>("pairs"), u);
  EXPECT_EQ(g.attribute_double("x"), 0.125);
  EXPECT_EQ(g.attribute_int("n"), -7);
  EXPECT_EQ(g.attribute_string("s"), "critical state");
  EXPECT_EQ(g.read_string("text"), "line 1\nline 2");
  EXPECT_EQ(g.read_string("empty"), "");
  EXPECT_EQ(g.extents("d"), (std::vector<std::size_t>{4}));
  EXPECT_EQ(g.extents("pairs"), (std::vector<std::size_t>{3, 2}));
}

TEST(Hdf5, MissingObjectsGiveErrorsNamingThem) {
  const auto dir = fresh_directory("hdf5_missing");
  { io::create_file(dir / "a.h5").create_group("g"); }
  const auto f = io::open_file_read(dir / "a.h5");
  try {
    f.open_group("g").read<double>("nothing");
    FAIL();
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("nothing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(io::open_file_read(dir / "absent.h5"), std::runtime_error);
}

TEST(AtomicWrite, InterruptedWriteLeavesThePreviousFileValid) {
  const auto dir = fresh_directory("atomic");
  const auto target = dir / "checkpoint.h5";
  io::write_atomically(target, [](const std::filesystem::path& tmp) {
    io::create_file(tmp).set_attribute("generation", std::int64_t{1});
  });
  // The second write dies half way: a file was created and partly filled.
  EXPECT_THROW(io::write_atomically(target,
                                    [](const std::filesystem::path& tmp) {
                                      const auto f = io::create_file(tmp);
                                      f.set_attribute("generation", std::int64_t{2});
                                      f.create_group("cell").write("x", std::vector<double>(1000, 1.0));
                                      throw std::runtime_error("disk full");
                                    }),
               std::runtime_error);
  EXPECT_EQ(io::open_file_read(target).attribute_int("generation"), 1);
  EXPECT_FALSE(std::filesystem::exists(dir / "checkpoint.h5.partial"));
}

// The last check before the disk (docs/stability.md, "Never NaN or Inf"): a file that
// must be finite and holds a NaN or an Inf anywhere is not written, and names where.
TEST(AtomicWrite, ANonFiniteNumberInAFileThatMustBeFiniteKeepsThePreviousFile) {
  const auto dir = fresh_directory("finite");
  const auto target = dir / "run.h5";
  const auto write = [&](double dataset_value, double attribute_value, io::Finite finite) {
    io::write_hdf5_atomically(
        target, "test 1",
        [&](const io::Hdf5Object& file) {
          file.set_attribute("generation", std::int64_t{2});
          const io::Hdf5Object g = file.create_group("timeseries");
          g.create_group("deep").write("load_work", std::vector<double>{1, 2, dataset_value, 4});
          g.write("steps", std::vector<std::int64_t>{1, 2, 3});
          g.set_attribute("h0", attribute_value);
        },
        finite);
  };
  write(3, 1, io::Finite::required);
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  for (const auto& [value, attribute, where] :
       {std::tuple{nan, 1.0, std::string("dataset /timeseries/deep/load_work[2] = nan")},
        std::tuple{-inf, 1.0, std::string("dataset /timeseries/deep/load_work[2] = -inf")},
        std::tuple{3.0, inf, std::string("attribute /timeseries@h0 = inf")}}) {
    try {
      write(value, attribute, io::Finite::required);
      ADD_FAILURE() << "written: " << where;
    } catch (const io::NonFiniteOutputError& e) {
      EXPECT_NE(std::string(e.what()).find(where), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("the previous file is kept"), std::string::npos) << e.what();
    }
    const io::Hdf5Object kept = io::open_file_read(target);
    EXPECT_EQ(kept.open_group("timeseries").open_group("deep").read<double>("load_work")[2], 3.0);
    EXPECT_FALSE(std::filesystem::exists(dir / "run.h5.partial"));
  }
  // A format that marks an undefined value NaN (fields, calibration) writes it.
  write(nan, 1, io::Finite::not_required);
  EXPECT_TRUE(std::isnan(io::open_file_read(target).open_group("timeseries/deep").read<double>("load_work")[2]));
  EXPECT_EQ(io::first_non_finite(io::open_file_read(target)), "dataset /timeseries/deep/load_work[2] = nan");
}

TEST(Checkpoint, RoundTripRestoresEveryArray) {
  const auto dir = fresh_directory("checkpoint_roundtrip");
  const auto parsed = io::read_scene(write_scene(dir, ""), {io::parse_override("Cell/Number of disks=120"),
                                                            io::parse_override("Cell/Cell length=20")});
  dem::Protocol run(parsed.scene);
  run.advance(3000);
  const std::string id = io::new_run_id();
  io::write_checkpoint(dir / "c.h5", parsed.used_text, run, id);
  const io::Checkpoint c = io::read_checkpoint(dir / "c.h5");
  const auto& a = run.cell().state();
  EXPECT_EQ(c.parameters_text, parsed.used_text);
  EXPECT_EQ(c.run_id, id);
  EXPECT_EQ(id.size(), 32u);
  EXPECT_NE(io::new_run_id(), id);
  EXPECT_EQ(c.cell.particles.x, a.particles.x);
  EXPECT_EQ(c.cell.particles.vy, a.particles.vy);
  EXPECT_EQ(c.cell.particles.torque, a.particles.torque);
  EXPECT_EQ(c.cell.particles.image, a.particles.image);
  EXPECT_EQ(c.cell.particles.free_count, a.particles.free_count);
  EXPECT_EQ(c.cell.list.partner, a.list.partner);
  EXPECT_EQ(c.cell.list.history, a.list.history);
  EXPECT_EQ(c.cell.list.skin, a.list.skin);  // the adaptive skin's state
  EXPECT_EQ(c.cell.list.builds, a.list.builds);
  EXPECT_EQ(c.cell.list.pairs_within_half_skin, a.list.pairs_within_half_skin);
  EXPECT_EQ(c.cell.list.built_at_step, a.list.built_at_step);
  EXPECT_EQ(c.cell.list.displacement_rate, a.list.displacement_rate);
  EXPECT_GT(a.list.displacement_rate, 0);
  EXPECT_EQ(c.cell.walls.top_y, a.walls.top_y);
  EXPECT_EQ(c.cell.totals.frictional_dissipation, a.totals.frictional_dissipation);
  EXPECT_EQ(c.cell.totals.steps, a.totals.steps);
  EXPECT_EQ(c.protocol.next_sample_step, run.state().next_sample_step);
  ASSERT_EQ(c.series.size(), run.series().size());
  EXPECT_EQ(c.series.back().mu_eff, run.series().back().mu_eff);
}

TEST(Checkpoint, RejectsAFileThatIsNotACheckpoint) {
  const auto dir = fresh_directory("not_checkpoint");
  { io::create_file(dir / "x.h5"); }
  EXPECT_THROW(io::read_checkpoint(dir / "x.h5"), std::runtime_error);
  std::ofstream(dir / "y.h5") << "not hdf5";
  EXPECT_THROW(io::read_checkpoint(dir / "y.h5"), std::runtime_error);
}

}  // namespace
}  // namespace gouge::testing
