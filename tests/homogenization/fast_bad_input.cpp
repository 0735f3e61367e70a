// Bad input gives a clear error and exit code 2 (apps/command_line.hpp): a file without
// the needed snapshots, a kernel width too small for a meaningful field, an empty
// window, option values out of range, hostile flag values (0, negatives, 1e308, 1e-320,
// nan, inf, empty, garbage), a grid beyond the machine's memory. The library names its
// option fields; the command line names its flags. A run.h5 or fields.h5 that does not
// hold together (docs/stability.md, "Files and processes"; DESIGN.md, "A reader trusts
// nothing") is refused by name: a small valid file, one thing altered through the
// project's HDF5 layer, read by gouge cg, io::read_snapshots (gouge dem --resume) and
// read_fields_file (gouge compare, gouge calibrate).
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <limits>

#include "cg_helpers.hpp"
#include "dem/io/run_file.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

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
  expect_error({file.string(), "--bootstrap", "1"}, 2, {"--bootstrap 1", "0 (no errors) or an integer in [2, 100000]"});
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

// The cases (issue 27, item 6) and what an attacker would try next, for every
// flag: exit 2 naming the flag, the value as typed and what is allowed, in readable
// numbers (never a NaN of the computation, never another flag); or a normal exit 0.
TEST(CgBadInput, HostileFlagValuesExitTwoNamingTheFlagTheValueAndTheRange) {
  const auto dir = fresh_directory("hostile");
  const auto file = small_run(dir);
  const std::string out = (dir / "out").string();
  struct Case {
    std::vector<std::string> args;
    std::vector<std::string> words;
  };
  const std::vector<Case> cases = {
      // double -> int overflow of the default bins (UB) blamed --profile-bins -2147483648
      {{"--y-range", "-1e308:1e308"}, {"--y-range -1e308:1e308", "HI - LO", "allowed"}},
      {{"--y-range", "-1e308:0"}, {"--y-range -1e308:0", "HI - LO <= 8192 w"}},
      {{"--y-range", "0:1e6"}, {"--y-range 0:1e6", "HI - LO <= 8192 w"}},
      {{"--y-range", "0:1e6", "--grid", "10x10"}, {"--y-range 0:1e6", "HI - LO <= 200000 w"}},
      {{"--y-range", "nan:1"}, {"--y-range LO nan", "finite"}},
      {{"--y-range", "0:inf"}, {"--y-range HI inf", "finite"}},
      {{"--y-range", "1e-320:1"}, {"--y-range LO 1e-320", "finite"}},
      {{"--y-range", ":"}, {"--y-range LO ''", "finite"}},
      {{"--y-range", "1:1"}, {"--y-range 1:1", "LO must be below HI"}},
      {{"--y-range", "garbage"}, {"--y-range 'garbage'", "LO:HI"}},
      // "allowed width < -nan"
      {{"--width", "1e308"}, {"--width 1e308", "too large", "allowed width < 3.3"}},
      {{"--width", "1e-320"}, {"--width 1e-320", "allowed a number > 0"}},
      {{"--width", "1e-300"}, {"--width 1e-300", "smaller than allows a meaningful field"}},
      {{"--width", "0"}, {"--width 0", "allowed a number > 0"}},
      {{"--width", "-1e308"}, {"--width -1e308", "allowed a number > 0"}},
      {{"--width", "nan"}, {"--width nan", "allowed a number > 0"}},
      {{"--width", "inf"}, {"--width inf", "allowed a number > 0"}},
      {{"--width", ""}, {"--width ''", "not a number", "allowed a number > 0"}},
      {{"--cutoff", "nan"}, {"--cutoff nan", "[2, 6]"}},
      {{"--cutoff", "1e308"}, {"--cutoff 1e308", "[2, 6]"}},
      {{"--cutoff", "-3"}, {"--cutoff -3", "[2, 6]"}},
      // inside its documented range [0, 100000], yet exit 1
      {{"--bootstrap", "1"}, {"--bootstrap 1", "[2, 100000]"}},
      {{"--bootstrap", "-1"}, {"--bootstrap -1", "[2, 100000]"}},
      {{"--bootstrap", "100001"}, {"--bootstrap 100001", "[2, 100000]"}},
      {{"--bootstrap", "1e308"}, {"--bootstrap '1e308'", "not an integer", "[2, 100000]"}},
      {{"--bootstrap", ""}, {"--bootstrap ''", "[2, 100000]"}},
      {{"--grid", "0x10"}, {"--grid 0x10", "[1, 4096]"}},
      {{"--grid", "-1x-1"}, {"--grid -1x-1", "[1, 4096]"}},
      {{"--grid", "4097x1"}, {"--grid 4097x1", "[1, 4096]"}},
      {{"--grid", "1e308x5"}, {"--grid '1e308x5'", "[1, 4096]"}},
      {{"--grid", "99999999999999999999x5"}, {"--grid '99999999999999999999x5'", "[1, 4096]"}},
      {{"--grid", "x"}, {"--grid 'x'", "[1, 4096]"}},
      {{"--grid", ""}, {"--grid ''", "NXxNY"}},
      // a grid given with the default width is the grid's fault, not --width's
      {{"--grid", "1x1"}, {"--grid 1x1", "too coarse", "allowed NX >= "}},
      {{"--profile-bins", "0"}, {"--profile-bins 0", "[1, 100000]"}},
      {{"--profile-bins", "100001"}, {"--profile-bins 100001", "[1, 100000]"}},
      {{"--profile-bins", "1e3"}, {"--profile-bins '1e3'", "not an integer", "[1, 100000]"}},
      {{"--profile-bins", "1"}, {"--profile-bins 1", "too few", "allowed >= "}},
      {{"--window", "-1:"}, {"--window FIRST -1", "snapshot indices >= 0"}},
      {{"--window", "5:"}, {"--window 5:", "outside the run's snapshots 0:1"}},
      {{"--window", "0:99999999999999999999"}, {"--window LAST 99999999999999999999", "snapshot indices >= 0"}},
      {{"--window", "nan:"}, {"--window FIRST 'nan'", "not an integer"}},
      {{"--window", ""}, {"--window ''", "FIRST:LAST"}},
      {{"--strain-window", "nan:1"}, {"--strain-window A nan", "finite shear strains"}},
      {{"--strain-window", "0:1e999"}, {"--strain-window B 1e999", "finite shear strains"}},
      {{"--strain-window", "5:6"}, {"--strain-window 5:6", "no shear-stage snapshot"}},
      {{"--kernel", ""}, {"--kernel ''", "gaussian, lucy, heaviside"}},
      {{"--kernel", "GAUSSIAN"}, {"--kernel 'GAUSSIAN'", "gaussian, lucy, heaviside"}},
      {{"--fields", ""}, {"--fields ''", "allowed"}},
      {{"--fields", "spin,nonsense"}, {"--fields", "nonsense"}},
      {{"--output", ""}, {"--output ''", "allowed a folder"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> args = {file.string(), "--output", out, "--no-vtk"};
    args.insert(args.end(), c.args.begin(), c.args.end());
    const CommandResult r = run_cg(args);
    SCOPED_TRACE(c.args.front() + " " + c.args[1]);
    EXPECT_EQ(r.code, 2) << r.err;
    for (const auto& w : c.words) EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
    // Numbers print readably, and no other flag is blamed.
    if (c.args[1].find("nan") == std::string::npos) {
      EXPECT_EQ(r.err.find("nan"), std::string::npos) << r.err;
    }
    EXPECT_EQ(r.err.find("2147483648"), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.args.front()), std::string::npos) << r.err;
  }
  // The edges of the ranges run.
  for (const std::vector<std::string>& ok : {std::vector<std::string>{"--bootstrap", "2"},
                                             {"--bootstrap", "0"},
                                             {"--strain-window", "-1e308:1e308"},
                                             {"--y-range", "-5:15"},
                                             {"--cutoff", "6"},
                                             {"--window", "0:"}}) {
    std::vector<std::string> args = {file.string(), "--output", out, "--no-vtk", "--quiet"};
    args.insert(args.end(), ok.begin(), ok.end());
    const CommandResult r = run_cg(args);
    EXPECT_EQ(r.code, 0) << ok[0] << " " << ok[1] << ": " << r.err;
  }
}

// A run of many snapshots, so that the estimate of --grid 4096x4096 (35 fields of every
// snapshot, about 1 TB) exceeds any machine the tests run on.
std::filesystem::path many_snapshots_run(const std::filesystem::path& dir, int count) {
  std::vector<dem::Snapshot> snapshots;
  dem::Snapshot s = random_packing(20, 10, 20, 7);
  for (int k = 0; k < count; ++k) {
    s.stage = 2;
    s.step = k;
    s.shear_strain = 0.01 * k;
    snapshots.push_back(s);
  }
  const auto file = dir / "run.h5";
  write_minimal_run_file(file, snapshots, 20, "", 1);
  return file;
}

// "cg --grid 4096x4096 (documented as allowed) exhausts memory" (issue 27, item 7): the
// memory is estimated before anything is allocated and refused above the machine's, with
// the estimate; the same run on a small grid, and with fewer snapshots, runs.
TEST(CgBadInput, AGridBeyondTheMachinesMemoryIsRefusedWithTheEstimate) {
  const auto dir = fresh_directory("memory");
  const auto file = many_snapshots_run(dir, 60);
  const std::string out = (dir / "out").string();
  const CommandResult r = run_cg({file.string(), "--grid", "4096x4096", "--width", "2", "--output", out});
  EXPECT_EQ(r.code, 2) << r.err;
  for (const std::string w : {"--grid 4096x4096", "needs about", "GiB of memory", "60 snapshots", "machine's"})
    EXPECT_NE(r.err.find(w), std::string::npos) << "missing '" << w << "' in: " << r.err;
  EXPECT_FALSE(std::filesystem::exists(dir / "out" / "fields.h5"));
  const CommandResult small = run_cg({file.string(), "--grid", "40x20", "--width", "2", "--output", out, "--quiet"});
  EXPECT_EQ(small.code, 0) << small.err;
}

// --- Corrupt input files ---------------------------------------------------------

namespace fs = std::filesystem;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

// The file opened for writing, through the project's HDF5 layer.
io::Hdf5Object open_for_writing(const fs::path& path) {
  return {H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path.string()};
}

// Dataset `name` of `group` replaced by `change` of its values, written with `columns`
// columns (an N x 2 dataset written with N columns comes out transposed, 2 x N).
template <class T>
void edit(const io::Hdf5Object& f, const std::string& group, const std::string& name,
          const std::function<void(std::vector<T>&)>& change, std::size_t columns) {
  const io::Hdf5Object g = f.open_group(group);
  std::vector<T> v = g.read<T>(name);
  change(v);
  H5Ldelete(g.id(), name.c_str(), H5P_DEFAULT);
  g.write(name, v, columns);
}

template <class T>
void set_attribute(const io::Hdf5Object& f, const std::string& group, const std::string& name, T value) {
  const io::Hdf5Object g =
      group.empty() ? io::Hdf5Object(H5Gopen2(f.id(), "/", H5P_DEFAULT), H5Gclose, "/") : f.open_group(group);
  H5Adelete(g.id(), name.c_str());
  g.set_attribute(name, value);
}

struct Corruption {
  std::string what;  // the part of the message naming what is wrong
  std::function<void(const io::Hdf5Object&)> corrupt;
};

// The small run of two snapshots (60 disks, contacts), its disk count and a contact.
class CorruptRunFile : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_directory("corrupt_run");
    good_ = small_run(dir_);
    const CommandResult r =
        run_cg({good_.string(), "--window", "0:1", "--output", (dir_ / "good_cg").string(), "--no-vtk", "--quiet"});
    ASSERT_EQ(r.code, 0) << r.err;
    const io::Hdf5Object f = io::open_file_read(good_);
    disks_ = f.open_group("snapshots/000001/particles").extents("radius")[0];
    contacts_ = f.open_group("snapshots/000001/contacts").extents("normal_force")[0];
    ASSERT_GT(contacts_, 3u);
  }

  // A corrupted copy of the run: gouge cg exits 2 naming the file and `c.what`; the
  // reader of gouge dem --resume (io::read_snapshots) refuses it as bad input too,
  // unless the corruption is one that only the coarse-graining's reader knows of.
  static void expect_refused(const Corruption& c, bool snapshot_reader = true) {
    SCOPED_TRACE(c.what);
    const fs::path file = dir_ / ("case_" + std::to_string(++count_) + ".h5");
    fs::copy_file(good_, file);
    c.corrupt(open_for_writing(file));
    const CommandResult r = run_cg({file.string(), "--output", (dir_ / "out").string(), "--no-vtk"});
    EXPECT_EQ(r.code, 2) << r.out << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(file.string()), std::string::npos) << r.err;
    if (snapshot_reader) {
      try {
        io::read_snapshots(file, std::numeric_limits<std::int64_t>::max());
        ADD_FAILURE() << "read_snapshots accepted it";
      } catch (const io::InputError& e) {
        EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
      }
    }
    fs::remove(file);
  }

  static inline fs::path dir_, good_;
  static inline std::size_t disks_ = 0, contacts_ = 0;
  static inline int count_ = 0;
};

TEST_F(CorruptRunFile, TheUntouchedCopyIsRead) {
  EXPECT_EQ(io::read_snapshots(good_, 1LL << 62).size(), 2u);
  EXPECT_EQ(homogenization::read_run_input(good_).snapshots.size(), 2u);
}

TEST_F(CorruptRunFile, AWrongFormatIsRefusedNamingBoth) {
  expect_refused({"format is 'gouge-dem-checkpoint 1', expected 'gouge-dem-run 1'",
                  [](auto& f) { set_attribute(f, "", "format", std::string("gouge-dem-checkpoint 1")); }});
  expect_refused({"format is 'gouge-cg-fields 1', expected 'gouge-dem-run 1'",
                  [](auto& f) { set_attribute(f, "", "format", std::string("gouge-cg-fields 1")); }});
}

TEST_F(CorruptRunFile, ArraysOfTheWrongExtentsAreRefusedNamingDatasetAndExtents) {
  const std::string p = "snapshots/000001/particles", c = "snapshots/000001/contacts";
  const std::string n = std::to_string(disks_), m = std::to_string(contacts_);
  const auto keep = [](auto&) {};
  const auto drop = [](auto& v) { v.resize(v.size() - 2); };
  expect_refused({"/snapshots/000001/particles/position has extents 2 x " + n + ", expected " + n + " x 2",
                  [&](auto& f) { edit<double>(f, p, "position", keep, disks_); }});  // transposed
  expect_refused({"/snapshots/000001/particles/velocity has extents 2 x " + n + ", expected " + n + " x 2",
                  [&](auto& f) { edit<double>(f, p, "velocity", keep, disks_); }});
  expect_refused({"/snapshots/000001/contacts/pair has extents 2 x " + m + ", expected " + m + " x 2",
                  [&](auto& f) { edit<std::uint32_t>(f, c, "pair", keep, contacts_); }});
  expect_refused({"/snapshots/000001/particles/position has extents " + std::to_string(disks_ - 1) + " x 2",
                  [&](auto& f) { edit<double>(f, p, "position", drop, 2); }});  // truncated
  expect_refused({"/snapshots/000001/particles/spin has extents " + std::to_string(disks_ - 2) + ", expected " + n,
                  [&](auto& f) { edit<double>(f, p, "spin", drop, 1); }});
  expect_refused({"/snapshots/000001/particles/kind has extents", [&](auto& f) {
                    edit<std::uint8_t>(
                        f, p, "kind", [](auto& v) { v.push_back(0); }, 1);
                  }});
  expect_refused({"/snapshots/000001/contacts/tangential_force has extents " + std::to_string(contacts_ - 2),
                  [&](auto& f) { edit<double>(f, c, "tangential_force", drop, 1); }});
  expect_refused(
      {"/snapshots/000001/particles/radius has extents " + n + " x 2, expected one value per disk", [&](auto& f) {
         const io::Hdf5Object g = f.open_group(p);
         std::vector<double> r = g.read<double>("radius");
         H5Ldelete(g.id(), "radius", H5P_DEFAULT);
         std::vector<double> two(2 * r.size());
         for (std::size_t k = 0; k < r.size(); ++k) two[2 * k] = two[2 * k + 1] = r[k];
         g.write("radius", two, 2);  // N x 2 where N values are due
       }});
  // The disks of every snapshot are those of the first.
  expect_refused(
      {"/snapshots/000001/particles/radius has " + std::to_string(disks_ - 2) + " values: expected " + n, [&](auto& f) {
         for (const char* d : {"radius", "spin", "kind"})
           if (std::string(d) == "kind")
             edit<std::uint8_t>(f, p, d, drop, 1);
           else
             edit<double>(f, p, d, drop, 1);
         for (const char* d : {"position", "velocity", "displacement"})
           edit<double>(
               f, p, d, [](auto& v) { v.resize(v.size() - 4); }, 2);
       }});
  expect_refused({"/snapshots/000001/particles/spin is missing",
                  [&](auto& f) { H5Ldelete(f.open_group(p).id(), "spin", H5P_DEFAULT); }});
  expect_refused({"/snapshots/000001/contacts is missing",
                  [&](auto& f) { H5Ldelete(f.open_group("snapshots/000001").id(), "contacts", H5P_DEFAULT); }});
}

TEST_F(CorruptRunFile, NonFiniteNumbersAreRefusedNamingTheFirstBadElement) {
  const std::string p = "snapshots/000001/particles", c = "snapshots/000001/contacts";
  expect_refused({"/snapshots/000001/particles/position[3, 1] = nan: expected a finite number", [&](auto& f) {
                    edit<double>(
                        f, p, "position", [](auto& v) { v[7] = v[9] = nan; }, 2);
                  }});
  expect_refused({"/snapshots/000001/particles/position[0, 0] = inf", [&](auto& f) {
                    edit<double>(
                        f, p, "position", [](auto& v) { v[0] = inf; }, 2);
                  }});
  expect_refused({"/snapshots/000001/particles/velocity[2, 0] = -inf", [&](auto& f) {
                    edit<double>(
                        f, p, "velocity", [](auto& v) { v[4] = -inf; }, 2);
                  }});
  expect_refused({"/snapshots/000001/particles/radius[5] = nan", [&](auto& f) {
                    edit<double>(
                        f, p, "radius", [](auto& v) { v[5] = nan; }, 1);
                  }});
  expect_refused({"/snapshots/000001/particles/spin[1] = nan", [&](auto& f) {
                    edit<double>(
                        f, p, "spin", [](auto& v) { v[1] = nan; }, 1);
                  }});
  expect_refused({"/snapshots/000001/contacts/normal_force[2] = inf", [&](auto& f) {
                    edit<double>(
                        f, c, "normal_force", [](auto& v) { v[2] = inf; }, 1);
                  }});
  expect_refused({"/snapshots/000000@time = nan", [&](auto& f) { set_attribute(f, "snapshots/000000", "time", nan); }});
  expect_refused({"/snapshots/000001@shear_strain = inf",
                  [&](auto& f) { set_attribute(f, "snapshots/000001", "shear_strain", inf); }});
}

TEST_F(CorruptRunFile, IndicesKindsAndCountsOutOfRangeAreRefused) {
  const std::string p = "snapshots/000001/particles", c = "snapshots/000001/contacts";
  const auto n = static_cast<std::uint32_t>(disks_);
  expect_refused(
      {"/snapshots/000001/contacts/pair[1, 1] = " + std::to_string(n) + ": expected a disk index below", [&](auto& f) {
         edit<std::uint32_t>(
             f, c, "pair", [&](auto& v) { v[3] = n; }, 2);
       }});
  expect_refused({"/snapshots/000001/contacts/pair[2, 1] = 4294967295", [&](auto& f) {
                    edit<std::uint32_t>(
                        f, c, "pair", [](auto& v) { v[5] = 0xFFFFFFFFu; }, 2);
                  }});
  expect_refused({"/snapshots/000001/contacts/pair[0, 0]", [&](auto& f) {
                    edit<std::uint32_t>(
                        f, c, "pair", [](auto& v) { v[0] = v[1]; }, 2);  // a disk with itself
                  }});
  expect_refused({"/snapshots/000001/particles/kind[4] = 7", [&](auto& f) {
                    edit<std::uint8_t>(
                        f, p, "kind", [](auto& v) { v[4] = 7; }, 1);
                  }});
  expect_refused({"/snapshots/000001/particles/radius[2] = 0: expected a radius > 0", [&](auto& f) {
                    edit<double>(
                        f, p, "radius", [](auto& v) { v[2] = 0; }, 1);
                  }});
  expect_refused({"/snapshots/000001/particles/radius[2] = -0.5", [&](auto& f) {
                    edit<double>(
                        f, p, "radius", [](auto& v) { v[2] = -0.5; }, 1);
                  }});
  expect_refused({"/snapshots/000000@stage = 99",
                  [&](auto& f) { set_attribute(f, "snapshots/000000", "stage", std::int64_t{99}); }});
  expect_refused({"/snapshots/000000@step = -100",
                  [&](auto& f) { set_attribute(f, "snapshots/000000", "step", std::int64_t{-100}); }});
  expect_refused({"/snapshots/000002 is not the snapshot expected next, /snapshots/000001", [&](auto& f) {
                    H5Lmove(f.id(), "snapshots/000001", f.id(), "snapshots/000002", H5P_DEFAULT, H5P_DEFAULT);
                  }});
  // What the coarse-graining assumes of the cell (read_run_input alone).
  expect_refused({"/snapshots/000001/particles/position[0, 0] = 1e+300: expected x in [0, 20)",
                  [&](auto& f) {
                    edit<double>(
                        f, p, "position", [](auto& v) { v[0] = 1e300; }, 2);
                  }},
                 false);
  expect_refused({"/snapshots/000001/particles/position[1, 0] = -0.5",
                  [&](auto& f) {
                    edit<double>(
                        f, p, "position", [](auto& v) { v[2] = -0.5; }, 2);
                  }},
                 false);
  // A finite y far out: the defaults cannot hold the layer; the run is named, no flag.
  expect_refused({"the run's layer, L = 20 by the disks' extent in y",
                  [&](auto& f) {
                    edit<double>(
                        f, p, "position", [](auto& v) { v[1] = 1e300; }, 2);
                  }},
                 false);
  expect_refused(
      {"/timeseries@cell_length = inf", [&](auto& f) { set_attribute(f, "timeseries", "cell_length", inf); }}, false);
  expect_refused(
      {"/timeseries@cell_length = -20", [&](auto& f) { set_attribute(f, "timeseries", "cell_length", -20.0); }}, false);
  expect_refused({"/timeseries@density = nan", [&](auto& f) { set_attribute(f, "timeseries", "density", nan); }},
                 false);
}

TEST_F(CorruptRunFile, WhatHdf5CannotReadIsBadInputToo) {
  // A snapshot that is a dataset, not a group.
  expect_refused({"snapshots cannot be read", [&](auto& f) {
                    H5Ldelete(f.id(), "snapshots/000001", H5P_DEFAULT);
                    f.open_group("snapshots").write("000001", std::vector<double>{1.0});
                  }});
  const fs::path text = dir_ / "text.h5";
  { std::ofstream(text) << "not an HDF5 file\n"; }
  const CommandResult r = run_cg({text.string(), "--output", (dir_ / "out").string()});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_NE(r.err.find(text.string()), std::string::npos) << r.err;
  const CommandResult folder = run_cg({dir_.string(), "--output", (dir_ / "out").string()});
  EXPECT_EQ(folder.code, 2) << folder.err;
  EXPECT_NE(folder.err.find("not a file"), std::string::npos) << folder.err;
}

// fields.h5 (gouge cg's, read by gouge compare and gouge calibrate): a copy of the good
// run's fields with one thing altered; read_fields_file refuses it naming the dataset.
// NaN is the file's documented mark of an undefined value: accepted in the fields, never
// in coordinates, and Inf never.
class CorruptFieldsFile : public CorruptRunFile {
 protected:
  static void expect_fields_refused(const Corruption& c) {
    SCOPED_TRACE(c.what);
    const fs::path file = dir_ / ("fields_case_" + std::to_string(++count_) + ".h5");
    fs::copy_file(dir_ / "good_cg" / "fields.h5", file);
    c.corrupt(open_for_writing(file));
    try {
      homogenization::read_fields_file(file, true);
      ADD_FAILURE() << "read_fields_file accepted it";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    fs::remove(file);
  }
  static std::size_t attribute(const std::string& name) {
    return static_cast<std::size_t>(io::open_file_read(dir_ / "good_cg" / "fields.h5").attribute_int(name));
  }
};

TEST_F(CorruptFieldsFile, TheUntouchedCopyAndANaNFieldAreRead) {
  const fs::path file = dir_ / "fields_nan.h5";
  fs::copy_file(dir_ / "good_cg" / "fields.h5", file);
  edit<double>(
      open_for_writing(file), "profile", "spin", [](auto& v) { v[3] = nan; }, 1);
  const homogenization::FieldsFile f = homogenization::read_fields_file(file, true);
  EXPECT_TRUE(std::isnan(f.profile_mean[homogenization::Field::spin][3]));
  EXPECT_EQ(f.profile_snapshots.size(), 2u);
}

TEST_F(CorruptFieldsFile, FormatExtentsAndNonFiniteNumbersAreRefusedByName) {
  const std::size_t nx = attribute("nx"), ny = attribute("ny"), bins = attribute("profile_bins");
  ASSERT_NE(nx, ny);
  const std::string x = std::to_string(nx), y = std::to_string(ny), b = std::to_string(bins);
  const auto keep = [](auto&) {};
  std::vector<Corruption> cases = {
      {"format is 'gouge-dem-run 1', expected 'gouge-cg-fields 1'",
       [](auto& f) { set_attribute(f, "", "format", std::string("gouge-dem-run 1")); }},
      {"format is 'gouge-cg-fields 2', expected 'gouge-cg-fields 1'",
       [](auto& f) { set_attribute(f, "", "format", std::string("gouge-cg-fields 2")); }},
      {"/mean/spin has extents " + x + " x " + y + ", expected " + y + " x " + x,
       [&](auto& f) { edit<double>(f, "mean", "spin", keep, ny); }},  // transposed
      {"/mean/density has extents " + std::to_string(nx * ny) + ", expected " + y + " x " + x,
       [&](auto& f) { edit<double>(f, "mean", "density", keep, 1); }},
      {"/snapshots/000001/velocity_x has extents " + x + " x " + y,
       [&](auto& f) { edit<double>(f, "snapshots/000001", "velocity_x", keep, ny); }},
      {"/profile/stress_yx has extents " + std::to_string(bins - 1) + ", expected " + b,
       [&](auto& f) {
         edit<double>(
             f, "profile", "stress_yx", [](auto& v) { v.pop_back(); }, 1);
       }},
      {"/profile_error/velocity_x has extents",
       [&](auto& f) {
         edit<double>(
             f, "profile_error", "velocity_x", [](auto& v) { v.push_back(0); }, 1);
       }},
      {"/grid/x has extents " + std::to_string(nx - 1) + ", expected " + x,
       [&](auto& f) {
         edit<double>(
             f, "grid", "x", [](auto& v) { v.pop_back(); }, 1);
       }},
      {"/window/time has extents 1, expected 2",
       [&](auto& f) {
         edit<double>(
             f, "window", "time", [](auto& v) { v.pop_back(); }, 1);
       }},
      {"/snapshots has 1 groups: expected one per snapshot of /window/source_index, 2",
       [&](auto& f) { H5Ldelete(f.id(), "snapshots/000001", H5P_DEFAULT); }},
      {"/profile/velocity_x[4] = inf: expected a finite number or NaN",
       [&](auto& f) {
         edit<double>(
             f, "profile", "velocity_x", [](auto& v) { v[4] = inf; }, 1);
       }},
      {"/mean/spin[1, 2] = -inf",
       [&](auto& f) {
         edit<double>(
             f, "mean", "spin", [&](auto& v) { v[nx + 2] = -inf; }, nx);
       }},
      {"/grid/x[2] = nan: expected a finite number",
       [&](auto& f) {
         edit<double>(
             f, "grid", "x", [](auto& v) { v[2] = nan; }, 1);
       }},
      {"/profile/y[0] = nan",
       [&](auto& f) {
         edit<double>(
             f, "profile", "y", [](auto& v) { v[0] = nan; }, 1);
       }},
      {"/window/shear_strain[1] = inf",
       [&](auto& f) {
         edit<double>(
             f, "window", "shear_strain", [](auto& v) { v[1] = inf; }, 1);
       }},
      {"/window/source_index[0] = -3: expected >= 0",
       [&](auto& f) {
         edit<std::int64_t>(
             f, "window", "source_index", [](auto& v) { v[0] = -3; }, 1);
       }},
      {"@nx = -5: expected an integer in [1, 4096]", [](auto& f) { set_attribute(f, "", "nx", std::int64_t{-5}); }},
      {"@profile_bins = 1099511627776", [](auto& f) { set_attribute(f, "", "profile_bins", std::int64_t{1} << 40); }},
      {"@width = nan", [](auto& f) { set_attribute(f, "", "width", nan); }},
      {"@cell_length = 0", [](auto& f) { set_attribute(f, "", "cell_length", 0.0); }},
      {"@y_hi = -1e+300", [](auto& f) { set_attribute(f, "", "y_hi", -1e300); }},
      {"@kernel = 'cubic'", [](auto& f) { set_attribute(f, "", "kernel", std::string("cubic")); }},
      {"/profile_error/block_length[3] = -1",
       [&](auto& f) {
         edit<std::int64_t>(
             f, "profile_error", "block_length", [](auto& v) { v[3] = -1; }, 1);
       }},
      {"/profile_error/correlation_time[0] = inf",
       [&](auto& f) {
         edit<double>(
             f, "profile_error", "correlation_time", [](auto& v) { v[0] = inf; }, 1);
       }},
  };
  for (const Corruption& c : cases) expect_fields_refused(c);
}

}  // namespace
}  // namespace gouge::testing
