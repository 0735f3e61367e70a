// Files, processes and parameter files that cannot lose data or crash (docs/stability.md,
// "Files and processes"): every write operation of a save failing in turn, the output
// folder's lock, and the bounds of parameter files and their entries.
#include <gtest/gtest.h>

#include <sys/stat.h>
#include <unistd.h>

#include <fstream>
#include <iterator>
#include <sstream>

#include "cli_helpers.hpp"
#include "dem/io/run_file.hpp"
#include "dem/io/scene_prm.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_lock.hpp"

namespace gouge::testing {
namespace {

namespace fs = std::filesystem;

std::string bytes(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

void put(const fs::path& path, const std::string& text) { std::ofstream(path, std::ios::binary) << text; }

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// A run of the small cell stopped at step 200: its run.h5 and checkpoint.h5 are the
// last good files.
struct GoodRun {
  fs::path dir, scene, out;
  std::vector<std::string> args;
  explicit GoodRun(const std::string& name)
      : dir(fresh_directory(name)), scene(write_scene(dir, "")), out(dir / "run") {
    args = with({scene.string(), "--output", out.string()}, small_cell_arguments("20"));
    const CommandResult r = run_dem(with(args, {"--stop-after-steps", "200"}));
    EXPECT_EQ(r.code, 0) << r.err;
  }
};

TEST(WriteFailures, EveryOperationOfASaveFailingInTurnKeepsTheLastGoodFiles) {
  const GoodRun good("write_failures");
  const std::string good_run = bytes(good.out / "run.h5"), good_checkpoint = bytes(good.out / "checkpoint.h5");
  // The state one more save would write, as gouge dem saves it: run.h5, then the checkpoint.
  io::Checkpoint c = io::read_checkpoint(good.out / "checkpoint.h5");
  const std::string text = c.parameters_text, id = c.run_id;
  dem::Protocol run(io::read_scene_text(text, "the checkpoint").scene, std::move(c.cell), std::move(c.protocol),
                    std::move(c.series));
  run.advance(50);
  // Hundreds of saves: in memory where there is a tmpfs, whose syncs cost nothing.
  const fs::path work = fs::is_directory("/dev/shm")
                            ? fs::path("/dev/shm") / ("gouge_write_failures_" + std::to_string(::getpid()))
                            : good.dir / "work";
  fs::create_directories(work);
  struct Remove {
    fs::path path;
    ~Remove() { fs::remove_all(path); }
  } remove_work{work};
  auto save = [&] {
    io::write_run_file(work / "run.h5", text, run, io::summarize(run, "running"), {}, id);
    io::write_checkpoint(work / "checkpoint.h5", text, run, id);
  };
  auto restore = [&] {
    put(work / "run.h5", good_run);
    put(work / "checkpoint.h5", good_checkpoint);
  };
  restore();
  io::fail_write_operation(0);
  io::write_run_file(work / "run.h5", text, run, io::summarize(run, "running"), {}, id);
  const std::int64_t run_operations = io::fail_write_operation(0);
  io::write_checkpoint(work / "checkpoint.h5", text, run, id);
  const std::int64_t operations = run_operations + io::fail_write_operation(0);
  ASSERT_GT(run_operations, 100);  // every attribute and dataset counts: a save is hundreds
  // Each file's last operations in turn (its final dataset, the flush, the close, the
  // write of its image, the sync, the verifying read, the rename), and the ones before
  // at a stride that visits every kind (the group, dataset and attribute writes),
  // so that the test takes seconds.
  std::vector<std::int64_t> selected;
  for (const auto& [first, last] : {std::pair{std::int64_t{1}, run_operations}, {run_operations + 1, operations}})
    for (std::int64_t n = first; n <= last; ++n)
      if (last - n < 24 || (n - first) % 7 == 0) selected.push_back(n);
  std::int64_t failed_run = 0, failed_checkpoint = 0;
  for (const std::int64_t n : selected) {
    restore();
    io::fail_write_operation(n);
    std::string message;
    try {
      save();
    } catch (const std::exception& e) {
      message = e.what();
    }
    io::fail_write_operation(0);
    ASSERT_FALSE(message.empty()) << "operation " << n << " of " << operations << " did not fail the save";
    ASSERT_TRUE(has(message, "injected failure")) << message;
    EXPECT_FALSE(fs::exists(work / "run.h5.partial") || fs::exists(work / "checkpoint.h5.partial")) << n;
    // The checkpoint is the last good one; run.h5 is the last good one, or the new one
    // complete when only the checkpoint failed.
    ASSERT_EQ(bytes(work / "checkpoint.h5"), good_checkpoint) << "operation " << n << ": " << message;
    if (has(message, "cannot write " + (work / "run.h5").string() + " (the previous file is kept)")) {
      ++failed_run;
      ASSERT_EQ(bytes(work / "run.h5"), good_run) << "operation " << n << ": " << message;
    } else {
      ASSERT_TRUE(has(message, "cannot write " + (work / "checkpoint.h5").string() + " (the previous file is kept)"))
          << message;
      ++failed_checkpoint;
      EXPECT_EQ(io::read_time_series(work / "run.h5").size(), run.series().size()) << n;
    }
  }
  EXPECT_GT(failed_run, 30);
  EXPECT_GT(failed_checkpoint, 30);
  // The kept files resume.
  restore();
  fs::copy_file(good.out / "used_parameters.prm", work / "used_parameters.prm");
  std::vector<std::string> resume = good.args;
  resume[2] = work.string();
  const CommandResult r = run_dem(with(resume, {"--resume", "--stop-after-steps", "10"}));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(has(r.out, "at step 200")) << r.out;
}

TEST(WriteFailures, AFailedSaveExitsOneNamingTheFileAndKeepsIt) {
  const GoodRun good("write_failure_exit");
  const std::string good_run = bytes(good.out / "run.h5"), good_checkpoint = bytes(good.out / "checkpoint.h5");
  io::fail_write_operation(10);  // in run.h5, after used_parameters.prm
  const CommandResult r = run_dem(with(good.args, {"--resume", "--stop-after-steps", "10"}));
  io::fail_write_operation(0);
  EXPECT_EQ(r.code, 1) << r.err;
  EXPECT_TRUE(has(r.err, "gouge dem: error: cannot write " + (good.out / "run.h5").string() +
                             " (the previous file is kept): HDF5: cannot"))
      << r.err;
  EXPECT_EQ(bytes(good.out / "run.h5"), good_run);
  EXPECT_EQ(bytes(good.out / "checkpoint.h5"), good_checkpoint);
}

TEST(OutputLock, ASecondWriterIsRefusedNamingTheHolder) {
  const GoodRun good("output_lock");
  {
    const io::OutputLock held(good.out);  // flock locks conflict within one process too
    EXPECT_EQ(bytes(good.out / io::OutputLock::file_name), std::to_string(::getpid()) + "\n");
    for (const std::vector<std::string>& extra : {std::vector<std::string>{"--resume"}, {}}) {
      const CommandResult r = run_dem(with(good.args, extra));
      EXPECT_EQ(r.code, 2) << r.err;
      EXPECT_TRUE(has(r.err, "is in use by another gouge process (pid " + std::to_string(::getpid()))) << r.err;
    }
    EXPECT_THROW(io::OutputLock again(good.out), io::InputError);
  }
  const CommandResult r = run_dem(with(good.args, {"--resume", "--stop-after-steps", "1"}));
  EXPECT_EQ(r.code, 0) << r.err;
}

// Parameter files: bounded includes, regular files of bounded size, no empty scene.
CommandResult dem_of(const fs::path& scene, const fs::path& dir, const std::vector<std::string>& extra = {}) {
  return run_dem(with({scene.string(), "--output", (dir / "out").string()}, extra));
}

TEST(ParameterFiles, IncludesAreBoundedAndRegular) {
  const auto dir = fresh_directory("includes");
  const fs::path self = dir / "self.prm", a = dir / "a.prm", b = dir / "b.prm", zero = dir / "zero.prm";
  put(self, "include " + self.string() + "\n");
  put(a, "subsection Cell\n  set Seed = 2\nend\ninclude " + b.string() + "\n");
  put(b, "include " + a.string() + "\n");
  put(zero, "include /dev/zero\n");
  for (const auto& [scene, expected] : {std::pair<fs::path, std::string>{self, "the file includes itself"},
                                        {a, "the file includes itself"},
                                        {zero, "/dev/zero is not a regular file"}}) {
    const CommandResult r = dem_of(scene, dir);
    EXPECT_EQ(r.code, 2) << scene << ": " << r.err;
    EXPECT_TRUE(has(r.err, expected)) << r.err;
  }
  // A chain of distinct files deeper than the bound.
  for (int k = 0; k <= io::max_include_depth + 1; ++k)
    put(dir / ("chain_" + std::to_string(k) + ".prm"),
        "include " + (dir / ("chain_" + std::to_string(k + 1) + ".prm")).string() + "\n");
  put(dir / ("chain_" + std::to_string(io::max_include_depth + 2) + ".prm"), "subsection Cell\nend\n");
  const CommandResult deep = dem_of(dir / "chain_0.prm", dir);
  EXPECT_EQ(deep.code, 2) << deep.err;
  EXPECT_TRUE(has(deep.err, "includes nest deeper than 16 files")) << deep.err;
  // Includes within the bound work.
  put(dir / "inner.prm", "subsection Cell\n  set Seed = 3\nend\n");
  put(dir / "outer.prm", "include " + (dir / "inner.prm").string() + "\n");
  const CommandResult ok = dem_of(dir / "outer.prm", dir, {"--print-parameters"});
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(io::read_scene(dir / "outer.prm").scene.cell.seed, 3u);
}

TEST(ParameterFiles, ASceneMustBeARegularFileOfBoundedSizeThatSetsSomething) {
  const auto dir = fresh_directory("scene_files");
  put(dir / "empty.prm", "");
  put(dir / "comments.prm", "# nothing\n\n   # at all\n");
  put(dir / "huge.prm", "subsection Cell\nend\n" + std::string(io::max_parameter_file_bytes, '#'));
  ::mkfifo((dir / "pipe.prm").c_str(), 0644);
  for (const auto& [scene, expected] : {std::pair<fs::path, std::string>{dir / "empty.prm", "sets nothing"},
                                        {dir / "comments.prm", "sets nothing"},
                                        {dir / "huge.prm", "bytes a parameter file may have"},
                                        {"/dev/zero", "is not a regular file"},
                                        {dir / "pipe.prm", "is not a regular file"},
                                        {dir, "is not a regular file"}}) {
    const CommandResult r = dem_of(scene, dir);
    EXPECT_EQ(r.code, 2) << scene << ": " << r.err;
    EXPECT_TRUE(has(r.err, expected)) << r.err;
    EXPECT_TRUE(has(r.err, scene.string())) << r.err;
  }
}

TEST(ParameterFiles, ALineBreakInASetValueIsRefused) {
  const auto dir = fresh_directory("set_lines");
  const fs::path scene = write_scene(dir, "");
  for (const char* value : {"0.3\nset Density = 2", "0.3\rset Density = 2", "0.3\n"}) {
    const CommandResult r = dem_of(scene, dir, {"--set", std::string("Material/Friction coefficient=") + value});
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(has(r.err, "contains a line break")) << r.err;
  }
}

// Every real-valued entry, set to a value its pattern passes but a double cannot hold.
TEST(ParameterFiles, EveryRealEntryAtASubnormalValueExitsTwoNamingIt) {
  const auto dir = fresh_directory("subnormal");
  const fs::path scene = write_scene(dir, "");
  std::istringstream defaults(io::default_scene_text());
  std::string line, section;
  int entries = 0;
  while (std::getline(defaults, line)) {
    const std::size_t first = line.find_first_not_of(' ');
    if (first == std::string::npos) continue;
    line = line.substr(first);
    if (line.starts_with("subsection ")) section = line.substr(11);
    if (!line.starts_with("set ")) continue;
    const std::size_t eq = line.find('=');
    std::string name = line.substr(4, eq - 4), value = line.substr(eq + 1);
    name = name.substr(0, name.find_last_not_of(' ') + 1);
    value = value.substr(value.find_first_not_of(' '));
    value = value.substr(0, value.find_first_of(" #"));
    if (value == "true" || value == "false" || value.find_first_not_of("0123456789") == std::string::npos ||
        value.find_first_of("abcdfghijklmnopqrstuvwxyz") != std::string::npos)
      continue;  // integers, switches, selections
    ++entries;
    const std::string entry = section + "/" + name;
    const CommandResult r = dem_of(scene, dir, {"--set", entry + "=1e-320"});
    EXPECT_EQ(r.code, 2) << entry << ": " << r.err;
    // Refused by the entry's range (deal.II's pattern, which names it), or as a value
    // its range holds but a double does not.
    EXPECT_TRUE(has(r.err, "parameter '" + entry + "' = 1e-320: a double cannot hold it") ||
                has(r.err, "The entry value 1e-320 for the entry named " + name + " does not match the given pattern"))
        << r.err;
    EXPECT_TRUE(has(r.err, "allowed") || has(r.err, "pattern: [Double")) << r.err;
    EXPECT_FALSE(has(r.err, "Stacktrace")) << r.err;
  }
  EXPECT_GT(entries, 20);
  // And from the scene file itself, not only through --set.
  put(dir / "density.prm", "subsection Material\n  set Density = 1e-320\nend\n");
  const CommandResult r = dem_of(dir / "density.prm", dir);
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "parameter 'Material/Density' = 1e-320")) << r.err;
}

TEST(ParameterFiles, AStiffnessBeyondTheTimeStepNamesTheStiffness) {
  const auto dir = fresh_directory("stiff");
  // 1e308 itself is beyond the entry's declared range (dem::largest_scale) now.
  const CommandResult r = dem_of(write_scene(dir, ""), dir, {"--set", "Material/Normal stiffness=1e99"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_FALSE(has(r.err, "(0, 0)")) << r.err;
  EXPECT_TRUE(has(r.err, "must be in (0, 3.963327297606")) << r.err;
  EXPECT_TRUE(has(r.err, "e-50)")) << r.err;
  EXPECT_TRUE(has(r.err, "for 'Normal stiffness' kn = 1e+99")) << r.err;
}

// Entries inside their declared ranges whose products the run cannot carry (issue: a
// density, a pressure or a shear velocity of 1e308 left Inf and NaN in run.h5; a plate
// of mass 1e308 "finished" with mu_h = NaN): refused before the run, each naming the
// entry, its value and the scale it makes (docs/stability.md, "Representable scales").
TEST(RepresentableScales, EntriesWhoseScalesOverflowAreRefusedNamingThem) {
  const auto dir = fresh_directory("scales");
  const fs::path scene = write_scene(dir, "");
  struct Case {
    std::string set, entry, says;
  };
  for (const Case& c : std::vector<Case>{
           {"Material/Density=1e308", "Density", "pattern: [Double 0...1e+100"},
           {"Loading/Pressure=1e308", "Pressure", "pattern: [Double 0...1e+100"},
           {"Loading/Shear velocity=1e308", "Shear velocity", "pattern: [Double 0...1e+100"},
           {"Loading/Plate mass=1e308", "Plate mass", "pattern: [Double 0...1e+100"},
           {"Loading/Pressure=1e99", "'Pressure' = 1e+99", "makes the plate's load p0 L = "},
           {"Loading/Shear velocity=1e50", "'Shear velocity' = 1e+50", "the kinetic energy m_max v0^2"},
           {"Loading/Shear velocity=1e-300", "'Shear velocity' = 1e-300", "outside [1e-100, 1e+100]"},
           {"Material/Density=1e-101", "'Density' = 1e-101", "the smallest disk's mass"},
           {"Loading/Plate mass=1e90", "'Plate mass' = 1e+90", "does not move one mean radius under its load"},
           {"Integration/Time step=1e-101", "'Time step' = 1e-101", "makes the time step = 1e-101"},
           {"Integration/Time step=1e-99", "'Compression time' = 2000", "time steps of 'Time step' = 1e-99"},
           {"Protocol/Shear strain=1e30", "'Shear strain' = 1e+30", "time steps of 'Time step' = 0.05"},
           {"Cell/Cell length=1e9", "'Cell length' = 1e+09", "each plate is a row of L / (2 r_min) disks"},
           {"Output/Samples per unit strain=1e99", "'Samples per unit strain' = 1e+99",
            "must be at most 1e15 times 'Snapshots per unit strain'"},
       }) {
    const CommandResult r = dem_of(scene, dir, {"--set", c.set});
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.err;
    EXPECT_TRUE(has(r.err, c.entry)) << c.set << ": " << r.err;
    EXPECT_TRUE(has(r.err, c.says)) << c.set << ": " << r.err;
    EXPECT_FALSE(has(r.err, "nan") || has(r.err, "inf ")) << r.err;
  }
}

// A scene whose run would exhaust the memory is refused with the estimate, naming the
// entry its largest part grows with (issue: 'Cell length' = 1e308 and a million disks
// with many snapshots ran until the machine ran out).
TEST(RepresentableScales, ARunBeyondTheMachinesMemoryIsRefusedWithTheEstimate) {
  const auto dir = fresh_directory("memory");
  const fs::path scene = write_scene(dir, "");
  struct Case {
    std::string set, snapshots, entry;
  };
  for (const Case& c : std::vector<Case>{
           {"Cell/Number of disks=100000000", "50", "'Snapshots per unit strain' = 50"},
           {"Cell/Number of disks=30000000", "0.001", "'Number of disks' = 30000000"},
           {"Cell/Cell length=1e8", "0.001", "'Cell length' = 1e+08"},
       }) {
    const CommandResult r =
        dem_of(scene, dir, {"--set", c.set, "--set", "Output/Snapshots per unit strain=" + c.snapshots});
    EXPECT_EQ(r.code, 2) << c.set << ": " << r.err;
    EXPECT_TRUE(has(r.err, c.entry)) << c.set << ": " << r.err;
    EXPECT_TRUE(has(r.err, "of memory, more than this machine's")) << r.err;
  }
  // The estimate itself: 1600 disks and 100 snapshots are far below a gigabyte, and the
  // snapshots grow with their number.
  dem::SceneParameters s;
  const dem::MemoryEstimate small = dem::estimate_memory(s);
  EXPECT_LT(small.total(), 1e9);
  s.output.snapshots_per_strain *= 100;
  EXPECT_NEAR(dem::estimate_memory(s).snapshot_bytes / small.snapshot_bytes, 100, 2);
  EXPECT_NO_THROW(dem::check_memory(dem::SceneParameters{}, 1e9));
  EXPECT_THROW(dem::check_memory(dem::SceneParameters{}, 1e6), dem::ParameterError);
}

}  // namespace
}  // namespace gouge::testing
