// A corrupt checkpoint.h5 exits 2 naming what is wrong (docs/stability.md, "Files and
// processes"; DESIGN.md, "A reader trusts nothing"): a real checkpoint of the small cell,
// one field at a time made negative, zero, huge, one too long or short, out of range, NaN,
// and `gouge dem --resume` on it, bounded by --stop-after-steps so that nothing can hang.
// Under the ASan/UBSan build a crash or an undefined operation fails the test too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <fstream>
#include <functional>
#include <iterator>
#include <limits>
#include <utility>

#include "cli_helpers.hpp"
#include "homogenization/in_run_fields_hdf5.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

namespace gouge::testing {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// The file opened for writing, through the project's HDF5 layer.
io::Hdf5Object open_for_writing(const fs::path& path) {
  return {H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path.string()};
}

void set_int(const io::Hdf5Object& f, const std::string& group, const std::string& name, std::int64_t v) {
  const io::Hdf5Object g = f.open_group(group);
  H5Adelete(g.id(), name.c_str());
  g.set_attribute(name, v);
}

void set_double(const io::Hdf5Object& f, const std::string& group, const std::string& name, double v) {
  const io::Hdf5Object g = f.open_group(group);
  H5Adelete(g.id(), name.c_str());
  g.set_attribute(name, v);
}

template <class T>
void edit(const io::Hdf5Object& f, const std::string& group, const std::string& name,
          const std::function<void(std::vector<T>&)>& change) {
  const io::Hdf5Object g = f.open_group(group);
  std::vector<T> v = g.read<T>(name);
  change(v);
  H5Ldelete(g.id(), name.c_str(), H5P_DEFAULT);
  g.write(name, v);
}

std::int64_t get_int(const fs::path& path, const std::string& group, const std::string& name) {
  return io::open_file_read(path).open_group(group).attribute_int(name);
}

// One corruption: what it does to the file and what the error must name.
struct Case {
  std::string what;  // also the expected part of the message
  std::function<void(const io::Hdf5Object&)> corrupt;
};

// One run of the small cell, stopped at step 200 (compression) with its checkpoint; each
// case resumes a copy of it.
class CorruptCheckpoint : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_directory("corrupt_checkpoint");
    args_ = with({write_scene(dir_, "").string()}, small_cell_arguments("20"));
    const CommandResult r = run_dem(with(args_, {"--output", (dir_ / "good").string(), "--stop-after-steps", "200"}));
    ASSERT_EQ(r.code, 0) << r.err;
    const fs::path c = dir_ / "good" / "checkpoint.h5";
    disks_ = static_cast<std::int64_t>(io::open_file_read(c).open_group("cell/particles").extents("x")[0]);
    steps_ = get_int(c, "cell/totals", "steps");
    next_sample_ = get_int(c, "protocol", "next_sample_step");
    interval_ = get_int(c, "protocol", "sample_interval");
  }

  // Resumes a corrupted copy: exit 2 naming the file and `c.what`, the file left as it was.
  static void expect_refused(const Case& c) {
    SCOPED_TRACE(c.what);
    const fs::path out = dir_ / ("case_" + std::to_string(++count_));
    fs::create_directories(out);
    fs::copy_file(dir_ / "good" / "checkpoint.h5", out / "checkpoint.h5");
    fs::copy_file(dir_ / "good" / "run.h5", out / "run.h5");
    c.corrupt(open_for_writing(out / "checkpoint.h5"));
    const std::string corrupted = bytes(out / "checkpoint.h5");
    const CommandResult r = run_dem(with(args_, {"--output", out.string(), "--resume", "--stop-after-steps", "20"}));
    EXPECT_EQ(r.code, 2) << c.what << "\n" << r.out << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_NE(r.err.find((out / "checkpoint.h5").string()), std::string::npos) << r.err;
    EXPECT_EQ(bytes(out / "checkpoint.h5"), corrupted);  // kept for inspection, not overwritten
  }

  static void expect_all_refused(const std::vector<Case>& cases) {
    for (const Case& c : cases) expect_refused(c);
  }

  static inline fs::path dir_;
  static inline std::vector<std::string> args_;
  static inline std::int64_t disks_ = 0, steps_ = 0, next_sample_ = 0, interval_ = 0;
  static inline int count_ = 0;
};

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
constexpr double inf = std::numeric_limits<double>::infinity();

TEST_F(CorruptCheckpoint, TheUntouchedCopyResumes) {
  const fs::path out = dir_ / "untouched";
  fs::create_directories(out);
  fs::copy_file(dir_ / "good" / "checkpoint.h5", out / "checkpoint.h5");
  const CommandResult r = run_dem(with(args_, {"--output", out.string(), "--resume", "--stop-after-steps", "20"}));
  EXPECT_EQ(r.code, 0) << r.err;
}

TEST_F(CorruptCheckpoint, DiskCountsKindsAndArraysExitTwoNamingThem) {
  const std::string p = "cell/particles";
  const auto drop = [](std::vector<double>& v) { v.pop_back(); };
  const std::int64_t n = disks_, free = 150;
  const std::int64_t bottom = get_int(dir_ / "good" / "checkpoint.h5", p, "bottom_count");
  expect_all_refused({
      {"cell/particles/free_count = -5", [&](auto& f) { set_int(f, p, "free_count", -5); }},
      {"cell/particles/free_count = 0", [&](auto& f) { set_int(f, p, "free_count", 0); }},
      {"cell/particles/free_count", [&](auto& f) { set_int(f, p, "free_count", n + 1); }},
      {"cell/particles/free_count", [&](auto& f) { set_int(f, p, "free_count", std::int64_t{1} << 62); }},
      {"cell/particles/kind[149]", [&](auto& f) { set_int(f, p, "free_count", free - 1); }},
      {"cell/particles/kind", [&](auto& f) { set_int(f, p, "free_count", free + 1); }},
      {"cell/particles/bottom_count = -1", [&](auto& f) { set_int(f, p, "bottom_count", -1); }},
      {"cell/particles/bottom_count", [&](auto& f) { set_int(f, p, "bottom_count", n); }},
      {"cell/particles/kind", [&](auto& f) { set_int(f, p, "bottom_count", bottom + 1); }},
      {"cell/particles/kind[0] = 7", [&](auto& f) { edit<std::uint8_t>(f, p, "kind", [](auto& v) { v[0] = 7; }); }},
      {"cell/particles/kind length", [&](auto& f) { edit<std::uint8_t>(f, p, "kind", [](auto& v) { v.pop_back(); }); }},
      {"cell/particles/vx length", [&](auto& f) { edit<double>(f, p, "vx", drop); }},
      {"cell/particles/radius length", [&](auto& f) { edit<double>(f, p, "radius", [](auto& v) { v.push_back(1); }); }},
      {"cell/particles/mass length = 0", [&](auto& f) { edit<double>(f, p, "mass", [](auto& v) { v.clear(); }); }},
      {"cell/particles/image length",
       [&](auto& f) { edit<std::int32_t>(f, p, "image", [](auto& v) { v.pop_back(); }); }},
      {"cell/particles/y length", [&](auto& f) { edit<double>(f, p, "x", drop); }},
      {"cell/particles/x length = 0", [&](auto& f) { edit<double>(f, p, "x", [](auto& v) { v.clear(); }); }},
      {"cell/particles/x[5] = nan", [&](auto& f) { edit<double>(f, p, "x", [](auto& v) { v[5] = nan; }); }},
      {"cell/particles/x[0]", [&](auto& f) { edit<double>(f, p, "x", [](auto& v) { v[0] = 25; }); }},
      {"cell/particles/x[1]", [&](auto& f) { edit<double>(f, p, "x", [](auto& v) { v[1] = -0.5; }); }},
      {"cell/particles/y[2]", [&](auto& f) { edit<double>(f, p, "y", [](auto& v) { v[2] = 1e300; }); }},
      {"cell/particles/vy[1] = inf", [&](auto& f) { edit<double>(f, p, "vy", [](auto& v) { v[1] = inf; }); }},
      {"cell/particles/radius[3] = 0", [&](auto& f) { edit<double>(f, p, "radius", [](auto& v) { v[3] = 0; }); }},
      {"cell/particles/radius[3]", [&](auto& f) { edit<double>(f, p, "radius", [](auto& v) { v[3] = 50; }); }},
      {"cell/particles/mass[2] = -1", [&](auto& f) { edit<double>(f, p, "mass", [](auto& v) { v[2] = -1; }); }},
      {"cell/particles/inertia[4] = nan", [&](auto& f) { edit<double>(f, p, "inertia", [](auto& v) { v[4] = nan; }); }},
      {"spin", [&](auto& f) { H5Ldelete(f.open_group(p).id(), "spin", H5P_DEFAULT); }},
  });
}

TEST_F(CorruptCheckpoint, NeighbourListExitsTwoNamingIt) {
  const std::string l = "cell/list";
  // The first row with a pair, and its first pair.
  const auto offsets = io::open_file_read(dir_ / "good" / "checkpoint.h5").open_group(l).read<std::uint32_t>("offsets");
  std::size_t row = 0;
  while (row + 1 < offsets.size() && offsets[row + 1] == offsets[row]) ++row;
  ASSERT_LT(row + 1, offsets.size());
  const std::uint32_t k = offsets[row];
  // A row with two pairs or more, and its first pair.
  std::size_t row2 = 0;
  while (row2 + 1 < offsets.size() && offsets[row2 + 1] < offsets[row2] + 2) ++row2;
  ASSERT_LT(row2 + 1, offsets.size());
  const std::uint32_t k2 = offsets[row2];
  const auto n = static_cast<std::uint32_t>(disks_);
  const auto partner = [&](std::function<void(std::vector<std::uint32_t>&)> change) {
    return [=](const io::Hdf5Object& f) { edit<std::uint32_t>(f, l, "partner", change); };
  };
  expect_all_refused({
      {"cell/list/offsets length",
       [&](auto& f) { edit<std::uint32_t>(f, l, "offsets", [](auto& v) { v.pop_back(); }); }},
      {"cell/list/offsets length",
       [&](auto& f) { edit<std::uint32_t>(f, l, "offsets", [](auto& v) { v.push_back(v.back()); }); }},
      {"cell/list/offsets[0] = 1", [&](auto& f) { edit<std::uint32_t>(f, l, "offsets", [](auto& v) { v[0] = 1; }); }},
      {"cell/list/offsets[" + std::to_string(row + 1) + "]",
       [&](auto& f) { edit<std::uint32_t>(f, l, "offsets", [&](auto& v) { v[row + 1] = 0xFFFFFFFFu; }); }},
      {"cell/list/offsets[11]",
       [&](auto& f) { edit<std::uint32_t>(f, l, "offsets", [](auto& v) { v[10] = v[11] + 1; }); }},
      {"cell/list/offsets[", partner([](auto& v) { v.pop_back(); })},
      {"cell/list/offsets[" + std::to_string(n) + "]", partner([](auto& v) { v.push_back(v.back()); })},
      {"cell/list/partner[" + std::to_string(k) + "] = " + std::to_string(n), partner([=](auto& v) { v[k] = n; })},
      {"cell/list/partner[" + std::to_string(k) + "] = 4294967295", partner([=](auto& v) { v[k] = 0xFFFFFFFFu; })},
      {"cell/list/partner[" + std::to_string(k) + "] = " + std::to_string(row),
       partner([=](auto& v) { v[k] = static_cast<std::uint32_t>(row); })},
      {"cell/list/partner[" + std::to_string(k) + "] = 0", partner([=](auto& v) { v[k] = 0; })},
      {"cell/list/partner[" + std::to_string(k2 + 1) + "]",
       partner([=](auto& v) { std::swap(v[k2], v[k2 + 1]); })},  // a row out of order
      {"cell/list/history length", [&](auto& f) { edit<double>(f, l, "history", [](auto& v) { v.pop_back(); }); }},
      {"cell/list/history[0] = nan", [&](auto& f) { edit<double>(f, l, "history", [](auto& v) { v[0] = nan; }); }},
      {"cell/list/history_size = 0", [&](auto& f) { set_int(f, l, "history_size", 0); }},
      {"cell/list/history_size = -1", [&](auto& f) { set_int(f, l, "history_size", -1); }},
      {"cell/list/history", [&](auto& f) { set_int(f, l, "history_size", 2); }},
      {"cell/list/x_at_build length",
       [&](auto& f) { edit<double>(f, l, "x_at_build", [](auto& v) { v.pop_back(); }); }},
      {"cell/list/y_at_build[0] = nan",
       [&](auto& f) { edit<double>(f, l, "y_at_build", [](auto& v) { v[0] = nan; }); }},
      {"cell/list/skin = 0", [&](auto& f) { set_double(f, l, "skin", 0); }},
      {"cell/list/skin = nan", [&](auto& f) { set_double(f, l, "skin", nan); }},
      {"cell/list/builds = -1", [&](auto& f) { set_int(f, l, "builds", -1); }},
      {"cell/list/pairs_within_half_skin = -1", [&](auto& f) { set_int(f, l, "pairs_within_half_skin", -1); }},
      {"cell/list/pairs_within_half_skin", [&](auto& f) { set_int(f, l, "pairs_within_half_skin", 1 << 30); }},
      {"cell/list/built_at_step = -2", [&](auto& f) { set_int(f, l, "built_at_step", -2); }},
      {"cell/list/built_at_step", [&](auto& f) { set_int(f, l, "built_at_step", steps_ + 1); }},
      {"cell/list/displacement_rate = -1", [&](auto& f) { set_double(f, l, "displacement_rate", -1); }},
  });
}

TEST_F(CorruptCheckpoint, WallsTotalsAndProtocolExitTwoNamingThem) {
  const std::string w = "cell/walls", t = "cell/totals", g = "protocol";
  ASSERT_GT(next_sample_ - steps_, 1);  // so that an interval of 1 puts the next sample too far
  expect_all_refused({
      {"cell/walls/top_y", [&](auto& f) { set_double(f, w, "top_y", -1); }},
      {"cell/walls/top_y", [&](auto& f) { set_double(f, w, "top_y", 1e12); }},
      {"cell/walls/top_mass = 0", [&](auto& f) { set_double(f, w, "top_mass", 0); }},
      {"cell/walls/load = nan", [&](auto& f) { set_double(f, w, "load", nan); }},
      {"cell/totals/steps = -100", [&](auto& f) { set_int(f, t, "steps", -100); }},
      {"cell/totals/steps", [&](auto& f) { set_int(f, t, "steps", std::int64_t{1} << 62); }},
      {"protocol/next_sample_step", [&](auto& f) { set_int(f, t, "steps", next_sample_ + 5); }},
      {"cell/totals/sum_steps = -1", [&](auto& f) { set_int(f, t, "sum_steps", -1); }},
      {"cell/totals/time = nan", [&](auto& f) { set_double(f, t, "time", nan); }},
      {"cell/totals/time", [&](auto& f) { set_double(f, t, "time", -1); }},
      {"protocol/stage = 99", [&](auto& f) { set_int(f, g, "stage", 99); }},
      {"protocol/stage = -1", [&](auto& f) { set_int(f, g, "stage", -1); }},
      {"protocol/stage = 4", [&](auto& f) { set_int(f, g, "stage", 4); }},               // a probe without its group
      {"protocol/reference_x length = 0", [&](auto& f) { set_int(f, g, "stage", 2); }},  // a shear without references
      {"protocol/reference_x length = 3",
       [&](auto& f) { edit<double>(f, g, "reference_x", [](auto& v) { v.assign(3, 1.0); }); }},
      {"protocol/reference_y length",
       [&](auto& f) {
         edit<double>(f, g, "reference_x", [&](auto& v) { v.assign(static_cast<std::size_t>(disks_), 1.0); });
       }},
      {"protocol/sample_interval = 0", [&](auto& f) { set_int(f, g, "sample_interval", 0); }},
      {"protocol/sample_interval = -3", [&](auto& f) { set_int(f, g, "sample_interval", -3); }},
      {"protocol/next_sample_step", [&](auto& f) { set_int(f, g, "sample_interval", 1); }},
      {"protocol/samples_per_snapshot = 0", [&](auto& f) { set_int(f, g, "samples_per_snapshot", 0); }},
      {"protocol/next_sample_step = " + std::to_string(steps_),
       [&](auto& f) { set_int(f, g, "next_sample_step", steps_); }},
      {"protocol/next_sample_step = -7", [&](auto& f) { set_int(f, g, "next_sample_step", -7); }},
      {"protocol/next_sample_step", [&](auto& f) { set_int(f, g, "next_sample_step", steps_ + interval_ + 1); }},
      {"protocol/samples_in_stage = -1", [&](auto& f) { set_int(f, g, "samples_in_stage", -1); }},
      {"protocol/samples_in_stage = 1000000", [&](auto& f) { set_int(f, g, "samples_in_stage", 1000000); }},
      {"protocol/tracer = -1", [&](auto& f) { set_int(f, g, "tracer", -1); }},
      {"protocol/tracer", [&](auto& f) { set_int(f, g, "tracer", disks_); }},
      {"protocol/tracer = 150", [&](auto& f) { set_int(f, g, "tracer", 150); }},  // a plate disk
      {"protocol/stage_start_time", [&](auto& f) { set_double(f, g, "stage_start_time", 1e9); }},
      {"protocol/initial_top_y = inf", [&](auto& f) { set_double(f, g, "initial_top_y", inf); }},
  });
}

// The elastic probe's group (written from the probe's start on): its holds and its steps.
void write_probe(const io::Hdf5Object& f, std::size_t rows, std::int64_t start_step) {
  const io::Hdf5Object probe = f.open_group("protocol").create_group("probe");
  probe.set_attribute("start_step", start_step);
  probe.set_attribute("load", 24.0);
  probe.set_attribute("measured", std::int64_t{0});
  for (const char* name :
       {"hold_stress", "hold_gap", "hold_stress_err", "hold_gap_err", "hold_void_ratio", "hold_coordination"})
    probe.write(name, std::vector<double>(std::string(name) == "hold_stress_err" ? rows : 5, 0.0));
  for (const char* name : {"hold_stress_blocks", "hold_gap_blocks"}) probe.write(name, std::vector<std::int64_t>(5, 0));
}

TEST_F(CorruptCheckpoint, ProbeAndTimeSeriesExitTwoNamingThem) {
  expect_all_refused({
      {"protocol/probe/hold_stress_err length = 2", [&](auto& f) { write_probe(f, 2, 0); }},
      {"protocol/probe/start_step",
       [&](auto& f) {
         write_probe(f, 5, steps_ - 3);  // not the step the probe's samples count from
         set_int(f, "protocol", "stage", 4);
       }},
      {"protocol/probe/start_step = -1", [&](auto& f) { write_probe(f, 5, -1); }},
      {"timeseries", [&](auto& f) { edit<double>(f, "timeseries", "mu_eff", [](auto& v) { v.pop_back(); }); }},
      {"timeseries",
       [&](auto& f) {
         const io::Hdf5Object ts = f.open_group("timeseries");
         for (const std::string& name : ts.children()) edit<double>(f, "timeseries", name, [](auto& v) { v.clear(); });
       }},
  });
}

// The in-run fields' state in a checkpoint (homogenization/in_run_fields_hdf5.hpp): its
// counts against its own attributes.
TEST(CorruptInRunFieldState, CountsAndLengthsThrowInputErrorNamingThem) {
  const fs::path dir = fresh_directory("corrupt_in_run_state");
  homogenization::InRunFieldState st;
  st.started = true;
  st.width = 1;
  st.mean_radius = 0.5;
  st.y_lo = 0;
  st.y_hi = 10;
  st.nx = 4;
  st.ny = 3;
  st.profile_bins = 5;
  st.samples = 6;
  st.grid_samples = 1;
  st.batch = 1;
  st.batch_samples = 2;
  st.grid_total = homogenization::FieldSums(12);
  st.profile_total = homogenization::FieldSums(5);
  st.batch_profile = homogenization::FieldSums(5);
  st.batch_profiles = {homogenization::FieldSums(5)};
  st.batch_counts = {4};
  st.batch_info = {homogenization::SnapshotInfo{0, 100, 1.0, 0.5, 2}};
  const auto write = [&](const std::string& name, const std::function<void(const io::Hdf5Object&)>& corrupt) {
    const fs::path path = dir / (name + ".h5");
    {
      const io::Hdf5Object f = io::create_file(path);
      homogenization::write_in_run_state(f.create_group("in_run_fields"), st);
    }
    corrupt(open_for_writing(path));
    return path;
  };
  const auto read = [](const fs::path& path) {
    return homogenization::read_in_run_state(io::open_file_read(path).open_group("in_run_fields"));
  };
  EXPECT_NO_THROW(read(write("good", [](const io::Hdf5Object&) {})));
  const std::string g = "in_run_fields";
  const std::vector<Case> cases = {
      {"nx", [&](auto& f) { set_int(f, g, "nx", -4); }},
      {"profile_bins", [&](auto& f) { set_int(f, g, "profile_bins", 0); }},
      {"grid_total", [&](auto& f) { set_int(f, g, "ny", 4); }},
      {"samples = -1", [&](auto& f) { set_int(f, g, "samples", -1); }},
      {"grid_samples = 7", [&](auto& f) { set_int(f, g, "grid_samples", 7); }},
      {"batch_samples = -2", [&](auto& f) { set_int(f, g, "batch_samples", -2); }},
      {"batch = -5", [&](auto& f) { set_int(f, g, "batch", -5); }},
      {"count[0] = 0", [&](auto& f) { edit<std::int64_t>(f, g + "/batches", "count", [](auto& v) { v[0] = 0; }); }},
      {"index[0] = -1", [&](auto& f) { edit<std::int64_t>(f, g + "/batches", "index", [](auto& v) { v[0] = -1; }); }},
      {"batches", [&](auto& f) { edit<std::int64_t>(f, g + "/batches", "step", [](auto& v) { v.push_back(1); }); }},
      {"samples", [&](auto& f) { set_int(f, g, "samples", 3); }},  // fewer than the batches hold
      // Cast to int before its check, 2^32 + 5 read as 5.
      {"nx = 4294967301", [&](auto& f) { set_int(f, g, "nx", 4294967301LL); }},
      {"grid_samples = 0", [&](auto& f) { set_int(f, g, "grid_samples", 0); }},  // result() divides by it
      {"width = inf", [&](auto& f) { set_double(f, g, "width", std::numeric_limits<double>::infinity()); }},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.what);
    try {
      read(write("case", c.corrupt));
      ADD_FAILURE() << c.what << ": no error";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gouge::testing
