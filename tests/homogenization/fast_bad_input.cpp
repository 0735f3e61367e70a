// Bad input gives a clear error and exit code 2 (apps/command_line.hpp): a file without
// the needed snapshots, a kernel width too small for a meaningful field, an empty
// window, option values out of range. The library names its option fields; the
// command line names its flags.
#include <gtest/gtest.h>

#include "cg_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "homogenization/coarse_grain.hpp"

namespace gouge::testing {
namespace {

using homogenization::CoarseGrainOptions;

std::filesystem::path small_run(const std::filesystem::path& dir) {
  dem::Snapshot relaxed = random_packing(20, 10, 60, 3);
  relaxed.stage = 1;
  add_neighbour_contacts(relaxed, 20, 1.2, 1e-3, 0);
  dem::Snapshot sheared = relaxed;
  sheared.stage = 2;
  sheared.shear_strain = 0.1;
  const auto file = dir / "run.h5";
  write_minimal_run_file(file, {relaxed, sheared}, 20, "", 2);
  return file;
}

void expect_error(const std::vector<std::string>& args, int code, const std::vector<std::string>& words) {
  const CommandResult r = run_cg(args);
  EXPECT_EQ(r.code, code) << r.err;
  for (const auto& w : words) EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
}

TEST(CgBadInput, MissingFileOrNotARunFile) {
  const auto dir = fresh_directory("bad");
  expect_error({(dir / "nothing.h5").string()}, 2, {"no such file", "nothing.h5"});
  const auto other = dir / "other.h5";
  { io::create_file(other).create_group("something"); }
  expect_error({other.string()}, 2, {"not a Gouge DEM run file", "other.h5"});
}

TEST(CgBadInput, RunFileWithoutSnapshots) {
  const auto dir = fresh_directory("bad");
  const auto file = dir / "run.h5";
  write_minimal_run_file(file, {}, 20, "");
  expect_error({file.string()}, 2, {"has no snapshots", "Snapshots per unit strain"});
}

TEST(CgBadInput, DefaultWindowNeedsShearSnapshots) {
  const auto dir = fresh_directory("bad");
  dem::Snapshot relaxed = random_packing(20, 10, 60, 3);
  relaxed.stage = 1;
  const auto file = dir / "run.h5";
  write_minimal_run_file(file, {relaxed}, 20, "");
  expect_error({file.string(), "--output", (dir / "out").string()}, 2, {"no shear-stage snapshots", "--window"});
  // With an explicit window it works (and warns about the density it had to assume).
  const CommandResult ok = run_cg({file.string(), "--window", "0:0", "--output", (dir / "out").string()});
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_NE(ok.err.find("Material/Density"), std::string::npos) << ok.err;
}

TEST(CgBadInput, EmptyOrOutOfRangeWindow) {
  const auto dir = fresh_directory("bad");
  const auto file = small_run(dir);
  const std::string out = (dir / "out").string();
  expect_error({file.string(), "--window", "1:0", "--output", out}, 2, {"--window 1:0", "FIRST must not exceed LAST"});
  expect_error({file.string(), "--window", "0:5", "--output", out}, 2, {"--window 0:5", "outside", "0:1"});
  expect_error({file.string(), "--strain-window", "0.5:0.9", "--output", out}, 2,
               {"--strain-window 0.5:0.9", "no shear-stage snapshot", "0.1:0.1"});
  expect_error({file.string(), "--strain-window", "0.5:0.1"}, 2, {"--strain-window 0.5:0.1", "empty"});
}

TEST(CgBadInput, KernelWidthTooSmallForAMeaningfulField) {
  const auto dir = fresh_directory("bad");
  const auto file = small_run(dir);
  const std::string out = (dir / "out").string();
  // Half the grid spacing: 20/10 = 2, so w must be >= 1.
  expect_error({file.string(), "--width", "0.5", "--grid", "10x10", "--output", out}, 2,
               {"--width 0.5", "smaller than allows a meaningful field", "allowed width >= 1"});
  // Far below the particle size.
  expect_error({file.string(), "--width", "0.01", "--output", out}, 2,
               {"--width 0.01", "smaller than allows a meaningful field", "mean disk radius"});
  expect_error({file.string(), "--width", "-1"}, 2, {"--width -1", "> 0"});
  expect_error({file.string(), "--width", "50", "--output", out}, 2,
               {"--width 50", "too large", "half the cell length"});
}

TEST(CgBadInput, OptionValuesOutOfRangeNameTheOptionAndTheRange) {
  const auto dir = fresh_directory("bad");
  const auto file = small_run(dir);
  const std::string out = (dir / "out").string();
  expect_error({file.string(), "--kernel", "cubic"}, 2, {"--kernel 'cubic'", "gaussian, lucy, heaviside"});
  expect_error({file.string(), "--grid", "0x10"}, 2, {"--grid 0x10", "[1, 4096]"});
  expect_error({file.string(), "--grid", "100"}, 2, {"--grid '100'", "NXxNY"});
  expect_error({file.string(), "--profile-bins", "0"}, 2, {"--profile-bins 0", "[1, 100000]"});
  expect_error({file.string(), "--cutoff", "9", "--output", out}, 1 + 1, {"--cutoff 9", "[2, 6]"});
  expect_error({file.string(), "--y-range", "5:1"}, 2, {"--y-range 5:1", "LO must be below HI"});
  expect_error({file.string(), "--width", "abc"}, 2, {"--width 'abc'", "not a number"});
  expect_error({file.string(), "--bogus"}, 2, {"unknown option '--bogus'"});
  expect_error({}, 2, {"no run file given"});
}

TEST(CgBadInput, LibraryRefusesAnEmptyWindowAndIncompleteSnapshots) {
  CoarseGrainOptions o;
  EXPECT_THROW(homogenization::coarse_grain({}, {}, 20, 1, o), std::runtime_error);
  dem::Snapshot s = random_packing(20, 10, 30, 1);
  s.vx.pop_back();
  try {
    homogenization::coarse_grain({s}, {0}, 20, 1, o);
    FAIL() << "no error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("incomplete"), std::string::npos) << e.what();
  }
}

// The library names the option field, never a command-line flag (the command line
// maps fields to flags, as the tests above see).
TEST(CgBadInput, LibraryNamesTheOptionFieldNotAFlag) {
  const dem::Snapshot s = random_packing(20, 10, 30, 1);
  CoarseGrainOptions o;
  o.width = 0.01;
  try {
    homogenization::coarse_grain({s}, {0}, 20, 1, o);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.kind(), "option");
    EXPECT_EQ(e.name(), "width");
    EXPECT_EQ(e.value(), "0.01");
    EXPECT_NE(e.allowed().find("meaningful field"), std::string::npos) << e.what();
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
  o.width = 0;
  o.gaussian_cutoff = 9;
  try {
    homogenization::coarse_grain({s}, {0}, 20, 1, o);
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_EQ(e.name(), "gaussian_cutoff");
    EXPECT_EQ(std::string(e.what()).find("--"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gouge::testing
