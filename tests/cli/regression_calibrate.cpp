// `gouge calibrate` end to end on a small DEM run (400 disks, L = 40, shear strain 0.6,
// 50 snapshots per unit strain) and its fields: the outputs are written and consistent,
// and each bad input is refused by name with nothing written (docs/coupling.md,
// "gouge calibrate"). Registered WHOLE: the run is made once for all cases.
#include <gtest/gtest.h>

#include <algorithm>

#include <hdf5.h>

#include <cmath>
#include <fstream>

#include "apps/calibrate_command.hpp"
#include "apps/cg_command.hpp"
#include "cli_helpers.hpp"
#include "io/hdf5_file.hpp"
#if GOUGE_TEST_FE_SCENE
#include <deal.II/base/parameter_handler.h>

#include "continuum/shear_layer_parameters.hpp"
#endif

namespace gouge::testing {
namespace {
namespace fs = std::filesystem;

CommandResult run(int (*main)(int, char**), const std::string& name, const std::vector<std::string>& args) {
  std::vector<std::string> storage{name};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = main(static_cast<int>(storage.size()), argv.data());
  return {code, ::testing::internal::GetCapturedStdout(), ::testing::internal::GetCapturedStderr()};
}

CommandResult calibrate(const std::vector<std::string>& args) { return run(apps::calibrate_main, "calibrate", args); }

// Replaces a string or double attribute of an HDF5 object in place.
void set_attribute(const fs::path& file, const std::string& object, const std::string& name, const std::string& value) {
  const hid_t f = H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
  const hid_t o = H5Oopen(f, object.c_str(), H5P_DEFAULT);
  H5Adelete(o, name.c_str());
  H5Oclose(o);
  H5Fclose(f);
  const io::Hdf5Object file_object = io::Hdf5Object(H5Fopen(file.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "");
  const io::Hdf5Object target = object == "/" ? io::Hdf5Object() : file_object.open_group(object);
  const io::Hdf5Object& where = object == "/" ? file_object : target;
  char* end = nullptr;
  const double number = std::strtod(value.c_str(), &end);
  if (end && *end == '\0' && !value.empty())
    where.set_attribute(name, number);
  else
    where.set_attribute(name, value);
}

class Calibrate : public ::testing::Test {
 protected:
  static fs::path dir, run_file, fields, fields_no_noise;
  static void SetUpTestSuite() {
    dir = fresh_directory("calibrate");
    const CommandResult dem = run_dem(
        {(source_dir() / "examples" / "shear_cell_quick.prm").string(), "--output", (dir / "dem").string(), "--set",
         "Cell/Number of disks=400", "--set", "Cell/Cell length=40", "--set", "Protocol/Shear strain=0.6", "--set",
         "Output/Snapshots per unit strain=50", "--set", "Output/VTK=false", "--set", "Output/Progress interval=0"});
    ASSERT_EQ(dem.code, 0) << dem.err;
    run_file = dir / "dem" / "run.h5";
    const CommandResult cg = run(apps::cg_main, "cg",
                                 {run_file.string(), "--strain-window", "0.3:1", "--no-vtk", "--no-snapshots",
                                  "--bootstrap", "100", "--quiet", "--output", (dir / "cg").string()});
    ASSERT_EQ(cg.code, 0) << cg.err;
    fields = dir / "cg" / "fields.h5";
    const CommandResult bare = run(apps::cg_main, "cg",
                                   {run_file.string(), "--strain-window", "0.3:1", "--no-vtk", "--no-snapshots",
                                    "--bootstrap", "0", "--quiet", "--output", (dir / "cg0").string()});
    ASSERT_EQ(bare.code, 0) << bare.err;
    fields_no_noise = dir / "cg0" / "fields.h5";
  }
  // A bad input: exit 2, the message names `what`, and no output folder appears.
  static void refused(const std::vector<std::string>& args, const std::string& what, const std::string& name) {
    const fs::path out = dir / ("refused_" + name);
    std::vector<std::string> a = args;
    a.insert(a.end(), {"--output", out.string(), "--profile-points", "0"});
    const CommandResult r = calibrate(a);
    EXPECT_EQ(r.code, 2) << name << ": " << r.err;
    EXPECT_NE(r.err.find(what), std::string::npos) << name << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << name;
  }
};
fs::path Calibrate::dir, Calibrate::run_file, Calibrate::fields, Calibrate::fields_no_noise;

TEST_F(Calibrate, WritesTheCalibrationAndAnFeScene) {
  const fs::path out = dir / "calibration";
  // One law (the law choice is the next case's): this case is about what a calibration
  // writes, and the three laws with their profiles cost three times the time.
  const CommandResult r = calibrate({run_file.string(), fields.string(), "--output", out.string(), "--profile-points",
                                     "3", "--cells", "8", "--law", "constant"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  EXPECT_NE(r.out.find("joint fit (converged)"), std::string::npos) << r.out;
  const io::Hdf5Object f = io::open_file_read(out / "calibration.h5");
  EXPECT_EQ(f.attribute_string("format"), "gouge-calibration 1");
  EXPECT_EQ(f.attribute_int("converged"), 1);
  EXPECT_EQ(f.attribute_string("run_hash").size(), 16u);
  // The run's identity, carried into calibration.h5 and into the scene for gouge fe.
  const std::string id = io::open_file_read(run_file).attribute_string("run_id");
  EXPECT_EQ(id.size(), 32u);
  EXPECT_EQ(f.attribute_string("run_id"), id);
  // Every parameter is either fitted with an error or held with its reason; the
  // calibrated column's μ* lies near the run's μ_s.
  for (const char* name : {"shear_modulus", "poisson_ratio", "coupling_modulus", "internal_length", "friction_angle",
                           "residual_friction_angle", "friction_hardening", "dilatancy_angle"}) {
    const io::Hdf5Object p = f.open_group(std::string("parameters/") + name);
    if (p.attribute_int("fitted"))
      EXPECT_TRUE(std::isfinite(p.attribute_double("error"))) << name;
    else
      EXPECT_NE(p.attribute_string("note").find("held"), std::string::npos)
          << name << ": " << p.attribute_string("note");
  }
  const double angle = f.open_group("parameters/friction_angle").attribute_double("value");
  EXPECT_GT(angle, 5);
  EXPECT_LT(angle, 45);
  const auto model_mu = f.open_group("model").read<double>("mu");
  const double mu_s = io::open_file_read(run_file).open_group("summary").attribute_double("mu_s");
  EXPECT_NEAR(model_mu.back(), mu_s, 0.15 * mu_s) << "the calibrated column's μ* at the end against μ_s";
  // The profile likelihood was computed for the internal length: the grid of 3, the
  // fit's own value and the refits that resolve each crossing of the level, in order.
  const io::Hdf5Object length = f.open_group("parameters/internal_length");
  const auto profile_chi2 = length.read<double>("profile_chi2"), profile_values = length.read<double>("profile_values");
  EXPECT_GE(profile_chi2.size(), 4u);
  EXPECT_EQ(profile_chi2.size(), profile_values.size());
  // The plates' rotation condition the data chose: the one with the lower χ² from the
  // same start, written into the scene.
  const double chi2_fixed = f.attribute_double("chi2_rotation_fixed"),
               chi2_free = f.attribute_double("chi2_rotation_free");
  ASSERT_TRUE(std::isfinite(chi2_fixed) && std::isfinite(chi2_free));
  const std::string rotation = f.attribute_string("plate_rotation");
  EXPECT_EQ(rotation, chi2_fixed <= chi2_free ? "fixed" : "free");
  // The calibrated scene passed the scene check before it was handed over: here only its
  // column check (the scene's load path through the column at the scene's resolution), not
  // `gouge fe` — calibrate_main runs in-process and set_fe_executable is never called.
  EXPECT_EQ(f.open_group("scene_check").attribute_int("passed"), 1);
  EXPECT_TRUE(std::is_sorted(profile_values.begin(), profile_values.end()));
  // calibrated.prm names the cell and the calibrated angle.
  std::ifstream prm(out / "calibrated.prm");
  const std::string text((std::istreambuf_iterator<char>(prm)), std::istreambuf_iterator<char>());
  EXPECT_NE(text.find("set Length            = 40"), std::string::npos) << text;
  EXPECT_NE(text.find("set Friction angle"), std::string::npos) << text;
  EXPECT_NE(text.find("set Source run id = " + id), std::string::npos) << text;
  EXPECT_NE(text.find("set Rotation at plates     = " + rotation), std::string::npos) << text;
#if GOUGE_TEST_FE_SCENE
  // ... and a mesh that resolves the calibrated length: gouge fe has no mesh warning for it.
  dealii::ParameterHandler handler;
  continuum::ShearLayerParameters scene;
  scene.add_parameters(handler);
  handler.parse_input((out / "calibrated.prm").string());
  for (const std::string& w : scene.warnings()) EXPECT_EQ(w.find("mesh too coarse"), std::string::npos) << w;
#endif
}

TEST_F(Calibrate, ComparesTheLawsAndKeepsTheLowestAic) {
  const fs::path out = dir / "laws";
  // --law all, the default; the plates' rotation given and the column capped, for time.
  const CommandResult r = calibrate({run_file.string(), fields.string(), "--output", out.string(), "--profile-points",
                                     "0", "--cells", "8", "--most-cells", "16", "--plate-rotation", "fixed"});
  ASSERT_EQ(r.code, 0) << r.err << r.out;
  const io::Hdf5Object f = io::open_file_read(out / "calibration.h5");
  // Every law compared: AIC = χ² + 2k, the chosen one has ΔAIC 0, the lowest AIC of those
  // fitted, its χ² is the calibration's, and the printout says which it is.
  const io::Hdf5Object laws = f.open_group("laws");
  EXPECT_EQ(laws.attribute_string("names"), "constant\ncritical-state\ncritical-state-softening");
  const auto aic = laws.read<double>("aic"), delta_aic = laws.read<double>("delta_aic");
  const auto chi2 = laws.read<double>("chi2"), fitted = laws.read<double>("fitted");
  ASSERT_EQ(aic.size(), 3u);
  ASSERT_EQ(chi2.size(), 3u);
  ASSERT_EQ(fitted.size(), 3u);
  EXPECT_TRUE(std::isfinite(aic[0])) << "the constant law fits every run";
  const std::string law = f.attribute_string("law");
  const std::vector<std::string> names = {"constant", "critical-state", "critical-state-softening"};
  bool chosen = false;
  for (std::size_t k = 0; k < 3; ++k) {
    if (names[k] == law) {
      chosen = true;
      EXPECT_EQ(delta_aic[k], 0.0) << names[k];
      EXPECT_EQ(chi2[k], f.attribute_double("chi2")) << names[k];
    }
    if (std::isfinite(aic[k])) {
      EXPECT_GE(delta_aic[k], 0.0) << names[k];
      EXPECT_NEAR(aic[k], chi2[k] + 2 * fitted[k], 1e-9 * std::abs(aic[k])) << names[k];
    }
  }
  EXPECT_TRUE(chosen) << law;
  EXPECT_NE(r.out.find(law + " "), std::string::npos) << r.out;
  // The packing's initial state, for the critical-state laws (coupling/initial_state.hpp): e at 41 levels of the gap
  // from the last snapshot before the shear, its mean the series' e0, held at the inner edge's value within 7 R0 of
  // each plate.
  const io::Hdf5Object data = f.open_group("data");
  const auto fraction = data.read<double>("initial_profile_fraction");
  const auto e = data.read<double>("initial_profile_void_ratio");
  ASSERT_EQ(fraction.size(), 41u) << data.attribute_string("initial_state");
  ASSERT_EQ(e.size(), 41u);
  EXPECT_TRUE(std::is_sorted(fraction.begin(), fraction.end()));
  double mean = 0;
  for (std::size_t k = 0; k + 1 < e.size(); ++k) mean += 0.5 * (e[k] + e[k + 1]) * (fraction[k + 1] - fraction[k]);
  EXPECT_NEAR(mean, data.attribute_double("initial_void_ratio"), 1e-9);
  const double held = 7.0 / data.attribute_double("initial_gap");
  for (std::size_t k = 0; k < e.size(); ++k) {
    if (fraction[k] < held) {
      EXPECT_EQ(e[k], e[0]) << k;
    }
    if (fraction[k] > 1 - held) {
      EXPECT_EQ(e[k], e.back()) << k;
    }
    EXPECT_GT(e[k], 0.05) << k;
    EXPECT_LT(e[k], 0.6) << k;
  }
  EXPECT_NE(r.out.find("<- chosen"), std::string::npos) << r.out;
}

TEST_F(Calibrate, AFitThatDoesNotConvergeStopsWithTheLastIterate) {
  const fs::path out = dir / "stopped";
  const CommandResult r = calibrate({run_file.string(), fields.string(), "--output", out.string(), "--max-iterations",
                                     "1", "--profile-points", "0", "--cells", "8", "--law", "constant"});
  EXPECT_EQ(r.code, 3) << r.err;
  EXPECT_NE(r.err.find("did not converge"), std::string::npos) << r.err;
  ASSERT_TRUE(fs::exists(out / "calibration.h5"));
  EXPECT_EQ(io::open_file_read(out / "calibration.h5").attribute_int("converged"), 0);
  EXPECT_TRUE(fs::exists(out / "calibrated.prm"));
}

TEST_F(Calibrate, RefusesBadInputByName) {
  refused({(dir / "missing.h5").string()}, "missing.h5", "missing");
  refused({fields.string()}, "gouge-dem-run", "not_a_run");
  refused({run_file.string(), fields_no_noise.string()}, "--bootstrap", "no_noise");
  refused({run_file.string(), (dir / "nothing.h5").string()}, "nothing.h5", "missing_fields");
  refused({run_file.string(), "--bounds", "friction_angle=30:10"}, "LO < HI", "reversed_bounds");
  refused({run_file.string(), "--hold", "friction_angle=95"}, "friction_angle", "held_outside");
  refused({run_file.string(), "--hold", "angle=30"}, "a parameter name", "unknown_name");
  // Values outside a parameter's physical range, named with the flag, the value and the range.
  refused({run_file.string(), "--bounds", "friction_angle=-90:1000"},
          "--bounds friction_angle -90:1000: outside "
          "the physical range (0, 90)",
          "bounds_unphysical");
  refused({run_file.string(), "--bounds", "poisson_ratio=0.1:0.6"}, "[0, 0.5)", "poisson_unphysical");
  refused({run_file.string(), "--bounds", "internal_length=0:2"}, "internal_length", "length_unphysical");
  refused({run_file.string(), "--hold", "friction_hardening=2"}, "(-inf, 0]", "hardening_unphysical");
  refused({run_file.string(), "--hold", "shear_modulus=-1"}, "--hold shear_modulus -1", "modulus_unphysical");
  refused({run_file.string(), "--plate-rotation", "spinning"}, "auto, fixed, free", "plate_rotation");
  refused({run_file.string(), "--shear-modulus", "tangent"}, "probe, secant, free", "shear_modulus_source");
  refused({run_file.string(), "--law", "cam-clay"}, "constant, critical-state, critical-state-softening, all", "law");
  refused({run_file.string(), "--most-cells", "1"}, "--most-cells", "most_cells_range");
  // A probe of a packing that moved while probed (as on 150 disks relaxed for 1500 time
  // units: G = -0.93): not a modulus, refused naming it and what lets the packing settle.
  {
    const fs::path unrelaxed = dir / "unrelaxed_probe.h5";
    fs::copy_file(run_file, unrelaxed);
    const io::Hdf5Object file(H5Fopen(unrelaxed.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, "");
    const io::Hdf5Object probe = file.create_group("probe");
    for (const auto& [name, value] : {std::pair{"shear_modulus", -0.93},
                                      {"shear_modulus_err", 0.18},
                                      {"constrained_modulus", 0.33},
                                      {"constrained_modulus_err", 2e-6},
                                      {"poisson_ratio", 0.87},
                                      {"poisson_ratio_err", 0.02}})
      probe.set_attribute(name, value);
  }
  refused({(dir / "unrelaxed_probe.h5").string()}, "G = -0.93", "unrelaxed_probe");
  refused({(dir / "unrelaxed_probe.h5").string()}, "Relaxation maximum time", "unrelaxed_probe_hint");
  refused({run_file.string(), "--bounds", "friction_angle=70:80"}, "exclude", "bounds_exclude");
  // Fields of another cell.
  const fs::path other = dir / "other_cell.h5";
  fs::copy_file(fields, other);
  set_attribute(other, "/", "cell_length", "30");
  refused({run_file.string(), other.string()}, "L = 40", "other_cell");
  // Fields of another run of the same cell (its id differs), or of no known run: exit 2
  // naming both files (docs/data-format.md, "Run identity").
  const fs::path foreign = dir / "foreign_run.h5";
  fs::copy_file(fields, foreign);
  set_attribute(foreign, "/", "run_id", "0123456789abcdef0123456789abcdef");
  refused({run_file.string(), foreign.string()}, "different runs", "foreign_run");
  refused({run_file.string(), foreign.string()}, foreign.string(), "foreign_run_named");
  const fs::path anonymous = dir / "anonymous.h5";
  fs::copy_file(fields, anonymous);
  set_attribute(anonymous, "/", "run_id", "");
  refused({run_file.string(), anonymous.string()}, "run_id", "no_run_id");
  // An unreadable fields file names its role; the missing-run message offers no option
  // that calibrate does not have.
  const fs::path garbage = dir / "garbage.h5";
  std::ofstream(garbage) << "not an HDF5 file";
  refused({run_file.string(), garbage.string()}, "FIELDS.h5 " + garbage.string(), "garbage_fields");
  refused({garbage.string()}, "RUN.h5 " + garbage.string(), "garbage_run");
  {
    const CommandResult r = calibrate({(dir / "missing.h5").string(), "--profile-points", "0"});
    EXPECT_EQ(r.code, 2);
    EXPECT_NE(r.err.find("RUN.h5"), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("--run"), std::string::npos) << r.err;
  }
  // An unfinished run.
  const fs::path unfinished = dir / "unfinished.h5";
  fs::copy_file(run_file, unfinished);
  set_attribute(unfinished, "summary", "status", "running");
  refused({unfinished.string()}, "finished", "unfinished");
}

}  // namespace
}  // namespace gouge::testing
