// The DEM at the edges of its parameter space (docs/stability.md): the fast versions of
// the stability matrix (scripts/stability_matrix.py). Each case ends in exactly one of
// the ways a run may end — finished with the energy audit closed, stopped with a
// diagnosis naming the cause (exit 3), or refused naming the parameter (exit 2) — and
// leaves no NaN or Inf in run.h5 or checkpoint.h5. The cases that exposed a bug keep
// it fixed: a runaway dashpot that exhausted the memory (std::bad_alloc, exit 1), light
// plates and heavy dashpots or viscosities whose diagnosis blamed the contacts' softness,
// layers too thin to be granular that finished without a word.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli_helpers.hpp"
#include "dem/neighbor_list.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::testing {
namespace {

// The resume tests' small cell, with one snapshot per stage.
const std::vector<std::string> small_cell = small_cell_arguments("0.001");

// Velocity Verlet's limit of validate(): a contact of two of the smallest disks (r = 0.5).
const double time_step_limit = 2.0 / std::sqrt(1.0 / (0.5 * std::acos(-1.0) * 0.25));

struct CaseRun {
  int code;
  std::string out, err, status;
  std::filesystem::path dir;
};

std::string number(double x) {
  std::ostringstream s;
  s.precision(17);
  s << x;
  return s.str();
}

CaseRun run_case(const std::string& name, const std::vector<std::string>& settings,
                 const std::vector<std::string>& extra = {}) {
  const auto dir = fresh_directory("extremes_" + name);
  const auto scene = write_scene(dir, "");
  std::vector<std::string> args = {scene.string(), "--output", (dir / "out").string()};
  args.insert(args.end(), small_cell.begin(), small_cell.end());
  for (const std::string& s : settings) {
    args.push_back("--set");
    args.push_back(s);
  }
  args.insert(args.end(), extra.begin(), extra.end());
  const CommandResult r = run_dem(args);
  CaseRun out{r.code, r.out, r.err, "", dir / "out"};
  if (std::filesystem::exists(out.dir / "run.h5"))
    out.status = io::open_file_read(out.dir / "run.h5").open_group("summary").attribute_string("status");
  return out;
}

// Every floating-point dataset and attribute of an HDF5 file: the names of those that
// hold a NaN or an Inf.
struct Walk {
  std::vector<std::string> bad;
  std::size_t values = 0;
};

void check_values(hid_t object, hid_t type, hid_t space, bool attribute, const std::string& name, Walk& walk) {
  if (H5Tget_class(type) != H5T_FLOAT) return;
  const hssize_t n = H5Sget_simple_extent_npoints(space);
  std::vector<double> values(static_cast<std::size_t>(std::max<hssize_t>(n, 0)));
  const herr_t read = attribute ? H5Aread(object, H5T_NATIVE_DOUBLE, values.data())
                                : H5Dread(object, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, values.data());
  if (read < 0) {
    walk.bad.push_back(name + " (unreadable)");
    return;
  }
  walk.values += values.size();
  for (const double v : values)
    if (!std::isfinite(v)) {
      walk.bad.push_back(name);
      return;
    }
}

herr_t visit_attribute(hid_t object, const char* name, const H5A_info_t*, void* data) {
  auto& [walk, where] = *static_cast<std::pair<Walk*, std::string>*>(data);
  const hid_t a = H5Aopen(object, name, H5P_DEFAULT);
  const hid_t type = H5Aget_type(a), space = H5Aget_space(a);
  check_values(a, type, space, true, where + "@" + name, *walk);
  H5Sclose(space);
  H5Tclose(type);
  H5Aclose(a);
  return 0;
}

herr_t visit_object(hid_t file, const char* name, const H5O_info_t* info, void* data) {
  Walk& walk = *static_cast<Walk*>(data);
  const hid_t o = H5Oopen(file, name, H5P_DEFAULT);
  std::pair<Walk*, std::string> where{&walk, std::string("/") + name};
  H5Aiterate2(o, H5_INDEX_NAME, H5_ITER_NATIVE, nullptr, visit_attribute, &where);
  if (info->type == H5O_TYPE_DATASET) {
    const hid_t type = H5Dget_type(o), space = H5Dget_space(o);
    check_values(o, type, space, false, where.second, walk);
    H5Sclose(space);
    H5Tclose(type);
  }
  H5Oclose(o);
  return 0;
}

Walk walk_file(const std::filesystem::path& path) {
  Walk walk;
  const io::Hdf5Object file = io::open_file_read(path);
  H5Ovisit(file.id(), H5_INDEX_NAME, H5_ITER_NATIVE, visit_object, &walk);
  return walk;
}

// run.h5 and checkpoint.h5 (where written) hold only finite values; run.h5 holds some.
void expect_all_finite(const CaseRun& r) {
  ASSERT_TRUE(std::filesystem::exists(r.dir / "run.h5")) << r.err;
  for (const char* name : {"run.h5", "checkpoint.h5"}) {
    if (!std::filesystem::exists(r.dir / name)) continue;
    const Walk w = walk_file(r.dir / name);
    EXPECT_GT(w.values, 0u) << name;
    EXPECT_TRUE(w.bad.empty()) << name << ": " << (w.bad.empty() ? "" : w.bad.front()) << " and "
                               << (w.bad.empty() ? 0 : w.bad.size() - 1) << " more";
  }
}

bool has(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

void expect_unstable(const CaseRun& r) {
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_EQ(r.status.rfind("unstable: ", 0), 0u) << r.status;
  EXPECT_TRUE(std::filesystem::exists(r.dir / "checkpoint_unstable.h5"));
  // The message names a last good checkpoint only where one exists (a checkpoint is
  // written at each new stage, so a failure after the compression always has one).
  EXPECT_EQ(has(r.err, "the last good checkpoint is"), std::filesystem::exists(r.dir / "checkpoint.h5")) << r.err;
  expect_all_finite(r);
}

void expect_finished_with_the_audit_closed(const CaseRun& r) {
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.status, "finished");
  const io::Hdf5Object f = io::open_file_read(r.dir / "run.h5");
  const io::Hdf5Object s = f.open_group("summary");
  EXPECT_GT(s.attribute_int("critical_state_samples"), 0);
  EXPECT_LT(std::abs(s.attribute_double("energy_residual")), 0.01);
  EXPECT_GE(s.attribute_double("mu_s"), -0.1);
  EXPECT_LT(s.attribute_double("mu_s"), 3.0);
  expect_all_finite(r);
}

// The finiteness walk itself: it finds a NaN written into a copy of a good file.
TEST(Extremes, TheFiniteWalkFindsANaN) {
  const CaseRun r = run_case("walk", {}, {"--stop-after-steps", "50"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_TRUE(walk_file(r.dir / "run.h5").bad.empty());
  const auto copy = r.dir / "copy.h5";
  std::filesystem::copy_file(r.dir / "run.h5", copy);
  {
    const hid_t id = H5Fopen(copy.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    const io::Hdf5Object file(id, H5Fclose, "copy.h5");
    file.open_group("summary").set_attribute("mu_s", std::nan(""));
  }
  const Walk w = walk_file(copy);
  ASSERT_EQ(w.bad.size(), 1u);
  EXPECT_EQ(w.bad.front(), "/summary@mu_s");
}

// Material edges that run: the audit closes, the figures are finite and sane.
TEST(Extremes, FrictionStiffnessAndDampingEdgesFinishWithTheAuditClosed) {
  const std::vector<std::pair<std::string, std::vector<std::string>>> cases = {
      {"mu_0", {"Material/Friction coefficient=0"}},
      {"mu_100", {"Material/Friction coefficient=100"}},
      {"kt_0.01", {"Material/Tangential stiffness=0.01"}},
      {"kt_1", {"Material/Tangential stiffness=1"}},
      {"no_damping",
       {"Material/Normal damping=0", "Material/Tangential damping=0", "Material/Body viscosity=0",
        "Protocol/Preparation viscosity=0"}},
      {"equal_radii", {"Cell/Minimum radius factor=1", "Cell/Maximum radius factor=1"}},
      {"hard_contacts", {"Loading/Pressure=1e-6"}},
      {"heavy_plate", {"Loading/Plate mass=1e4"}},
      {"nonrotating_mu_8", {"Material/Rotation=false", "Material/Friction coefficient=8"}}};
  for (const auto& [name, settings] : cases) {
    SCOPED_TRACE(name);
    expect_finished_with_the_audit_closed(run_case(name, settings));
  }
}

// validate() refuses a time step at the limit it prints, and beyond.
TEST(Extremes, TimeStepAtAndBeyondTheLimitIsRefused) {
  for (const double factor : {1.0, 2.0}) {
    const CaseRun r = run_case("dt_refused", {"Integration/Time step=" + number(factor * time_step_limit)});
    EXPECT_EQ(r.code, 2) << factor;
    EXPECT_TRUE(has(r.err, "'Time step' = ")) << r.err;
    EXPECT_TRUE(has(r.err, "must be in (0, 1.2533141373155")) << r.err;  // every digit: the printed value is refused
    EXPECT_FALSE(std::filesystem::exists(r.dir / "run.h5"));
  }
}

// Below the limit but far above an accurate step: the run either finishes with the
// audit closed or says it is not to be trusted; here the audit fails.
TEST(Extremes, TimeStepsJustBelowTheLimitEndUnreliableOrUnstable) {
  for (const double factor : {0.75, 0.99}) {
    const CaseRun r = run_case("dt_below", {"Integration/Time step=" + number(factor * time_step_limit)});
    EXPECT_EQ(r.code, 3) << factor << r.err;
    EXPECT_TRUE(r.status.rfind("unreliable: the energy audit", 0) == 0 || r.status.rfind("unstable: ", 0) == 0)
        << r.status;
    expect_all_finite(r);
  }
}

// γn = 1e5: the plate coupling's dashpot threw the disks apart in a few steps, and the
// neighbour grid over their spread once took all the memory (std::bad_alloc, exit 1;
// with 'Plate mass' = 1e-6, 7 GB before the positions overflowed). Validation now
// refuses the dashpot beyond its stable step; the grid's own guard is tested below.
TEST(Extremes, RunawayDashpotIsRefusedBeforeItRuns) {
  const CaseRun r = run_case("runaway", {"Material/Normal damping=1e5", "Material/Tangential damping=1e5"});
  EXPECT_EQ(r.code, 2) << r.err;
  EXPECT_TRUE(has(r.err, "'Normal damping' = 100000")) << r.err;
  EXPECT_TRUE(has(r.err, "must keep its rate x 'Time step' below")) << r.err;
  EXPECT_FALSE(std::filesystem::exists(r.dir / "run.h5"));
}

// The guard itself, without a scene (validation may one day refuse the scenes above): a
// list over disks spread as no packing is refuses to lay its grid; the loosest packing
// builds.
TEST(Extremes, NeighbourGridRefusesASpreadThatNoPackingHas) {
  const double L = 24;
  auto column = [&](double top) {
    dem::Particles p;
    for (int i = 0; i < 100; ++i) p.add(0.24 * i, 2 + (top - 4) * i / 99.0, 1.0, 1.0, dem::DiskKind::free);
    p.free_count = 100;
    return p;
  };
  dem::NeighborList list;
  // Solid fraction 0.01 for 100 unit disks on L = 24: a column 1309 high.
  EXPECT_NO_THROW(list.build(column(100 * std::acos(-1.0) / (0.01 * L)), dem::PeriodicCell{L}));
  try {
    list.build(column(1e12), dem::PeriodicCell{L});
    ADD_FAILURE() << "no throw";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(std::string(e.what()).find("cells of the neighbour grid per disk") != std::string::npos) << e.what();
  }
}

// Validation names the explicit term beyond its stable time step, and the value that
// would be stable, instead of a run that blows up blaming the contacts' softness.
TEST(Extremes, ExplicitTermsBeyondTheirLimitAreRefusedByName) {
  const std::vector<std::pair<std::vector<std::string>, std::string>> cases = {
      {{"Material/Normal damping=100"}, "'Normal damping' = 100"},
      {{"Loading/Plate mass=1e-6"}, "raise 'Plate mass' to above"},
      {{"Protocol/Preparation viscosity=30"}, "'Preparation viscosity' = 30"},
      {{"Material/Body viscosity=100"}, "'Body viscosity' = 100"}};
  for (const auto& [settings, named] : cases) {
    SCOPED_TRACE(settings.front());
    const CaseRun r = run_case("explicit", settings);
    EXPECT_EQ(r.code, 2) << r.err;
    EXPECT_TRUE(has(r.err, named)) << r.err;
    EXPECT_TRUE(has(r.err, "which velocity Verlet integrates explicitly")) << r.err;
    EXPECT_FALSE(std::filesystem::exists(r.dir / "run.h5"));
  }
  // The heaviest viscosity that stays below its limit still runs (2 γ dt < 2 at dt = 0.05).
  const CaseRun heavy = run_case("explicit_ok", {"Material/Body viscosity=1"});
  EXPECT_NE(heavy.code, 2) << heavy.err;
}

// Soft contacts under a large load: the overlap check stops the run in the compression,
// and names no explicit term (none is beyond its limit).
TEST(Extremes, SoftContactsStopOnTheOverlapLimit) {
  const CaseRun r = run_case("soft", {"Loading/Pressure=0.05"});
  expect_unstable(r);
  EXPECT_TRUE(has(r.err, "beyond 'Maximum overlap fraction' = 0.3")) << r.err;
  EXPECT_FALSE(has(r.err, "Likely cause")) << r.err;
}

// Too few disks to keep the plates' disks apart (pairs of plate disks exert no force):
// the run finishes, but says it is not a granular layer.
TEST(Extremes, ALayerTooThinIsWarnedAbout) {
  const CaseRun thin = run_case("thin", {"Cell/Number of disks=10"});
  ASSERT_EQ(thin.code, 0) << thin.err;
  EXPECT_TRUE(has(thin.out, "warning: the layer between the plates' disks is")) << thin.out;
  EXPECT_TRUE(has(thin.out, "it is not a granular layer")) << thin.out;
  expect_all_finite(thin);
  const CaseRun normal = run_case("not_thin", {});
  ASSERT_EQ(normal.code, 0) << normal.err;
  EXPECT_EQ(normal.status, "finished");
  EXPECT_FALSE(has(normal.out, "not a granular layer")) << normal.out;
}

// 10^6 disks on the small cell: the packing is made, the run starts and stops cleanly
// after a few steps, in well under 2 GB.
TEST(Extremes, AMillionDisksStartAndStopCleanly) {
  const CaseRun r = run_case("million", {"Cell/Number of disks=1000000"}, {"--stop-after-steps", "3"});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(r.status, "running");
  EXPECT_TRUE(has(r.out, "1000000 free disks")) << r.out;
  expect_all_finite(r);
  std::ifstream status("/proc/self/status");
  std::string line;
  bool measured = false;
  while (std::getline(status, line)) {
    if (line.rfind("VmHWM:", 0) != 0) continue;
    measured = true;
    EXPECT_LT(std::stol(line.substr(6)), 2L << 20) << line;  // kB
  }
  EXPECT_TRUE(measured);
}

}  // namespace
}  // namespace gouge::testing
