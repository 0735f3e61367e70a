#pragma once
// The scene's protocol (paper, section "Effect of particle rotation"): loose random
// packing → compression under p0 → relaxation until the kinetic energy has decayed
// → (optionally) the elastic probe → shear at ±v0 for the scene's shear strain. Samples the observables, takes
// snapshots, and checks that the run stays numerically sound. No I/O: the caller
// drains `pending_snapshots` and writes what it wants between calls to advance().
#include <array>
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "critical_state.hpp"
#include "shear_cell.hpp"
#include "snapshot.hpp"
#include "time_series.hpp"

namespace gouge::dem {

// The integers are those of run.h5's time series and of checkpoints: they never change.
// The elastic probe runs between relaxation and shear but came later, hence 4.

// The elastic probe (docs/physics.md, "Elastic probe"): nine phases of equal length,
// ramps (smooth, half-cosine in time) and holds, each probe_samples_per_phase samples:
//   0 hold at the reference      1 ramp the plate offset 0 → γ_p h   2 hold (sheared)
//   3 ramp the offset back to 0  4 hold (reversed)                   5 ramp the load p0 → p0 (1 + δ)
//   6 hold (loaded)              7 ramp the load back to p0          8 hold (restored)
// A hold is measured over its second half (the first lets the ramp's transient decay).
inline constexpr int probe_phases = 9;
inline constexpr std::int64_t probe_samples_per_phase = 128;
inline constexpr std::size_t probe_hold_count = 5;

// One hold: means over its second half, errors by block averaging (critical_state.hpp).
struct ProbeHold {
  MeanWithError stress;  // τ = F_t / L of the top plate (F_t resists its motion to +x)
  MeanWithError gap;     // h = top wall - bottom wall
  double void_ratio = 0, coordination = 0;
};

// What the probe measured (run.h5 /probe, docs/data-format.md).
struct ProbeResult {
  bool measured = false;
  double shear_modulus = 0, shear_modulus_err = 0;              // G = Δτ / γ_p
  double constrained_modulus = 0, constrained_modulus_err = 0;  // M = Δp / (-Δh / h)
  double poisson_ratio = 0, poisson_ratio_err = 0;              // plane strain: (M - 2G) / (2 (M - G))
  double shear_strain = 0;                                      // γ_p
  double pressure_step = 0;                                     // δ
  double gap = 0;                                               // h of the reference hold
  double pressure = 0;                                          // p0 = load / L
  double hysteresis = 0;                                        // |τ reversed - τ reference| / Δτ
  double void_ratio_change = 0;                                 // restored hold - reference hold
  double coordination_change = 0;                               // restored hold - reference hold
};

// The moduli from the five holds (0 reference, 1 sheared, 2 reversed, 3 loaded,
// 4 restored): G from both shear legs against the mean of the holds before and after,
// Δτ = τ_1 - (τ_0 + τ_2) / 2; M likewise with h_ref = (h_2 + h_4) / 2, Δh = h_3 - h_ref.
// Errors: the holds' standard errors, independent, propagated to first order.
ProbeResult probe_result(const std::array<ProbeHold, probe_hold_count>& holds, double shear_strain,
                         double pressure_step, double pressure);

// Everything besides the cell that a checkpoint must hold to continue bit for bit.
struct ProtocolState {
  Stage stage = Stage::compression;
  double stage_start_time = 0;
  std::int64_t next_sample_step = 1;
  std::int64_t sample_interval = 1;
  std::int64_t samples_in_stage = 0;
  std::int64_t samples_per_snapshot = 1;
  bool record_contacts_next = true;
  double initial_top_y = 0;
  std::uint32_t tracer = 0;                      // disk whose acceleration is the acoustic emission
  bool relaxed = true;                           // false: relaxation ran out of time
  std::vector<double> reference_x, reference_y;  // unwrapped positions at shear start
  // The elastic probe (stage probe): its first step, the load p0 L it starts from, the
  // holds measured so far, and at its end the result.
  std::int64_t probe_start_step = 0;
  double probe_load = 0;
  std::array<ProbeHold, probe_hold_count> probe_holds{};
  ProbeResult probe;
};

class Protocol {
 public:
  // A new run from the loose packing of `scene` (validated here).
  explicit Protocol(const SceneParameters& scene);
  // A run resumed from a checkpoint.
  Protocol(const SceneParameters& scene, CellState cell, ProtocolState protocol, TimeSeries series);

  // Advances at most `max_steps` steps or until the protocol is finished; returns the
  // number of steps done. Throws InstabilityError with a diagnosis.
  std::int64_t advance(std::int64_t max_steps);

  bool finished() const { return state_.stage == Stage::finished; }
  Stage stage() const { return state_.stage; }
  // Shear strain still to go, or model time for the preparation stages, as a fraction done.
  double stage_progress() const;

  const ShearCell& cell() const { return cell_; }
  // Threads that share each step; results do not depend on the count (ShearCell).
  void set_threads(int threads) { cell_.set_threads(threads); }
  const ProtocolState& state() const { return state_; }
  const TimeSeries& series() const { return series_; }
  const SceneParameters& scene() const { return scene_; }

  // An observer of the shear stage (the in-run fields, docs/homogenization.md): called
  // after every step of the shear stage whose count is a multiple of `interval`, with
  // the snapshot of that step (contacts and kinematics as a regular snapshot's). The
  // steps are a function of the step count alone, so a resumed run calls it at the same
  // steps; the observation changes no trajectory. Not part of the checkpoint: the
  // observer keeps its own state. interval < 1 or an empty function: none. With a
  // window [strain_from, strain_to] of shear strain, the steps whose strain cannot fall
  // in it are not observed (no snapshot is taken, no contact list kept): the observer
  // sees every step in the window and a few just outside, which it filters itself.
  using ShearObserver = std::function<void(const Snapshot&)>;
  void set_shear_observer(std::int64_t interval, ShearObserver observer, double strain_from = -1e300,
                          double strain_to = 1e300) {
    observer_interval_ = interval;
    observer_ = std::move(observer);
    observer_from_ = strain_from;
    observer_to_ = strain_to;
  }

  std::vector<Snapshot> pending_snapshots;  // taken, not yet written
  std::vector<std::string> warnings;        // for the user, not yet shown

 private:
  std::int64_t advance_steps(std::int64_t max_steps);
  // The cause of an instability that its diagnosis may not name ("" when none is seen).
  std::string likely_cause() const;
  void on_sample();
  // In the probe: sets the plate drive and the load for the next step from the step
  // count; true in a ramp, where they change every step.
  bool drive_probe();
  void end_probe_phase(std::int64_t phase);
  void start_shear(const Sample& s);
  std::int64_t probe_phase_steps() const { return state_.sample_interval * probe_samples_per_phase; }
  Sample measure() const;
  void begin_stage(Stage s);
  // The contacts' friction of the stage: the preparation's (when set) before the probe
  // and the shear, the material's from then on.
  void apply_stage_friction();
  void check_sound(const Sample& s) const;
  std::uint32_t disk_nearest_centre() const;

  bool observing() const { return observer_ && observer_interval_ > 0 && state_.stage == Stage::shear; }

  SceneParameters scene_;
  ShearCell cell_;
  std::int64_t observer_interval_ = 0;
  ShearObserver observer_;
  double observer_from_ = -1e300, observer_to_ = 1e300;
  ProtocolState state_;
  TimeSeries series_;
  double solid_area_ = 0;
};

}  // namespace gouge::dem
