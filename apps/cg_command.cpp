#include "cg_command.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "homogenization/profile_csv.hpp"
#include "homogenization/run_input.hpp"
#ifdef GOUGE_WITH_VTK
#include "homogenization/fields_vtk.hpp"
#endif

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;
using namespace homogenization;

// Unbounded: the library checks the ranges that depend on the run.
constexpr double lowest = std::numeric_limits<double>::lowest(), highest = std::numeric_limits<double>::max();
constexpr long long any_min = std::numeric_limits<long long>::min(), any_max = std::numeric_limits<long long>::max();

struct CgOptions {
  fs::path output;
  bool output_given = false, vtk = true, quiet = false, print_parameters = false;
  CoarseGrainOptions cg;
};

// The flag of each CoarseGrainOptions field the library names in its errors.
const std::map<std::string, std::string> flag_of_field = {
    {"width", "--width"},   {"gaussian_cutoff", "--cutoff"},      {"nx", "--grid NX"},
    {"ny", "--grid NY"},    {"profile_bins", "--profile-bins"},   {"y_range", "--y-range"},
    {"window", "--window"}, {"strain_window", "--strain-window"}, {"fields", "--fields"},
};

// A library error in the words of the command line.
io::InputError as_flag_error(const io::InputError& e) {
  if (e.kind() != "option") return e;
  const auto flag = flag_of_field.find(e.name());
  if (flag == flag_of_field.end()) return e;
  return io::InputError("flag", flag->second, e.value(), e.allowed());
}

// The groups from field_groups, so that the help cannot miss one.
std::string fields_help() {
  std::string help = "only these fields, comma-separated: field names, all, or the groups";
  std::size_t column = help.size();
  for (const FieldGroup& g : field_groups) {
    if (column + g.name.size() + 2 > 64) {
      help += "\n";
      column = 0;
    } else {
      help += " ";
      ++column;
    }
    help += g.name;
    help += ',';
    column += g.name.size() + 1;
  }
  help.back() = ' ';
  return help + "(docs/homogenization.md) [all]";
}

CommandLine command_line(CgOptions& o) {
  CommandLine c;
  c.name = "cg";
  c.synopsis = {"RUN.h5 [options] [--output DIR]", "--print-parameters"};
  c.description =
      "Coarse-grains the snapshots of a DEM run (kernel x grid x time window) and writes\n"
      "DIR/fields.h5 (2D grid periodic in x, profile across the layer, per snapshot and\n"
      "time-averaged), DIR/profiles.csv and, with VTK, DIR/fields.pvd over DIR/vtk/*.vti and\n"
      "DIR/fields_mean.vti. Fields and formulas: docs/homogenization.md.\n"
      "options (default in brackets):";
  c.positional = "run file";
  auto& cg = o.cg;
  c.options = {
      {"--kernel", "K", "gaussian | lucy | heaviside [gaussian]",
       [&cg](const std::string& v) {
         try {
           cg.kernel = parse_kernel_type(v);
         } catch (const std::invalid_argument&) {
           throw io::InputError("flag", "--kernel", "'" + v + "'", "not a kernel: allowed gaussian, lucy, heaviside");
         }
       }},
      {"--width", "W",
       "kernel standard deviation w, > 0.1 x mean radius and with\n"
       "support below L/2 [mean radius of the free disks]",
       [&cg](const std::string& v) {
         cg.width = parse_number("--width", v, lowest, highest);
         if (!(cg.width > 0)) throw io::InputError("flag", "--width", v, "out of range: the width must be > 0");
       }},
      {"--cutoff", "K", "Gaussian cut off at K w, K in [2, 6] [3]",
       [&cg](const std::string& v) { cg.gaussian_cutoff = parse_number("--cutoff", v, lowest, highest); }},
      {"--grid", "NXxNY",
       "2D grid nodes, each in [1, 4096]; w must be >= half the\n"
       "spacing [spacing <= w/2]",
       [&cg](const std::string& v) {
         const auto [nx, ny] = split_pair("--grid", v, 'x', "NXxNY, e.g. 100x50");
         const long long x = parse_integer("--grid NX", nx, any_min, any_max);
         const long long y = parse_integer("--grid NY", ny, any_min, any_max);
         if (x < 1 || x > 4096 || y < 1 || y > 4096)
           throw io::InputError("flag", "--grid", v, "out of range: NX and NY must each be in [1, 4096]");
         cg.nx = static_cast<int>(x);
         cg.ny = static_cast<int>(y);
       }},
      {"--profile-bins", "N", "bins across the layer, in [1, 100000] [bin <= w/4]",
       [&cg](const std::string& v) {
         cg.profile_bins = static_cast<int>(parse_integer("--profile-bins", v, 1, 100000));
       }},
      {"--window", "FIRST:LAST", "snapshot indices (inclusive; LAST may be empty = to the end)",
       [&cg](const std::string& v) {
         const auto [f, l] = split_pair("--window", v, ':', "FIRST:LAST (snapshot indices)");
         cg.window.kind = TimeWindow::Kind::indices;
         cg.window.first = static_cast<long>(parse_integer("--window FIRST", f, 0, any_max));
         cg.window.last = l.empty() ? -1 : static_cast<long>(parse_integer("--window LAST", l, 0, any_max));
         if (!l.empty() && cg.window.last < cg.window.first)
           throw io::InputError("flag", "--window", v, "empty (FIRST must not exceed LAST)");
       }},
      {"--strain-window", "A:B",
       "shear-stage snapshots with A <= strain <= B\n"
       "[window: shear-stage snapshots of the critical state]",
       [&cg](const std::string& v) {
         const auto [lo, hi] = split_pair("--strain-window", v, ':', "A:B (shear strains)");
         cg.window.kind = TimeWindow::Kind::strain;
         cg.window.strain_lo = parse_number("--strain-window A", lo, lowest, highest);
         cg.window.strain_hi = parse_number("--strain-window B", hi, lowest, highest);
         if (cg.window.strain_hi < cg.window.strain_lo)
           throw io::InputError("flag", "--strain-window", v, "empty: A must not exceed B");
       }},
      {"--y-range", "LO:HI", "layer extent [the disks' extent over the window +- support]",
       [&cg](const std::string& v) {
         const auto [lo, hi] = split_pair("--y-range", v, ':', "LO:HI");
         cg.y_range_given = true;
         cg.y_lo = parse_number("--y-range LO", lo, lowest, highest);
         cg.y_hi = parse_number("--y-range HI", hi, lowest, highest);
         if (!(cg.y_hi > cg.y_lo)) throw io::InputError("flag", "--y-range", v, "empty: LO must be below HI");
       }},
      {"--bootstrap", "N",
       "block-bootstrap replicates for the profiles' errors, in [0, 100000]\n"
       "(0: none; needs 2 snapshots) [200]",
       [&cg](const std::string& v) {
         cg.bootstrap_replicates = static_cast<std::size_t>(parse_integer("--bootstrap", v, 0, 100000));
       }},
      {"--fields", "LIST", fields_help(),
       [&cg](const std::string& v) {
         try {
           cg.fields = parse_field_list(v);
         } catch (const io::InputError& e) {
           throw as_flag_error(e);
         }
       }},
      {"--no-snapshots", "", "only the time average (no per-snapshot fields / .vti)",
       [&cg](const std::string&) { cg.per_snapshot = false; }},
      {"--no-vtk", "", "no .vti / .pvd output", [&o](const std::string&) { o.vtk = false; }},
      {"--output", "DIR", "output folder [the folder of RUN.h5, subfolder cg]",
       [&o](const std::string& v) {
         o.output = v;
         o.output_given = true;
       }},
      {"--quiet", "", "no summary or progress line", [&o](const std::string&) { o.quiet = true; }},
  };
  add_print_parameters(c, o.print_parameters);
  return c;
}

void print_parameters(std::ostream& out) {
  out << "# gouge cg options: name, default, allowed range\n"
         "--kernel        gaussian        gaussian | lucy | heaviside\n"
         "--width         mean radius     [0.1 x mean radius, support < L/2], and >= half the grid spacing and\n"
         "                                half the profile bin\n"
         "--cutoff        3               [2, 6] (Gaussian only; support = cutoff x width)\n"
         "--grid          auto            NXxNY, each in [1, 4096]; auto: spacing <= width/2\n"
         "--profile-bins  auto            [1, 100000]; auto: bin <= width/4\n"
         "--window        (critical)      FIRST:LAST snapshot indices, inclusive, within the run's snapshots\n"
         "--strain-window (critical)      A:B shear strain, A <= B; default window: shear-stage snapshots at\n"
         "                                strain >= /summary@critical_state_start_strain (all shear snapshots\n"
         "                                when the run has no critical state)\n"
         "--y-range       auto            LO:HI, LO < HI; auto: extent of the disks over the window +- support\n"
         "--bootstrap     200             [0, 100000] replicates (0: no /profile_error); 2 or more snapshots\n"
         "--fields        all             comma-separated field names (the datasets of fields.h5), all, or\n"
         "                                the groups (each the fields of field_table from .. to):\n";
  for (const FieldGroup& g : field_groups)
    out << "                                  " << g.name << " = " << field_name(g.first) << " .. "
        << field_name(g.last) << "\n";
  out << "--no-snapshots  off             per-snapshot fields are written by default\n"
         "--no-vtk        off             .vti/.pvd written by default when built with VTK\n"
         "--output        RUN_DIR/cg      any folder (created)\n";
}

// The field with the fewest bootstrap blocks among those users read first, or among
// all computed when none of those is.
Field fewest_blocks(const ProfileNoise& n) {
  std::vector<Field> candidates;
  for (const Field f : {Field::velocity_x, Field::spin, Field::cosserat_rotation, Field::stress_yx, Field::stress_yy})
    if (n.fields[static_cast<std::size_t>(f)]) candidates.push_back(f);
  for (std::size_t f = 0; f < field_count && candidates.empty(); ++f)
    if (n.fields[f]) candidates.push_back(static_cast<Field>(f));
  Field worst = candidates.front();
  for (const Field f : candidates)
    if (n.blocks(f) < n.blocks(worst)) worst = f;
  return worst;
}

int coarse_grain_run(const fs::path& run_file, CgOptions& o, const std::string& command_text) {
  using Clock = std::chrono::steady_clock;
  if (!fs::exists(run_file)) throw io::InputError("no such file: " + run_file.string());
  if (!o.output_given) o.output = run_file.parent_path() / "cg";
  const auto start = Clock::now();
  RunInput run = read_run_input(run_file, needs_contacts(o.cg.fields));
  if (!run.density_recorded && !o.quiet)
    std::cerr << "gouge cg: warning: " << run_file.string()
              << " does not record the density (Material/Density, /timeseries@density); assuming the DEM default 1\n";
  auto last_report = start;
  o.cg.progress = [&](std::size_t done, std::size_t total) {
    const auto now = Clock::now();
    const double elapsed = std::chrono::duration<double>(now - start).count();
    if (o.quiet || elapsed < 2.0 || std::chrono::duration<double>(now - last_report).count() < 2.0) return;
    last_report = now;
    const double eta = elapsed / static_cast<double>(done) * static_cast<double>(total - done);
    std::fprintf(stderr, "gouge cg: snapshot %zu/%zu, %.0f s elapsed, about %.0f s to go\n", done, total, elapsed, eta);
  };
  CoarseGrainResult r;
  try {
    r = coarse_grain(run, o.cg);
  } catch (const io::InputError& e) {
    throw as_flag_error(e);
  }
  run.snapshots.clear();
  fs::create_directories(o.output);
  write_fields_file(o.output / "fields.h5", r, fs::absolute(run_file).string(), run.run_id, command_text);
  write_profile_csv(o.output / "profiles.csv", r.profile, r.profile_mean, r.fields);
#ifdef GOUGE_WITH_VTK
  if (o.vtk) write_vtk_series(o.output, r);
#endif
  const double seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (!o.quiet) {
    std::printf("gouge cg: %zu snapshots (%s), kernel %s, width %.4g (support %.4g), grid %dx%d, %d profile bins\n",
                r.window.size(), o.cg.window.describe().c_str(), kernel_name(r.kernel.type()), r.kernel.width(),
                r.kernel.support_2d(), r.grid.nx, r.grid.ny, r.profile.n);
    if (r.has_profile_noise) {
      const ProfileNoise& n = r.profile_noise;
      const Field worst = fewest_blocks(n);
      std::printf("  profile errors: block bootstrap, %zu replicates; %s in blocks of %zu snapshots (%zu blocks)\n",
                  n.replicates, std::string(field_name(worst)).c_str(), n.block_length[static_cast<std::size_t>(worst)],
                  n.blocks(worst));
      if (n.blocks(worst) < ProfileNoise::few_blocks)
        std::printf(
            "  warning: %zu blocks of correlated snapshots: the profiles' errors are themselves uncertain by "
            "about %.0f %% (1/sqrt(2 blocks)); take more snapshots per unit strain or a longer window\n",
            n.blocks(worst), 100 / std::sqrt(2.0 * static_cast<double>(std::max<std::size_t>(1, n.blocks(worst)))));
    }
    std::printf("  output: %s (%.2f s)\n", (o.output / "fields.h5").string().c_str(), seconds);
  }
  return exit_done;
}

}  // namespace

int cg_main(int argc, char** argv) {
  CgOptions o;
  CommandLine c = command_line(o);
  return run_main(
      c, argc, argv, o.print_parameters, [] { print_parameters(std::cout); },
      [&](const std::string& run_file) { return coarse_grain_run(run_file, o, c.text); }, std::cout, std::cerr);
}

}  // namespace gouge::apps
