// The gouge command line: one executable, one sub-command per stage of the data flow,
// dispatched from one table.
#include <csignal>
#include <cstdio>
#include <string_view>

#include "advise_command.hpp"
#include "cg_command.hpp"
#include "command_line.hpp"
#include "dem_command.hpp"
#include "io/version.hpp"
#include "lammps_command.hpp"
#include "sweep_command.hpp"
#ifdef GOUGE_WITH_COUPLING
#include "calibrate_command.hpp"
#include "compare_command.hpp"
#endif
#ifdef GOUGE_WITH_CONTINUUM
#include "fe_command.hpp"
#endif

namespace {

struct Command {
  std::string_view name, summary;
  int (*main)(int argc, char** argv);  // argv[0] is the command's name
};

constexpr Command commands[] = {
    {"dem", "run the DEM shear cell of a scene file", gouge::apps::dem_main},
    {"sweep", "run a parameter study of DEM runs on all cores", gouge::apps::sweep_main},
    {"advise", "the cheapest DEM settings for a tolerance, from measured errors", gouge::apps::advise_main},
    {"cg", "coarse-grain a DEM run into continuum fields", gouge::apps::cg_main},
    {"export-lammps", "write a scene's shear stage as a LAMMPS deck", gouge::apps::export_lammps_main},
    {"import-lammps", "turn a LAMMPS run of an exported deck into a run.h5", gouge::apps::import_lammps_main},
#ifdef GOUGE_WITH_COUPLING
    {"calibrate", "identify the FE model's parameters from a DEM run", gouge::apps::calibrate_main},
#endif
#ifdef GOUGE_WITH_CONTINUUM
    {"fe", "run the Cosserat finite-element shear layer", gouge::apps::fe_main},
#endif
#ifdef GOUGE_WITH_COUPLING
    {"compare", "compare the FE layer with the coarse-grained DEM", gouge::apps::compare_main},
#endif
};

void print_usage(std::FILE* out) {
  std::fprintf(out, "gouge %s\nusage: gouge <command> [arguments]\n       gouge --version\ncommands:\n",
               gouge::version);
  for (const Command& c : commands)
    std::fprintf(out, "  %-13.*s %-50.*s (gouge %.*s --help)\n", static_cast<int>(c.name.size()), c.name.data(),
                 static_cast<int>(c.summary.size()), c.summary.data(), static_cast<int>(c.name.size()), c.name.data());
  std::fputs("exit codes: 0 done, 1 failed, 2 bad input, 3 unstable, unreliable or stopped (last good state kept)\n",
             out);
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) then fails the write with EFBIG, which the writers
  // report and survive, instead of killing the process mid-write.
  std::signal(SIGXFSZ, SIG_IGN);
#ifdef GOUGE_WITH_CONTINUUM
  gouge::apps::set_fe_executable("/proc/self/exe");
#endif
  const std::string_view first = argc < 2 ? "" : argv[1];
  if (first == "--help" || first == "-h") {
    print_usage(stdout);
    return gouge::apps::exit_done;
  }
  if (first == "--version") {
    std::printf("gouge %s\n", gouge::version);
    return gouge::apps::exit_done;
  }
  for (const Command& c : commands)
    if (c.name == first) return c.main(argc - 1, argv + 1);
  if (argc < 2)
    std::fputs("gouge: no command given\n", stderr);
  else
    std::fprintf(stderr, "gouge: unknown command '%s'\n", argv[1]);
  print_usage(stderr);
  return gouge::apps::exit_bad_input;
}
