#include "lammps_command.hpp"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <iostream>

#include "command_line.hpp"
#include "dem/critical_state.hpp"
#include "dem/io/lammps_deck.hpp"
#include "dem/io/lammps_import.hpp"
#include "dem/io/run_file.hpp"
#include "dem/io/scene_prm.hpp"
#include "dem/packing.hpp"
#include "dem/protocol.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_lock.hpp"
#include "io/run_identity.hpp"
#include "io/version.hpp"

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;

// A folder that already holds a LAMMPS run's output would mix old dumps with new ones.
void refuse_used_folder(const fs::path& dir) {
  if (!fs::exists(dir)) return;
  for (const auto& entry : fs::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name.ends_with(".dump") || name == io::lammps_forces_file || name == io::lammps_state_file)
      throw io::InputError("flag", "--output", dir.string(),
                           "a folder without the output of a LAMMPS run (it holds " + name +
                               "; export into a new folder, so no dump of another run is read)");
  }
}

struct ExportOptions {
  fs::path output = "lammps";
  int tile = 1;             // --tile K: K x K copies of the prepared cell
  double settle_time = 20;  // --settle-time: how long the tiled cell settles
  std::int64_t steps = 0;   // --steps N: a fixed run for timing
};

int export_lammps(const fs::path& scene_file, const std::vector<std::string>& overrides, const ExportOptions& o) {
  const fs::path& dir = o.output;
  const io::ParsedScene parsed = io::read_scene(scene_file, io::parse_overrides(overrides));
  const io::OutputLock lock(dir);
  refuse_used_folder(dir);
  dem::Protocol run(parsed.scene);
  std::printf("gouge export-lammps: preparing %zu free disks (compression, relaxation) with Gouge's engine\n",
              run.cell().state().particles.free_count);
  std::fflush(stdout);
  // The preparation, to the first step of the shear stage (the deck starts there).
  using Clock = std::chrono::steady_clock;
  auto last = Clock::now();
  while (run.stage() != dem::Stage::shear) {
    if (run.finished()) throw std::runtime_error("the protocol finished before its shear stage");
    // Through the next sample step, where a stage can end (Protocol::on_sample): the
    // loop stops at the shear stage's first step as a step-by-step one would.
    run.advance(std::max<std::int64_t>(1, run.state().next_sample_step - run.cell().state().totals.steps));
    for (const std::string& w : run.warnings) std::printf("gouge export-lammps: warning: %s\n", w.c_str());
    run.warnings.clear();
    if (std::chrono::duration<double>(Clock::now() - last).count() >= parsed.scene.output.progress_interval_seconds) {
      std::printf("gouge export-lammps: %s %.0f %%\n", dem::stage_name(run.stage()), 100 * run.stage_progress());
      std::fflush(stdout);
      last = Clock::now();
    }
  }
  if (run.pending_snapshots.empty()) throw std::runtime_error("no snapshot of the prepared packing");
  io::LammpsDeck deck;
  std::string scene_text = parsed.used_text;
  if (o.tile == 1) {
    deck = io::lammps_deck(parsed.scene, run.cell().state(), run.pending_snapshots.back().normal_force, o.steps);
  } else {
    // A large cell for scaling studies, built as gouge_bench_dem --tile builds it.
    std::printf("gouge export-lammps: tiling %d x %d and settling for %g\n", o.tile, o.tile, o.settle_time);
    std::fflush(stdout);
    dem::ShearCell cell = dem::settled_tiled_cell(run.cell().state(), parsed.scene, o.tile, o.tile, o.settle_time);
    cell.step(dem::Recording::contacts);
    std::vector<double> forces;
    for (const dem::ContactRecord& c : cell.contacts()) forces.push_back(c.normal_force);
    deck = io::lammps_deck(cell.scene(), cell.state(), forces, o.steps);
    std::vector<std::string> sets = overrides;
    sets.push_back("Cell/Number of disks=" + std::to_string(cell.scene().cell.disk_count));
    sets.push_back("Cell/Cell length=" + io::message_number(cell.scene().cell.length));
    scene_text = io::read_scene(scene_file, io::parse_overrides(sets)).used_text;
  }
  io::write_text_atomically(dir / io::lammps_data_file, deck.data);
  io::write_text_atomically(dir / io::lammps_input_file, deck.input);
  io::write_text_atomically(dir / io::lammps_scene_file,
                            std::string("# Written by gouge ") + gouge::version + "\n" + scene_text);
  io::write_text_atomically(dir / io::lammps_metadata_file, deck.metadata);
  const auto& e = deck.info;
  std::printf(
      "gouge export-lammps: %s: %zu + %zu + %zu disks, gap %g, %lld steps for shear strain %g\n"
      "  run it:     cd %s && lmp -in %s   (or mpirun -np N lmp -in %s)\n"
      "  then:       gouge import-lammps %s --output RUN_DIR\n",
      dir.string().c_str(), e.free_count, e.bottom_count, e.top_count, e.initial_gap, static_cast<long long>(e.steps),
      e.shear_strain, dir.string().c_str(), io::lammps_input_file, io::lammps_input_file, dir.string().c_str());
  return exit_done;
}

int import_lammps(const fs::path& dir, const fs::path& output) {
  const fs::path scene_file = dir / io::lammps_scene_file;
  if (!fs::is_regular_file(scene_file))
    throw io::InputError("file", "DIR", dir.string(),
                         "a folder written by gouge export-lammps (" + scene_file.string() + " is absent)");
  const io::ParsedScene parsed = io::read_scene(scene_file);
  const io::ImportedRun imported = io::import_lammps(dir, parsed.scene);
  const io::OutputLock lock(output);
  const fs::path run_file = output / "run.h5";
  if (fs::exists(run_file))
    throw io::InputError("flag", "--output", output.string(),
                         "a folder without a run.h5 (" + run_file.string() + " exists; choose another --output)");
  io::RunSummary summary;
  summary.critical = dem::critical_state(imported.series, parsed.scene.loading.shear_velocity);
  summary.status = "finished";
  summary.steps = imported.info.steps;
  const io::LammpsExport& e = imported.info;
  // LAMMPS measures no dissipation budget: an import has none of its columns.
  const io::RunContents contents{parsed.scene, imported.series, e.free_count,    e.bottom_count + e.top_count, nullptr,
                                 false,        false,           imported.engine, imported.unmeasured};
  const std::string run_id = io::new_run_id();
  io::write_text_atomically(output / "used_parameters.prm",
                            std::string("# Written by gouge ") + gouge::version + "\n" + parsed.used_text);
  io::write_run_file(run_file, parsed.used_text, contents, summary, imported.snapshots, run_id);
  const auto& cs = summary.critical;
  std::printf(
      "gouge import-lammps: %s (%s, run id %s): %zu samples, %zu snapshots, shear strain %.4g\n"
      "  mu_s = %.4f +- %.4f (critical state from strain %.3g, %zu samples)\n",
      run_file.string().c_str(), imported.engine.c_str(), run_id.c_str(), imported.series.size(),
      imported.snapshots.size(), imported.series.back().shear_strain, cs.mu_s.mean, cs.mu_s.error, cs.start_strain,
      cs.samples);
  return exit_done;
}

}  // namespace

int export_lammps_main(int argc, char** argv) {
  ExportOptions o;
  std::vector<std::string> overrides;
  bool print_parameters = false;
  CommandLine c;
  c.name = "export-lammps";
  c.synopsis = {"SCENE.prm [--output DIR] [--set 'Section/Entry=value']... [--tile K [--settle-time T]] [--steps N]"};
  c.description =
      "Prepares the packing of SCENE.prm with Gouge's engine (compression, relaxation) and\n"
      "writes its shear stage as a LAMMPS deck: DIR/data.gouge (the packing), DIR/in.gouge\n"
      "(the contact law on pair granular, the plates, the dumps; its header lists where it\n"
      "differs from Gouge's engine), DIR/scene.prm and DIR/gouge_export.txt for the import.\n"
      "Run `lmp -in in.gouge` in DIR, then `gouge import-lammps DIR` (docs/lammps.md).";
  c.positional = "scene file";
  c.options = {{"--output", "DIR", "the deck's folder (default: lammps)", [&](const std::string& v) { o.output = v; }},
               {"--tile", "K",
                "the prepared cell repeated K x K times (1 to 1000) and settled under p0, as\n"
                "gouge_bench_dem --tile builds it: the large cells of docs/scaling.md",
                [&](const std::string& v) { o.tile = static_cast<int>(parse_integer("--tile", v, 1, 1000)); }},
               {"--steps", "N",
                "run N steps (rounded to a multiple of 100; 100 samples, 3 dumps) instead of\n"
                "the scene's shear strain: a fixed amount of work, for timing",
                [&](const std::string& v) { o.steps = parse_integer("--steps", v, 100, 1000000000000); }},
               {"--settle-time", "T", "how long the tiled cell settles (default 20)",
                [&](const std::string& v) { o.settle_time = parse_number("--settle-time", v, 0, 1e6); }}};
  add_set(c, overrides);
  add_print_parameters(c, print_parameters);
  return run_main(
      c, argc, argv, print_parameters, [] { std::fputs(io::default_scene_text().c_str(), stdout); },
      [&](const std::string& scene) { return export_lammps(scene, overrides, o); }, std::cout, std::cerr);
}

int import_lammps_main(int argc, char** argv) {
  fs::path output = "output";
  bool print_parameters = false;
  CommandLine c;
  c.name = "import-lammps";
  c.synopsis = {"DIR [--output RUN_DIR]"};
  c.description =
      "Reads the dumps and series of a LAMMPS run of an exported deck in DIR (gouge\n"
      "export-lammps, then lmp -in in.gouge) and writes RUN_DIR/run.h5: the shear stage's\n"
      "time series and snapshots with contacts, in gouge dem's layout, for gouge cg,\n"
      "calibrate and compare. Columns LAMMPS does not measure are NaN and listed in\n"
      "/timeseries@not_measured (docs/lammps.md).";
  c.positional = "export folder";
  c.options = {
      {"--output", "RUN_DIR", "the run's folder (default: output)", [&](const std::string& v) { output = v; }}};
  return run_main(
      c, argc, argv, print_parameters, [] {}, [&](const std::string& dir) { return import_lammps(dir, output); },
      std::cout, std::cerr);
}

}  // namespace gouge::apps
