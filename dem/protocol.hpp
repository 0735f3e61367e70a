#pragma once
// The scene's protocol (paper, section "Effect of particle rotation"): loose random
// packing → compression under p0 → relaxation until the kinetic energy has decayed
// → shear at ±v0 for the scene's shear strain. Samples the observables, takes
// snapshots, and checks that the run stays numerically sound. No I/O: the caller
// drains `pending_snapshots` and writes what it wants between calls to advance().
#include <cstdint>
#include <string>
#include <vector>

#include "shear_cell.hpp"
#include "snapshot.hpp"
#include "time_series.hpp"

namespace gouge::dem {

enum class Stage : int { compression = 0, relaxation = 1, shear = 2, finished = 3 };

const char* stage_name(Stage s);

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

  std::vector<Snapshot> pending_snapshots;  // taken, not yet written
  std::vector<std::string> warnings;        // for the user, not yet shown

 private:
  void on_sample();
  Sample measure() const;
  void begin_stage(Stage s);
  void check_sound(const Sample& s) const;
  std::uint32_t disk_nearest_centre() const;

  SceneParameters scene_;
  ShearCell cell_;
  ProtocolState state_;
  TimeSeries series_;
  double solid_area_ = 0;
};

}  // namespace gouge::dem
