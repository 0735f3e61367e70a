#include "fe_command.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>
#include <deal.II/base/utilities.h>

#include <filesystem>
#include <iostream>
#include <sstream>
#include <string>

#include "command_line.hpp"
#include "continuum/shear_layer.hpp"
#include "continuum/shear_layer_parameters.hpp"
#include "io/hdf5_file.hpp"
#include "io/parameter_override.hpp"
#include "io/version.hpp"

namespace gouge::apps {
namespace {

using continuum::ShearLayer;
using continuum::ShearLayerParameters;

struct FeOptions {
  std::string output;
  bool print_parameters = false;
  std::vector<std::string> overrides;
};

CommandLine command_line(FeOptions& o) {
  CommandLine c;
  c.name = "fe";
  c.synopsis = {"SCENE.prm [--output DIR] [--set 'Section/Entry=value']...", "--print-parameters"};
  c.description =
      "Runs the Cosserat finite-element shear layer of SCENE.prm (docs/continuum.md) and writes\n"
      "DIR/fe.h5, DIR/used_parameters.prm and the .pvd/.vtu fields.\n"
      "Exit codes: 0 completed; 2 bad arguments or parameters, nothing run (the message names the\n"
      "entry, its value and the allowed range); 3 stopped, fe.h5 holding the last good state: a load\n"
      "step did not converge after 'Loading/Maximum step cuts' cuts (the message names the shear\n"
      "step, the cut level, why and the residual), or the next fe.h5 would have held a NaN or Inf\n"
      "(it is not written); 1 any other failure.\n"
      "--print-parameters writes every entry with its default, its allowed range and its documentation.";
  c.positional = "scene file";
  c.options = {{"--output", "DIR", "output folder (overrides 'Output/Directory')",
                [&o](const std::string& v) { o.output = v; }}};
  add_set(c, o.overrides);
  add_print_parameters(c, o.print_parameters);
  return c;
}

// The scene file with the overrides applied and validated, into `params` (bound to `prm`).
void read_parameters(dealii::ParameterHandler& prm, ShearLayerParameters& params, const std::string& scene,
                     const FeOptions& o) {
  try {
    io::parse_parameters(prm, io::read_parameter_file(scene, "scene file"), scene);
  } catch (const io::InputError& e) {
    throw io::InputError("error in scene file '" + scene + "': " + e.what());
  }
  io::apply_overrides(prm, io::parse_overrides(o.overrides));
  if (!o.output.empty()) params.output_directory = o.output;
  try {
    params.validate();
  } catch (const io::InputError& e) {
    throw io::InputError("error in scene file '" + scene + "': " + e.what());
  }
}

int run(const ShearLayerParameters& params, const std::string& used, bool root) {
  for (const auto& w : params.warnings())
    if (root) std::cerr << "gouge fe: warning: " << w << "\n";
  for (const auto& r : params.reductions())
    if (root) std::cout << "gouge fe: reduced: " << r << "\n";
  if (root) {
    std::filesystem::create_directories(params.output_directory);
    io::write_text_atomically(params.output_directory + "/used_parameters.prm",
                              std::string("# Written by gouge ") + gouge::version + "\n" + used);
  }
  continuum::RunSummary s;
  {
    ShearLayer layer(params, MPI_COMM_WORLD);
    if (root)
      std::cout << "gouge fe: " << layer.n_dofs() << " DoFs on " << layer.n_ranks() << " rank(s), " << params.load_steps
                << " load steps to top displacement " << params.final_top_displacement << "\n";
    // The run reports each load step, its summary and the per-phase times; rank 0 prints them.
    // It stops (exit 3) when a load step fails after its cuts or when fe.h5
    // would hold a NaN or Inf (io::NonFiniteOutputError, the last good fe.h5 kept).
    s = layer.run({.write_output = true,
                   .progress = [](const std::string& line) { std::cout << line << std::endl; },
                   .parameter_text = used});
  }  // the layer (and its timers) gone before a stop is reported
  if (root) std::cout << "gouge fe: output in " << params.output_directory << "\n";
  if (!s.completed) throw StoppedError(s.message);
  return exit_done;
}

}  // namespace

int fe_main(int argc, char** argv) {
  dealii::Utilities::MPI::MPI_InitFinalize mpi(argc, argv, 1);
  const bool root = dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0;
  FeOptions o;
  CommandLine c = command_line(o);
  dealii::ParameterHandler prm;
  ShearLayerParameters params;  // each entry bound to its member, named once
  params.add_parameters(prm);
  // Every rank runs the same; only rank 0 speaks.
  std::ostringstream discard;
  return run_main(
      c, argc, argv, o.print_parameters,
      [&] {
        if (root) prm.print_parameters(std::cout, dealii::ParameterHandler::PRM);
      },
      [&](const std::string& scene) {
        read_parameters(prm, params, scene, o);
        std::ostringstream used;
        prm.print_parameters(used, dealii::ParameterHandler::PRM);
        return run(params, used.str(), root);
      },
      root ? static_cast<std::ostream&>(std::cout) : discard, root ? static_cast<std::ostream&>(std::cerr) : discard);
}

}  // namespace gouge::apps
