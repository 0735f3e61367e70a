#include "calibrate_command.hpp"

#include <fcntl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>

#include "command_line.hpp"
#include "coupling/calibration.hpp"
#include "continuum/fe_hdf5.hpp"
#include "coupling/calibration_output.hpp"
#include "coupling/initial_state.hpp"
#include "coupling/scene_check.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;
using namespace coupling;

std::string& fe_executable() {
  static std::string path;
  return path;
}

struct CalibrateOptions {
  fs::path output, scene_check_output;
  bool output_given = false, print_parameters = false, scene_check_output_given = false, verbose = true;
  CalibrationSettings settings;
  std::vector<Law> laws{all_laws.begin(), all_laws.end()};
  bool initial_profile = true;  // --initial-state profile
};

Parameter parameter_of(const std::string& flag, const std::string& name) {
  const auto p = parameter_named(name);
  if (!p) {
    std::string names;
    for (std::size_t i = 0; i < parameter_count; ++i) names += std::string(i ? ", " : "") + info(Parameter(i)).name;
    throw io::InputError("flag", flag, "'" + name + "'", "a parameter name: " + names);
  }
  return *p;
}

double physical(const std::string& flag, const Parameter p, const std::string& text, const double v) {
  const PhysicalRange& r = info(p).range;
  const bool above = r.lower_open ? v > r.lower : v >= r.lower;
  const bool below = r.upper_open ? v < r.upper : v <= r.upper;
  if (!(above && below)) {
    std::ostringstream range;
    range << "outside the physical range " << (r.lower_open ? "(" : "[") << r.lower << ", " << r.upper
          << (r.upper_open ? ")" : "]") << " of " << info(p).name << " (" << r.why << ")";
    throw io::InputError("flag", flag, text, range.str());
  }
  return v;
}

CommandLine command_line(CalibrateOptions& o) {
  CommandLine c;
  c.name = "calibrate";
  c.synopsis = {"RUN.h5 [FIELDS.h5 ...] [options] [--output DIR]", "--print-parameters"};
  c.description =
      "Identifies the Cosserat Drucker-Prager model of `gouge fe` from a DEM run: direct\n"
      "estimates (elastic probe, peak and residual mu*, dilation, skew stress), a joint fit of\n"
      "mu*(gamma), h(gamma) and the profiles of each FIELDS.h5 (gouge cg, with --bootstrap) with\n"
      "the 1D column of the same law in the loop, and identifiability (SVD, correlations,\n"
      "profile likelihood). Writes DIR/calibration.h5 and DIR/calibrated.prm (a `gouge fe`\n"
      "scene of the same cell) and prints the table. Method: docs/coupling.md.\n"
      "options (default in brackets):";
  c.positional = "RUN.h5 [FIELDS.h5 ...]";
  c.max_positionals = 64;
  CalibrationSettings& s = o.settings;
  c.options = {
      {"--output", "DIR", "output folder [the folder of RUN.h5, subfolder calibration]",
       [&o](const std::string& v) {
         o.output = v;
         o.output_given = true;
       }},
      {"--hold", "NAME=VALUE", "hold a parameter at a value (repeatable); names: --print-parameters",
       [&s](const std::string& v) {
         const auto [name, value] = split_pair("--hold", v, '=', "NAME=VALUE");
         const Parameter p = parameter_of("--hold", name);
         s.hold.emplace_back(
             p, physical("--hold " + name, p, value, parse_number("--hold " + name, value, -1e300, 1e300)));
       }},
      {"--bounds", "NAME=LO:HI", "bounds of a fitted parameter (repeatable) [docs/coupling.md]",
       [&s](const std::string& v) {
         const auto [name, range] = split_pair("--bounds", v, '=', "NAME=LO:HI");
         const auto [lo, hi] = split_pair("--bounds " + name, range, ':', "LO:HI");
         const Parameter p = parameter_of("--bounds", name);
         const double a = physical("--bounds " + name, p, range, parse_number("--bounds " + name, lo, -1e300, 1e300));
         const double b = physical("--bounds " + name, p, range, parse_number("--bounds " + name, hi, -1e300, 1e300));
         if (!(a < b)) throw io::InputError("flag", "--bounds " + name, range, "LO < HI");
         s.bounds.emplace_back(p, std::make_pair(a, b));
       }},
      {"--cells", "N", "least elements of the column, in [2, 512] [16]",
       [&s](const std::string& v) { s.cells = static_cast<unsigned int>(parse_integer("--cells", v, 2, 512)); }},
      {"--most-cells", "N",
       "most elements of the column, in [2, 1024] [64]: at the optimum the fit refits with the cells the "
       "resolution rule asks at the calibrated length (nodal spacing <= l_c/2), within [--cells, --most-cells]",
       [&s](const std::string& v) {
         s.most_cells = static_cast<unsigned int>(parse_integer("--most-cells", v, 2, 1024));
       }},
      {"--degree", "P", "polynomial degree of u and omega, in [1, 3] [2]",
       [&s](const std::string& v) { s.degree = static_cast<unsigned int>(parse_integer("--degree", v, 1, 3)); }},
      {"--steps", "N", "shear steps of the column, in [10, 100000] [one per 0.04 of strain]",
       [&s](const std::string& v) { s.steps = static_cast<unsigned int>(parse_integer("--steps", v, 10, 100000)); }},
      {"--max-iterations", "N", "iterations of the joint fit, in [1, 10000] [60]",
       [&s](const std::string& v) {
         s.max_iterations = static_cast<unsigned int>(parse_integer("--max-iterations", v, 1, 10000));
       }},
      {"--profile-points", "N", "points per profile-likelihood curve, 0 or in [3, 101] [9]",
       [&s](const std::string& v) {
         s.profile_points = static_cast<unsigned int>(parse_integer("--profile-points", v, 0, 101));
         if (s.profile_points > 0 && s.profile_points < 3)
           throw io::InputError("flag", "--profile-points", v, "0 (none) or 3 to 101");
       }},
      {"--identified-error", "R", "relative error above which a parameter is not identified and held, in (0, 10] [0.5]",
       [&s](const std::string& v) { s.identified_relative_error = parse_number("--identified-error", v, 1e-6, 10); }},
      {"--scene-check-output", "DIR",
       "where gouge fe runs calibrated.prm before it is handed over [DIR/scene_check]; its fe.h5\n"
       "is the calibrated scene's run",
       [&o](const std::string& v) {
         o.scene_check_output = v;
         o.scene_check_output_given = true;
       }},
      {"--plate-rotation", "auto|fixed|free",
       "the plates' rotation condition: omega = 0 at the plates, no couple there, or the one the\n"
       "data prefer (the lower chi2 of a fit from the same start) [auto]",
       [&s](const std::string& v) {
         if (v != "auto" && v != "fixed" && v != "free")
           throw io::InputError("flag", "--plate-rotation", v, "one of auto, fixed, free");
         s.plate_rotation = v;
       }},
      {"--shear-modulus", "probe|secant|free",
       "G: held at the elastic probe's small-strain value (fitted where the run has no probe), held\n"
       "at the secant of the loading curve, or fitted [probe]",
       [&s](const std::string& v) {
         if (v != "probe" && v != "secant" && v != "free")
           throw io::InputError("flag", "--shear-modulus", v, "one of probe, secant, free");
         s.shear_modulus = v;
       }},
      {"--law", "constant|critical-state|critical-state-softening|all",
       "the law fitted: constant dilatancy, the critical state (dilatancy from the void ratio's\n"
       "distance to the DEM's critical one), or that with a state-dependent strength too; all: each,\n"
       "the lowest AIC = chi2 + 2k chosen, every law's delta AIC printed and in calibration.h5 [all]",
       [&o](const std::string& v) {
         if (v == "all") {
           o.laws.assign(all_laws.begin(), all_laws.end());
         } else if (const auto law = law_named(v)) {
           o.laws = {*law};
         } else {
           throw io::InputError("flag", "--law", v, "one of constant, critical-state, critical-state-softening, all");
         }
       }},
      {"--initial-state", "profile|uniform",
       "the critical-state laws' initial void ratio: the DEM's packing across the gap (the solid\n"
       "fraction of its last snapshot before the shear) or its e0 everywhere [profile]",
       [&o](const std::string& v) {
         if (v != "profile" && v != "uniform")
           throw io::InputError("flag", "--initial-state", v, "one of profile, uniform");
         o.initial_profile = v == "profile";
       }},
      {"--quiet", "", "no progress lines or table", [&o](const std::string&) { o.verbose = false; }},
  };
  add_print_parameters(c, o.print_parameters);
  return c;
}

void print_parameters(std::ostream& out) {
  out << "# gouge calibrate: the parameters it identifies: name, the gouge fe entry it sets, unit, and its\n"
         "# default bounds (--bounds NAME=LO:HI replaces them, --hold NAME=VALUE fixes it)\n";
  for (std::size_t i = 0; i < parameter_count; ++i) {
    const ParameterInfo& p = info(Parameter(i));
    out << p.name << "  '" << p.entry << "'  [" << p.unit << "]\n    bounds " << default_bound_rule(p.id) << "\n";
  }
}

// calibrated.prm through `gouge fe` in `dir` (a child process: the FE model initialises
// MPI and PETSc for its own lifetime), its output in dir/fe.log.
SceneTry run_fe(const std::string& scene, const fs::path& dir) {
  SceneTry t;
  if (fe_executable().empty()) {
    t.message = "this gouge has no FE model";
    return t;
  }
  fs::create_directories(dir);
  const fs::path prm = dir / "calibrated.prm", log = dir / "fe.log";
  io::write_text_atomically(prm, scene);
  // Everything the child needs is made before the fork: after it, only system calls.
  const std::string exe = fe_executable(), out = dir.string(), path = prm.string(), log_path = log.string();
  const pid_t child = fork();
  if (child < 0) throw std::runtime_error("cannot start gouge fe (fork failed)");
  if (child == 0) {
    const int fd = ::open(log_path.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    if (fd >= 0) {
      dup2(fd, STDOUT_FILENO);
      dup2(fd, STDERR_FILENO);
      close(fd);
    }
    execl(exe.c_str(), exe.c_str(), "fe", path.c_str(), "--output", out.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  while (waitpid(child, &status, 0) < 0)
    if (errno != EINTR) throw std::runtime_error("cannot wait for gouge fe");
  const int code = WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  t.ran = true;
  t.completed = code == exit_done;
  if (code != exit_done && code != exit_stopped)
    throw std::runtime_error("gouge fe of the calibrated scene failed (exit " + std::to_string(code) + "; " +
                             log.string() + ")");
  try {
    const continuum::FeFileContent fe = continuum::read_fe_file((dir / "fe.h5").string());
    if (fe.steps.size() >= 2) {
      // The FE's strain, as compare reads it: the top's displacement over the layer
      // under p0 (its pressure step's height).
      const double loaded = fe.height + fe.steps.front().top_displacement_y;
      t.strain_reached = fe.steps.back().top_displacement / loaded;
    }
    t.message = fe.status;
  } catch (const std::exception& e) {
    t.completed = false;
    t.message = std::string("its fe.h5 cannot be read: ") + e.what();
  }
  return t;
}

int calibrate(const std::vector<std::string>& inputs, CalibrateOptions& o, const std::string& command_text) {
  const fs::path run_file = inputs.front();
  const std::vector<std::string> fields(inputs.begin() + 1, inputs.end());
  const DemRun run = read_input("RUN.h5", run_file.string(), [](const std::string& p) { return load_dem_run(p); });
  if (run.status != "finished")
    throw io::InputError("file", "RUN.h5", run_file.string(),
                         "a finished run (its status is '" + run.status + "': calibrate from a finished run)");
  if (run.probe &&
      !(run.probe->shear_modulus > 0 && run.probe->constrained_modulus > 4.0 / 3.0 * run.probe->shear_modulus)) {
    std::ostringstream why;
    why << "a run whose elastic probe measured moduli (its /probe has G = " << run.probe->shear_modulus
        << " and M = " << run.probe->constrained_modulus << "; an elastic packing has G > 0 and M > 4G/3, i.e. nu in "
        << "(-1, 0.5): the packing was not at rest when probed; rerun gouge dem with a longer 'Protocol/Relaxation "
        << "maximum time')";
    throw io::InputError("file", "RUN.h5", run_file.string(), why.str());
  }
  CalibrationData data = calibration_data(run, fields);
  // The packing's own initial state, for the laws that have one (a run without snapshots
  // before its shear, or without the void ratio, keeps e0 everywhere, and says so).
  const bool state_laws = std::any_of(o.laws.begin(), o.laws.end(), [](const Law l) { return l != Law::constant; });
  if (o.initial_profile && state_laws && std::isfinite(data.initial_void_ratio)) {
    try {
      const InitialState initial = initial_state(run_file, run);
      data.initial_void_ratio_profile = initial.profile;
      data.initial_state_source = initial.source;
    } catch (const io::InputError& e) {
      data.initial_state_source = std::string("uniform e0: no profile (") + e.what() + ")";
    }
    if (o.verbose) std::cout << "calibrate: initial state: " << data.initial_state_source << "\n";
  }
  if (!o.output_given) o.output = run_file.parent_path() / "calibration";
  if (o.verbose) o.settings.progress = [](const std::string& line) { std::cout << "calibrate: " << line << std::endl; };
  CalibrationResult result = calibrate_laws(data, o.settings, o.laws);
  o.settings.law = result.law;  // the scene check and the files: the chosen law's
  fs::create_directories(o.output);
  // The scene is handed over only if it runs through the calibration's window.
  if (!o.scene_check_output_given) o.scene_check_output = o.output / "scene_check";
  const SceneCheck check = check_scene(data, o.settings, result,
                                       [&](const std::string& text) { return run_fe(text, o.scene_check_output); });
  if (o.verbose)
    for (const std::string& a : check.attempts) std::cout << "calibrate: scene check: " << a << "\n";
  if (!check.passed) result.failures.push_back(check.reason);
  write_calibration_file(o.output / "calibration.h5", {run_file.string(), command_text, fields}, data, o.settings,
                         result, check);
  const std::string scene = calibrated_scene(data, o.settings, result, check.load);
  io::write_text_atomically(o.output / "calibrated.prm", scene);
  if (o.verbose) {
    print_calibration_table(std::cout, result);
    std::cout << "calibrate: wrote " << (o.output / "calibration.h5").string() << " and "
              << (o.output / "calibrated.prm").string() << "\n"
              << "calibrate: plot: /usr/bin/python3 scripts/plot_calibration.py "
              << (o.output / "calibration.h5").string() << "\n";
  }
  if (!result.converged)
    throw StoppedError("the joint fit did not converge (" + result.message +
                       "); the last iterate is in calibration.h5 and calibrated.prm");
  if (!result.failures.empty()) {
    std::string why;
    for (const std::string& f : result.failures) why += (why.empty() ? "" : "; ") + f;
    throw StoppedError("a failed fit: " + why + " (calibration.h5 and calibrated.prm hold it for inspection)");
  }
  return exit_done;
}
}  // namespace

void set_fe_executable(const std::string& path) { fe_executable() = path; }

int calibrate_main(int argc, char** argv) {
  coupling::quiet_solver_log();
  CalibrateOptions o;
  CommandLine c = command_line(o);
  return run_main(
      c, argc, argv, o.print_parameters, [] { print_parameters(std::cout); },
      [&](const std::string&) { return calibrate(c.positionals, o, c.text); }, std::cout, std::cerr);
}

}  // namespace gouge::apps
