#include "dem_command.hpp"

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "dem/io/run_file.hpp"
#include "io/hdf5_file.hpp"
#include "io/output_lock.hpp"
#include "io/version.hpp"
#include "error_model.hpp"
#include "in_run_recorder.hpp"
#include "dem/io/scene_prm.hpp"
#ifdef GOUGE_WITH_VTK
#include "dem/io/vtk_snapshot.hpp"
#endif

namespace gouge::apps {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

struct Options {
  fs::path scene, output = "output";
  bool resume = false, print_parameters = false;
  long long stop_after = -1;
  int threads = 1;
  std::vector<io::Override> overrides;
};

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  const long s = std::lround(seconds);
  std::ostringstream o;
  if (s >= 3600)
    o << s / 3600 << "h" << (s % 3600) / 60 << "m";
  else if (s >= 60)
    o << s / 60 << "m" << s % 60 << "s";
  else
    o << s << "s";
  return o.str();
}

// Where the parameters of a resumed run differ from the checkpoint's.
std::string first_difference(const std::string& a, const std::string& b) {
  std::istringstream sa(a), sb(b);
  std::string la, lb;
  while (true) {
    const bool ga = static_cast<bool>(std::getline(sa, la));
    const bool gb = static_cast<bool>(std::getline(sb, lb));
    if (!ga && !gb) return "";
    if (la != lb) return "checkpoint has '" + la + "', the scene has '" + lb + "'";
  }
}

// The checkpoint's parameter text as today's declarations print it: an entry added
// since the checkpoint was written takes its default (which keeps the old behaviour,
// e.g. 'Rolling friction' = 0), and the layout follows today's. A text that no longer
// reads is compared as it is.
std::string as_declared_today(const std::string& checkpoint_text) {
  try {
    return io::read_scene_text(checkpoint_text, "the checkpoint's parameters").used_text;
  } catch (const std::exception&) {
    return checkpoint_text;
  }
}

bool state_is_finite(const dem::Particles& p) {
  for (const std::vector<double>* v : {&p.x, &p.y, &p.vx, &p.vy, &p.spin})
    for (const double x : *v)
      if (!std::isfinite(x)) return false;
  return true;
}

class DemRun {
 public:
  DemRun(const Options& o, io::ParsedScene parsed) : options_(o), parsed_(std::move(parsed)) {}

  int run() {
    // Held until the run returns: a second writer into the folder is refused (exit 2).
    const io::OutputLock lock(options_.output);
    try {
      return run_locked();
    } catch (const io::NonFiniteOutputError& e) {
      // The last check before the disk (docs/stability.md): a state or a figure that is
      // not finite is never written, and what was written before stays.
      std::fflush(stdout);
      std::cerr << "gouge dem: the run was stopped: " << e.what() << "\n"
                << "gouge dem: a NaN or Inf reached the output; the last good run.h5 and checkpoint.h5 in "
                << options_.output.string() << " are kept (report the scene: validation should have refused it)\n";
      return exit_stopped;
    }
  }

 private:
  int run_locked() {
    const fs::path run_file = options_.output / "run.h5";
    const fs::path checkpoint = options_.output / "checkpoint.h5";
    std::unique_ptr<dem::Protocol> protocol;
    if (options_.resume && fs::exists(checkpoint)) {
      io::Checkpoint c = io::read_checkpoint(checkpoint);
      const std::string diff = first_difference(as_declared_today(c.parameters_text), parsed_.used_text);
      if (!diff.empty()) {
        std::cerr << "gouge dem: cannot resume: the scene differs from the one the checkpoint was made with (" << diff
                  << ")\n";
        return exit_bad_input;
      }
      io::validate_checkpoint(c, parsed_.scene, checkpoint);
      const std::int64_t step = c.cell.totals.steps;
      // A checkpoint from before run ids starts an identity here: what was derived from
      // the run before carries none, and is matched to nothing.
      run_id_ = c.run_id.empty() ? io::new_run_id() : c.run_id;
      protocol =
          std::make_unique<dem::Protocol>(parsed_.scene, std::move(c.cell), std::move(c.protocol), std::move(c.series));
      if (fs::exists(run_file)) snapshots_ = io::read_snapshots(run_file, step);
      std::printf("gouge dem: resuming %s at step %lld (%s)\n", options_.output.c_str(), static_cast<long long>(step),
                  dem::stage_name(protocol->stage()));
    } else {
      if (options_.resume)
        std::printf("gouge dem: no checkpoint in %s, starting the run from the beginning\n", options_.output.c_str());
      else if (fs::exists(run_file)) {
        std::cerr << "gouge dem: " << run_file.string()
                  << " already exists; use --resume to continue that run, or choose another --output\n";
        return exit_bad_input;
      }
      protocol = std::make_unique<dem::Protocol>(parsed_.scene);
      run_id_ = io::new_run_id();
    }
    io::write_text_atomically(options_.output / "used_parameters.prm",
                              std::string("# Written by gouge ") + gouge::version + "\n" + parsed_.used_text);
    dem::Protocol& run = *protocol;
    run.set_threads(options_.threads);
    in_run_ = InRunRecorder::attach(run, options_.resume ? &checkpoint : nullptr);
    const auto& p = run.cell().state().particles;
    std::printf("gouge dem: %zu free disks + %zu plate disks, L = %g, mu = %g, rotation %s, v0 = %g\n", p.free_count,
                p.size() - p.free_count, parsed_.scene.cell.length, parsed_.scene.material.contact.friction,
                parsed_.scene.material.rotation ? "on" : "off", parsed_.scene.loading.shear_velocity);
    std::printf("gouge dem: run id %s\n", run_id_.c_str());
    write_pending_snapshots(run);
    for (const std::string& w : measured_range_warnings(measured_error_model(), parsed_.scene))
      std::printf("gouge dem: warning: %s\n", w.c_str());

    const auto& out = parsed_.scene.output;
    auto last_checkpoint = Clock::now(), last_progress = Clock::now();
    std::int64_t progress_steps = run.cell().state().totals.steps;
    std::int64_t steps_done = 0;
    try {
      while (!run.finished()) {
        std::int64_t chunk = 1000;
        if (options_.stop_after >= 0) chunk = std::min<std::int64_t>(chunk, options_.stop_after - steps_done);
        if (chunk <= 0) break;
        const dem::Stage stage_before = run.stage();
        steps_done += run.advance(chunk);
        if (stage_before == dem::Stage::probe && run.stage() != dem::Stage::probe) print_probe(run);
        // A checkpoint at each new stage, so that a failure early in a stage (before the
        // first timed checkpoint) still leaves the state it started from.
        const bool new_stage = run.stage() != stage_before && !run.finished();
        write_pending_snapshots(run);
        for (const std::string& w : run.warnings) std::printf("gouge dem: warning: %s\n", w.c_str());
        run.warnings.clear();
        const auto now = Clock::now();
        const double since_progress = std::chrono::duration<double>(now - last_progress).count();
        if (out.progress_interval_seconds > 0 && since_progress >= out.progress_interval_seconds) {
          const std::int64_t steps = run.cell().state().totals.steps;
          progress(run, static_cast<double>(steps - progress_steps) * static_cast<double>(p.size()) / since_progress);
          progress_steps = steps;
          last_progress = now;
        }
        if (new_stage ||
            std::chrono::duration<double>(now - last_checkpoint).count() >= out.checkpoint_interval_seconds) {
          save(run, "running");
          last_checkpoint = now;
        }
      }
    } catch (const dem::InstabilityError& e) {
      // No output file carries a non-finite number (docs/stability.md, item B): run.h5
      // is rewritten with the series up to here unless a sample already holds NaN or
      // Inf, and the failed state is written for inspection only if it is finite.
      std::string series_note = " holds the series up to here; ";
      try {
        io::write_run_file(run_file, parsed_.used_text, run, io::summarize(run, std::string("unstable: ") + e.what()),
                           snapshots_, run_id_);
      } catch (const io::NonFiniteOutputError& bad) {
        series_note =
            " was not rewritten (" + std::string(bad.what()) + "); it holds the series up to the last checkpoint; ";
      }
      const fs::path failed = options_.output / "checkpoint_unstable.h5";
      bool finite_state = state_is_finite(run.cell().state().particles);
      if (finite_state) try {
          io::write_checkpoint(failed, parsed_.used_text, run, run_id_);
        } catch (const io::NonFiniteOutputError&) {
          finite_state = false;
        }
      std::cerr << "gouge dem: the run became unstable and was stopped: " << e.what() << "\n"
                << "gouge dem: " << run_file.string() << series_note
                << (fs::exists(checkpoint) ? "the last good checkpoint is " + checkpoint.string()
                                           : std::string("no checkpoint was written before the failure"))
                << (finite_state ? ", the state at the failure " + failed.string()
                                 : std::string(", the state at the failure is not finite and was not written"))
                << "\n";
      return exit_stopped;
    }
    const bool finished = run.finished();
    save(run, finished ? "finished" : "running");
    if (!finished) {
      std::printf("gouge dem: stopped after %lld steps at step %lld; continue with --resume\n",
                  static_cast<long long>(steps_done), static_cast<long long>(run.cell().state().totals.steps));
      return exit_done;
    }
    return report(run);
  }

  void save(const dem::Protocol& run, const std::string& status) {
    io::write_run_file(options_.output / "run.h5", parsed_.used_text, run, io::summarize(run, status), snapshots_,
                       run_id_);
    io::write_checkpoint(options_.output / "checkpoint.h5", parsed_.used_text, run, run_id_,
                         [this](const io::Hdf5Object& file) {
                           if (in_run_) in_run_->write_state(file);
                         });
    if (in_run_ && status == "finished" && in_run_->write_fields(options_.output, options_.output / "run.h5", run_id_))
      std::printf("gouge dem: in-run fields (%lld samples): %s\n", static_cast<long long>(in_run_->fields().samples()),
                  (options_.output / "fields.h5").c_str());
  }

  void write_pending_snapshots(dem::Protocol& run) {
    for (dem::Snapshot& s : run.pending_snapshots) {
      snapshots_.push_back(std::move(s));
#ifdef GOUGE_WITH_VTK
      if (parsed_.scene.output.vtk) {
        char name[48];
        std::snprintf(name, sizeof name, "vtk/snapshot_%06zu.vtp", snapshots_.size() - 1);
        fs::create_directories(options_.output / "vtk");
        io::write_vtp(options_.output / name, snapshots_.back(), parsed_.scene.cell.length);
      }
#endif
    }
    const bool any = !run.pending_snapshots.empty();
    run.pending_snapshots.clear();
#ifdef GOUGE_WITH_VTK
    if (any && parsed_.scene.output.vtk) {
      std::vector<io::PvdEntry> entries;
      for (std::size_t k = 0; k < snapshots_.size(); ++k) {
        char name[48];
        std::snprintf(name, sizeof name, "vtk/snapshot_%06zu.vtp", k);
        entries.push_back({snapshots_[k].time, name});
      }
      io::write_pvd(options_.output / "snapshots.pvd", entries);
    }
#else
    (void)any;
#endif
  }

  void progress(const dem::Protocol& run, double particle_steps_per_second) {
    const auto& s = run.series().back();
    const auto& sc = parsed_.scene;
    const double dt = sc.integration.time_step;
    const double steps_per_second =
        particle_steps_per_second / static_cast<double>(run.cell().state().particles.size());
    double remaining_time = 0;  // model time left in the stage
    const double in_stage = run.cell().state().totals.time - run.state().stage_start_time;
    switch (run.stage()) {
      case dem::Stage::compression:
        remaining_time = sc.protocol.compression_time - in_stage;
        break;
      case dem::Stage::relaxation:
        remaining_time = sc.protocol.relaxation_max_time - in_stage;
        break;
      case dem::Stage::probe:
        remaining_time = (1 - run.stage_progress()) * dem::probe_phases * dem::probe_phase_time(sc);
        break;
      case dem::Stage::shear:
        remaining_time = (sc.protocol.shear_strain - s.shear_strain) * run.cell().state().walls.gap() /
                         (2 * sc.loading.shear_velocity);
        break;
      case dem::Stage::finished:
        break;
    }
    const double eta = remaining_time / dt / steps_per_second;
    std::printf("[%s] t %.4g  strain %.3f/%.3g  mu* %.3f  e %.3f  %.3g particle-steps/s  stage ETA %s%s\n",
                dem::stage_name(run.stage()), s.time, s.shear_strain, sc.protocol.shear_strain, s.mu_eff, s.void_ratio,
                particle_steps_per_second, run.stage() == dem::Stage::relaxation ? "<= " : "",
                format_duration(eta).c_str());
    std::fflush(stdout);
  }

  // The elastic probe's result, when its stage has ended (docs/physics.md, "Elastic probe").
  static void print_probe(const dem::Protocol& run) {
    const dem::ProbeResult& r = run.state().probe;
    if (!r.measured) return;
    std::printf(
        "gouge dem: elastic probe (gamma_p %.3g, delta %.3g, gap %.4g): G = %.5g +- %.2g, M = %.5g +- %.2g, "
        "nu = %.4f +- %.2g, hysteresis %.3g, void ratio change %.2e, coordination change %.2e\n",
        r.shear_strain, r.pressure_step, r.gap, r.shear_modulus, r.shear_modulus_err, r.constrained_modulus,
        r.constrained_modulus_err, r.poisson_ratio, r.poisson_ratio_err, r.hysteresis, r.void_ratio_change,
        r.coordination_change);
    std::fflush(stdout);
  }

  // The final summary; exit_stopped when the energy audit finds the run unreliable.
  int report(const dem::Protocol& run) {
    const io::RunSummary sum = io::summarize(run, "finished");
    const auto& cs = sum.critical;
    const bool reliable = sum.status == "finished";
    std::printf("gouge dem: %s after %lld steps\n", reliable ? "finished" : "unreliable",
                static_cast<long long>(sum.steps));
    if (run.state().probe.measured) {
      const dem::ProbeResult& r = run.state().probe;
      std::printf("  elastic probe: G = %.5g +- %.2g, M = %.5g +- %.2g, nu = %.4f +- %.2g\n", r.shear_modulus,
                  r.shear_modulus_err, r.constrained_modulus, r.constrained_modulus_err, r.poisson_ratio,
                  r.poisson_ratio_err);
    }
    if (cs.samples > 0) {
      std::printf("  critical state from shear strain %.3f (%zu samples)\n", cs.start_strain, cs.samples);
      std::printf("  mu_s = %.4f +- %.4f\n  mu_h = %.4f +- %.4f\n", cs.mu_s.mean, cs.mu_s.error, cs.mu_h.mean,
                  cs.mu_h.error);
      std::printf("  energy residual = %.3e of the plate work %.4g\n", cs.energy_residual, cs.plate_work);
      if (parsed_.scene.output.contact_kinematics)
        std::printf("  mean |V_roll| = %.3g, |V_dis| = %.3g, |V_slid| = %.3g, |V_rb| = %.3g, antithetic %.3f\n",
                    cs.mean_abs_rolling.mean, cs.mean_abs_dislocation.mean, cs.mean_abs_sliding.mean,
                    cs.mean_abs_rigid_body.mean, cs.antithetic_fraction.mean);
    } else {
      std::printf("  the shear stage is too short for critical-state averages\n");
    }
    std::printf("  output: %s\n", (options_.output / "run.h5").c_str());
    if (reliable) return exit_done;
    std::fflush(stdout);
    std::cerr << "gouge dem: " << sum.status << "\n"
              << "gouge dem: the figures above are kept in run.h5, whose status is 'unreliable'; do not use them\n";
    return exit_stopped;
  }

  Options options_;
  io::ParsedScene parsed_;
  std::vector<dem::Snapshot> snapshots_;
  std::string run_id_;                     // the run's identity (io/run_identity.hpp), kept through --resume
  std::unique_ptr<InRunRecorder> in_run_;  // with Output/In-run fields
};

CommandLine command_line(Options& o, std::vector<std::string>& overrides) {
  CommandLine c;
  c.name = "dem";
  c.synopsis = {"SCENE.prm [--output DIR] [--resume] [--set 'Section/Entry=value']...",
                "           [--stop-after-steps N] [--threads T]", "--print-parameters"};
  c.description =
      "Runs the shear-cell protocol of SCENE.prm (compression, relaxation, the optional elastic\n"
      "probe, shear) and writes DIR/run.h5 (time series, summary, snapshots, probe),\n"
      "DIR/checkpoint.h5, DIR/used_parameters.prm and, with VTK output on, DIR/snapshots.pvd\n"
      "over DIR/vtk/*.vtp.";
  c.positional = "scene file";
  c.options = {
      {"--output", "DIR", "output folder (default: output)", [&o](const std::string& v) { o.output = v; }},
      {"--resume", "", "continue the run in DIR from its checkpoint", [&o](const std::string&) { o.resume = true; }},
      {"--stop-after-steps", "N", "stop after N more steps, writing a checkpoint (for batch queues)",
       [&o](const std::string& v) { o.stop_after = parse_integer("--stop-after-steps", v, 0, INT64_MAX); }},
      {"--threads", "T",
       "threads that share each step, 1 to 256 (default 1); the run is the\n"
       "same bit for bit for every T, so a run may resume with another T",
       [&o](const std::string& v) { o.threads = static_cast<int>(parse_integer("--threads", v, 1, 256)); }},
  };
  add_set(c, overrides);
  add_print_parameters(c, o.print_parameters);
  return c;
}

}  // namespace

int dem_main(int argc, char** argv) {
  Options o;
  std::vector<std::string> overrides;
  CommandLine c = command_line(o, overrides);
  return run_main(
      c, argc, argv, o.print_parameters, [] { std::fputs(io::default_scene_text().c_str(), stdout); },
      [&](const std::string& scene) {
        o.scene = scene;
        o.overrides = io::parse_overrides(overrides);
        io::ParsedScene parsed = io::read_scene(o.scene, o.overrides);
        return DemRun(o, std::move(parsed)).run();
      },
      std::cout, std::cerr);
}

}  // namespace gouge::apps
