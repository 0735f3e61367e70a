#include "compare_command.hpp"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "continuum/fe_hdf5.hpp"
#include "coupling/compare.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;

struct CompareCommandOptions {
  fs::path output, run;
  bool output_given = false, run_given = false, quiet = false, print_parameters = false, cross_cell = false;
  std::string fields;  // the second positional argument
  coupling::CompareOptions compare;
};

CommandLine command_line(CompareCommandOptions& o) {
  CommandLine c;
  c.name = "compare";
  c.synopsis = {"FE.h5 FIELDS.h5 [--run RUN.h5] [--output DIR]", "--print-parameters"};
  c.description =
      "Compares the FE Cosserat layer (fe.h5 of gouge fe) with the coarse-grained DEM (fields.h5\n"
      "of gouge cg, made with per-snapshot profiles and errors) through one observation\n"
      "operator: the DEM's strain window, kernel, width and bins, the layers' mid-planes\n"
      "aligned, the DEM's signs. Writes DIR/compare.h5, compare.md, compare.csv; draw\n"
      "compare.png with /usr/bin/python3 scripts/plot_compare.py DIR/compare.h5.\n"
      "Definitions: docs/coupling.md, \"gouge compare\". options (default in brackets):";
  c.positional = "FE.h5 FIELDS.h5";
  c.max_positionals = 2;
  c.options = {
      {"--run", "RUN.h5", "the DEM run [the fields file's 'source' attribute]",
       [&o](const std::string& v) {
         o.run = v;
         o.run_given = true;
       }},
      {"--output", "DIR", "output folder [the folder of FE.h5]",
       [&o](const std::string& v) {
         o.output = v;
         o.output_given = true;
       }},
      {"--replicates", "N", "bootstrap replicates for the DEM's intervals, in [10, 100000] [200]",
       [&o](const std::string& v) {
         o.compare.replicates = static_cast<std::size_t>(parse_integer("--replicates", v, 10, 100000));
       }},
      {"--seed", "S", "seed of the bootstrap, in [0, 2^62] [1]",
       [&o](const std::string& v) {
         o.compare.seed = static_cast<std::uint64_t>(parse_integer("--seed", v, 0, 1LL << 62));
       }},
      {"--gap-tolerance", "F", "allowed |H_FE - gap_DEM| / gap_DEM, in [0, 1] [0.05]",
       [&o](const std::string& v) { o.compare.gap_tolerance = parse_number("--gap-tolerance", v, 0, 1); }},
      {"--cross-cell", "",
       "compare an FE scene calibrated from another run with these fields on purpose (a prediction\n"
       "of another cell); without it, inputs of different runs are refused",
       [&o](const std::string&) { o.cross_cell = true; }},
      {"--quiet", "", "no summary", [&o](const std::string&) { o.quiet = true; }},
  };
  add_print_parameters(c, o.print_parameters);
  return c;
}

void print_parameters(std::ostream& out) {
  out << "# gouge compare options: name, default, allowed range\n"
         "--run            fields@source  an existing gouge dem run.h5 (the fields' source)\n"
         "--output         FE_DIR         any folder (created)\n"
         "--replicates     200            [10, 100000]\n"
         "--seed           1              [0, 2^62]\n"
         "--gap-tolerance  0.05           [0, 1]: |H_FE - mean DEM gap over the window| / gap\n"
         "--cross-cell     off            FE.h5 of a scene calibrated from another run is compared on purpose\n";
}

int run_compare(const fs::path& fe_file, CompareCommandOptions& o, const std::string& command_text) {
  if (o.fields.empty()) throw io::InputError("no FIELDS.h5 given (gouge compare FE.h5 FIELDS.h5; --help)");
  const fs::path fields_file = o.fields;
  const continuum::FeFileContent fe =
      read_input("FE.h5", fe_file.string(), [](const std::string& p) { return continuum::read_fe_file(p); });
  const homogenization::FieldsFile fields = read_input(
      "FIELDS.h5", fields_file.string(), [](const std::string& p) { return homogenization::read_fields_file(p, true); });
  const fs::path run_file = o.run_given ? o.run : fs::path(fields.source);
  if (!o.run_given && !fs::is_regular_file(run_file))
    throw io::InputError("file", "RUN.h5", run_file.string(),
                         "the fields' run (FIELDS.h5's 'source' attribute) is absent: give it with --run RUN.h5");
  const io::RunRecord run =
      read_input("RUN.h5", run_file.string(), [](const std::string& p) { return io::read_run_record(p); });
  // The fields are always of their run; the FE scene is of the same run unless a
  // prediction of another cell is meant (a scene of no run carries no id).
  io::require_same_run({"FIELDS.h5", fields_file.string(), fields.run_id}, {"RUN.h5", run_file.string(), run.run_id},
                       true);
  if (!o.cross_cell)
    io::require_same_run({"FE.h5", fe_file.string(), fe.run_id}, {"FIELDS.h5", fields_file.string(), fields.run_id},
                         false, "to compare a scene calibrated from another run on purpose, add --cross-cell");
  o.compare.cross_cell = o.cross_cell;
  o.compare.fields_path = fs::absolute(fields_file).string();
  o.compare.fe_path = fs::absolute(fe_file).string();
  const coupling::CompareResult r = coupling::compare(fields, run, fe, o.compare);

  // Everything is computed: now write.
  const fs::path dir = o.output_given ? o.output : fs::absolute(fe_file).parent_path();
  fs::create_directories(dir);
  coupling::write_compare_h5(dir / "compare.h5", r, command_text);
  io::write_text_atomically(dir / "compare.md", coupling::compare_markdown(r));
  io::write_text_atomically(dir / "compare.csv", coupling::compare_csv(r));
  if (!o.quiet) {
    std::printf("gouge compare: window %.4g..%.4g (%zu snapshots, %zu FE steps), kernel %s w = %.4g\n",
                r.window_strain_lo, r.window_strain_hi, r.snapshots, r.fe_steps.size(), r.kernel.c_str(), r.width);
    for (std::size_t d = 0; d < 4; ++d)
      std::printf("  band width %-13s DEM %.4g [%.4g, %.4g]  FE %.4g  (R0)\n", coupling::width_definitions[d],
                  r.bands.dem[d].value, r.bands.dem[d].lo, r.bands.dem[d].hi, r.bands.fe[d]);
    std::printf("  DEM: %s\n  FE: %s\n", r.bands.dem_verdict.c_str(), r.bands.fe_verdict.c_str());
    for (const auto& p : r.profiles)
      std::printf("  discrepancy %-18s RMS z %.3g (%zu bins)\n", p.name.c_str(), p.discrepancy.rms_z,
                  p.discrepancy.points);
    std::printf("  discrepancy %-18s RMS z %.3g (%zu strain points)\n", "mu*(gamma)", r.curves.mu.rms_z,
                r.curves.mu.points);
    std::printf("  discrepancy %-18s RMS z %.3g (%zu strain points)\n", "h(gamma)", r.curves.h.rms_z,
                r.curves.h.points);
    std::printf("  output: %s (compare.md, compare.csv)\n  plot:   /usr/bin/python3 scripts/plot_compare.py %s\n",
                (dir / "compare.h5").string().c_str(), (dir / "compare.h5").string().c_str());
  }
  return exit_done;
}

}  // namespace

int compare_main(int argc, char** argv) {
  CompareCommandOptions o;
  CommandLine c = command_line(o);
  return run_main(
      c, argc, argv, o.print_parameters, [] { print_parameters(std::cout); },
      [&](const std::string& fe_file) {
        if (c.positionals.size() > 1) o.fields = c.positionals[1];
        return run_compare(fe_file, o, c.text);
      },
      std::cout, std::cerr);
}

}  // namespace gouge::apps
