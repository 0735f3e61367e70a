#include "cg_command.hpp"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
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
constexpr long long max_grid = 4096, max_bins = 100000, max_replicates = 100000;

// A value of `flag` outside its range, refused with the range in words (parse_number's
// and parse_integer's own errors know only their bounds): "'abc': not a number: allowed
// ...", "9: out of range: allowed ...". A text strtod reads whole but cannot hold (1e-320,
// 1e999) is a number out of range.
io::InputError out_of(const std::string& flag, const std::string& text, const io::InputError& e, bool integer,
                      const std::string& allowed) {
  bool numeric = !text.empty() && text != "-";
  if (integer) {
    for (std::size_t k = 0; k < text.size(); ++k)
      numeric = numeric && (std::isdigit(static_cast<unsigned char>(text[k])) || (k == 0 && text[k] == '-'));
  } else {
    const char* begin = text.c_str();
    char* end = nullptr;
    std::strtod(begin, &end);
    numeric = numeric && end == begin + text.size();
  }
  const char* kind = integer ? "an integer" : "a number";
  const bool not_one = e.allowed().rfind("not a", 0) == 0 && !numeric;
  return io::InputError("flag", flag, not_one ? e.value() : text,
                        (not_one ? std::string("not ") + kind + ": allowed " : "out of range: allowed ") + allowed);
}
double number_in(const std::string& flag, const std::string& text, double lo, double hi, const std::string& allowed) {
  try {
    return parse_number(flag, text, lo, hi);
  } catch (const io::InputError& e) {
    throw out_of(flag, text, e, false, allowed);
  }
}
long long integer_in(const std::string& flag, const std::string& text, long long lo, long long hi,
                     const std::string& allowed) {
  try {
    return parse_integer(flag, text, lo, hi);
  } catch (const io::InputError& e) {
    throw out_of(flag, text, e, true, allowed);
  }
}

struct CgOptions {
  fs::path output;
  bool output_given = false, vtk = true, quiet = false, print_parameters = false;
  CoarseGrainOptions cg;
  std::map<std::string, std::string> given;  // flag -> its value as typed
};

// The flag of each CoarseGrainOptions field the library names in its errors.
const std::map<std::string, std::string> flag_of_field = {
    {"width", "--width"},   {"gaussian_cutoff", "--cutoff"},         {"nx", "--grid NX"},
    {"ny", "--grid NY"},    {"profile_bins", "--profile-bins"},      {"y_range", "--y-range"},
    {"window", "--window"}, {"strain_window", "--strain-window"},    {"fields", "--fields"},
    {"grid", "--grid"},     {"bootstrap_replicates", "--bootstrap"},
};

// A library error in the words of the command line, with the value as typed when the
// flag was given (the library prints what it parsed: "5:-1" for "--window 5:").
io::InputError as_flag_error(const io::InputError& e, const std::map<std::string, std::string>& given) {
  if (e.kind() != "option") return e;
  const auto flag = flag_of_field.find(e.name());
  if (flag == flag_of_field.end()) return e;
  const auto typed = given.find(flag->second);
  return io::InputError("flag", flag->second, typed != given.end() ? typed->second : e.value(), e.allowed());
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
         cg.width = number_in("--width", v, lowest, highest,
                              "a number > 0 (at least 0.1 x the mean disk radius, the kernel's support below L/2)");
         if (!(cg.width > 0))
           throw io::InputError("flag", "--width", v,
                                "out of range: allowed a number > 0 (at least 0.1 x the mean disk radius, the "
                                "kernel's support below L/2)");
       }},
      {"--cutoff", "K", "Gaussian cut off at K w, K in [2, 6] [3]",
       [&cg](const std::string& v) { cg.gaussian_cutoff = number_in("--cutoff", v, 2, 6, "[2, 6]"); }},
      {"--grid", "NXxNY",
       "2D grid nodes, each in [1, 4096], and the memory the grid needs\n"
       "(estimated first) below the machine's; w must be >= half the\n"
       "spacing [spacing <= w/2]",
       [&cg](const std::string& v) {
         const auto [nx, ny] = split_pair("--grid", v, 'x', "NXxNY, e.g. 100x50");
         const std::string allowed = "out of range: allowed NXxNY, NX and NY integers in [1, 4096]";
         long long x = 0, y = 0;
         try {
           x = parse_integer("--grid NX", nx, any_min, any_max);
           y = parse_integer("--grid NY", ny, any_min, any_max);
         } catch (const io::InputError&) {
           throw io::InputError("flag", "--grid", "'" + v + "'", allowed);
         }
         if (x < 1 || x > max_grid || y < 1 || y > max_grid) throw io::InputError("flag", "--grid", v, allowed);
         cg.nx = static_cast<int>(x);
         cg.ny = static_cast<int>(y);
       }},
      {"--profile-bins", "N", "bins across the layer, in [1, 100000] [bin <= w/4]",
       [&cg](const std::string& v) {
         cg.profile_bins = static_cast<int>(integer_in("--profile-bins", v, 1, max_bins, "an integer in [1, 100000]"));
       }},
      {"--window", "FIRST:LAST", "snapshot indices (inclusive; LAST may be empty = to the end)",
       [&cg](const std::string& v) {
         const auto [f, l] = split_pair("--window", v, ':', "FIRST:LAST (snapshot indices)");
         const std::string allowed = "FIRST:LAST, snapshot indices >= 0 (LAST may be empty: to the end)";
         cg.window.kind = TimeWindow::Kind::indices;
         cg.window.first = static_cast<long>(integer_in("--window FIRST", f, 0, any_max, allowed));
         cg.window.last = l.empty() ? -1 : static_cast<long>(integer_in("--window LAST", l, 0, any_max, allowed));
         if (!l.empty() && cg.window.last < cg.window.first)
           throw io::InputError("flag", "--window", v, "empty (FIRST must not exceed LAST)");
       }},
      {"--strain-window", "A:B",
       "shear-stage snapshots with A <= strain <= B\n"
       "[window: shear-stage snapshots of the critical state]",
       [&cg](const std::string& v) {
         const auto [lo, hi] = split_pair("--strain-window", v, ':', "A:B (shear strains)");
         cg.window.kind = TimeWindow::Kind::strain;
         const std::string allowed = "A:B, finite shear strains with A <= B";
         cg.window.strain_lo = number_in("--strain-window A", lo, lowest, highest, allowed);
         cg.window.strain_hi = number_in("--strain-window B", hi, lowest, highest, allowed);
         if (cg.window.strain_hi < cg.window.strain_lo)
           throw io::InputError("flag", "--strain-window", v, "empty: A must not exceed B");
       }},
      {"--y-range", "LO:HI",
       "layer extent, finite, LO < HI; with the default grid and bins\n"
       "HI - LO <= 8192 w [the disks' extent over the window +- support]",
       [&cg](const std::string& v) {
         const auto [lo, hi] = split_pair("--y-range", v, ':', "LO:HI");
         const std::string allowed = "LO:HI, finite numbers with LO < HI";
         cg.y_range_given = true;
         cg.y_lo = number_in("--y-range LO", lo, lowest, highest, allowed);
         cg.y_hi = number_in("--y-range HI", hi, lowest, highest, allowed);
         if (!(cg.y_hi > cg.y_lo)) throw io::InputError("flag", "--y-range", v, "empty: LO must be below HI");
         if (!std::isfinite(cg.y_hi - cg.y_lo))
           throw io::InputError("flag", "--y-range", v,
                                "out of range: HI - LO overflows; allowed LO:HI, finite, with HI - LO at most 8192 "
                                "kernel widths with the default grid");
       }},
      {"--bootstrap", "N",
       "block-bootstrap replicates for the profiles' errors, 0 or in\n"
       "[2, 100000] (0: none; needs 2 snapshots) [200]",
       [&cg](const std::string& v) {
         const std::string allowed = "0 (no errors) or an integer in [2, 100000]";
         const long long n = integer_in("--bootstrap", v, 0, max_replicates, allowed);
         if (n == 1) throw io::InputError("flag", "--bootstrap", v, "out of range: allowed " + allowed);
         cg.bootstrap_replicates = static_cast<std::size_t>(n);
       }},
      {"--fields", "LIST", fields_help(),
       [&cg](const std::string& v) {
         try {
           cg.fields = parse_field_list(v);
         } catch (const io::InputError& e) {
           throw as_flag_error(e, {});
         }
       }},
      {"--no-snapshots", "", "only the time average (no per-snapshot fields / .vti)",
       [&cg](const std::string&) { cg.per_snapshot = false; }},
      {"--no-vtk", "", "no .vti / .pvd output", [&o](const std::string&) { o.vtk = false; }},
      {"--output", "DIR", "output folder [the folder of RUN.h5, subfolder cg]",
       [&o](const std::string& v) {
         if (v.empty()) throw io::InputError("flag", "--output", "''", "empty: allowed a folder's path");
         o.output = v;
         o.output_given = true;
       }},
      {"--quiet", "", "no summary or progress line", [&o](const std::string&) { o.quiet = true; }},
  };
  add_print_parameters(c, o.print_parameters);
  for (Option& option : c.options) {
    if (option.placeholder.empty()) continue;
    option.apply = [&o, flag = option.flag, apply = option.apply](const std::string& v) {
      o.given[flag] = v;
      apply(v);
    };
  }
  return c;
}

void print_parameters(std::ostream& out) {
  out << "# gouge cg options: name, default, allowed range\n"
         "--kernel        gaussian        gaussian | lucy | heaviside\n"
         "--width         mean radius     [0.1 x mean radius, support < L/2], and >= half the grid spacing and\n"
         "                                half the profile bin\n"
         "--cutoff        3               [2, 6] (Gaussian only; support = cutoff x width)\n"
         "--grid          auto            NXxNY, each in [1, 4096], and the memory the grid needs below the\n"
         "                                machine's (estimated before anything is computed, docs/data-format-cg.md);\n"
         "                                auto: spacing <= width/2\n"
         "--profile-bins  auto            [1, 100000]; auto: bin <= width/4\n"
         "--window        (critical)      FIRST:LAST snapshot indices, inclusive, within the run's snapshots\n"
         "--strain-window (critical)      A:B shear strain, A <= B; default window: shear-stage snapshots at\n"
         "                                strain >= /summary@critical_state_start_strain (all shear snapshots\n"
         "                                when the run has no critical state)\n"
         "--y-range       auto            LO:HI, finite, LO < HI; with the default grid HI - LO <= 8192 width\n"
         "                                (and <= 200000 width with the default profile bins); auto: extent\n"
         "                                of the disks over the window +- support\n"
         "--bootstrap     200             0 (no /profile_error) or [2, 100000] replicates; 2 or more snapshots\n"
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
  if (!fs::is_regular_file(run_file))
    throw io::InputError("file", "RUN.h5", run_file.string(), "not a file: allowed a run.h5 of gouge dem");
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
    // A message of no option is about the run's data: it names the file.
    if (e.kind().empty()) throw io::InputError(run_file.string() + ": " + e.what());
    throw as_flag_error(e, o.given);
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
