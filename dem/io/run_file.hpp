#pragma once
// The run file (run.h5) and the checkpoint (checkpoint.h5) of a DEM run. Layout:
// docs/data-format.md. Both are written atomically.
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "dem/critical_state.hpp"
#include "io/hdf5_file.hpp"
#include "io/run_identity.hpp"
#include "dem/protocol.hpp"
#include "dem/snapshot.hpp"

namespace gouge::io {

struct RunSummary {
  dem::CriticalState critical;
  // running, finished, unreliable: <why> (finished, energy audit open), or unstable: <diagnosis>
  std::string status = "running";
  bool relaxed = true;
  std::int64_t steps = 0;
};

// With status "finished", the energy audit decides: beyond dem::energy_audit_bound the
// status becomes "unreliable: <diagnosis>".
RunSummary summarize(const dem::Protocol& run, std::string status);

// Everything the run has produced so far: parameters, time series, summary, snapshots.
// One snapshot's group: its name under /snapshots ("NNNNNN", index in file order) and
// its layout (docs/data-format.md). Also used by tests that write synthetic runs.
std::string snapshot_name(std::size_t index);
void write_snapshot(const Hdf5Object& group, const dem::Snapshot& s);

// `run_id`: the run's identity (io/run_identity.hpp), a root attribute of both files.
void write_run_file(const std::filesystem::path& path, const std::string& parameters_text, const dem::Protocol& run,
                    const RunSummary& summary, const std::vector<dem::Snapshot>& snapshots, const std::string& run_id);

// What a run file holds besides its summary and snapshots, for a run of another engine
// too (gouge import-lammps, dem/io/lammps_import.hpp).
struct RunContents {
  const dem::SceneParameters& scene;
  const dem::TimeSeries& series;
  std::size_t free_disks = 0, plate_disks = 0;
  const dem::ProbeResult* probe = nullptr;  // written when measured
  bool series_kinematics = false;           // the series has the kinematics columns
  bool series_budget = false;               // and the dissipation budget's (gouge dem's engine only)
  // A run of another engine: its name (root attribute `engine`; empty: gouge dem) and
  // the series columns it did not measure (NaN, listed in /timeseries@not_measured).
  std::string engine;
  std::vector<std::string> unmeasured;
};
void write_run_file(const std::filesystem::path& path, const std::string& parameters_text, const RunContents& run,
                    const RunSummary& summary, const std::vector<dem::Snapshot>& snapshots, const std::string& run_id);

// What read_snapshots reads of each snapshot: everything, or the disks' positions,
// radii, velocities, spins and kinds alone (no displacements, no contacts).
enum class SnapshotParts { all, disks };
std::vector<dem::Snapshot> read_snapshots(const std::filesystem::path& run_file, std::int64_t up_to_step,
                                          SnapshotParts parts = SnapshotParts::all);

// What the later stages read of a run (gouge compare and calibrate, coupling/): the
// shear stage's rows of the series they use, the cell's constants, the summary and the
// probe. The one reader of run.h5 beyond the snapshots; it trusts nothing: the format,
// every column's extent (that of /timeseries/stage) and every value, each failure an
// InputError naming the file, the dataset and what was expected (docs/data-format.md).
struct RunRecord {
  std::string path;    // absolute
  std::string run_id;  // the run's identity (io/run_identity.hpp); empty in files before it
  std::string status;  // /summary@status
  double shear_velocity = 0, pressure = 0, cell_length = 0;  // v0, p0, L
  double mean_radius = 1;                                    // R0 (1 in files before the attribute)
  bool rotation = true;
  // The shear stage (dem::Stage::shear), one entry per sample.
  std::vector<double> shear_strain, mu_eff, plate_top_y, plate_bottom_y;
  std::vector<double> void_ratio;  // empty where the file has no /timeseries/void_ratio
  // /summary (gouge dem writes it always; the comparison reads a run without it)
  bool has_summary = false;
  double mu_s = 0, mu_s_err = 0, critical_state_start_strain = 0;
  std::optional<dem::ProbeResult> probe;  // /probe, when the elastic probe ran
};
RunRecord read_run_record(const std::filesystem::path& path);
dem::TimeSeries read_time_series(const std::filesystem::path& run_file);

// The full state of a run, enough to continue it bit for bit. `extra` writes into the same
// file, inside its atomic write, the state of what observes the run (the in-run fields,
// homogenization/in_run_fields_hdf5.hpp): groups of its own, read by its own functions.
void write_checkpoint(const std::filesystem::path& path, const std::string& parameters_text, const dem::Protocol& run,
                      const std::string& run_id, const std::function<void(const Hdf5Object& file)>& extra = {});

struct Checkpoint {
  std::string parameters_text;
  std::string run_id;  // empty in checkpoints written before run ids
  dem::CellState cell;
  dem::ProtocolState protocol;
  dem::TimeSeries series;
};
// Trusts nothing in the file (DESIGN.md, "Files and processes"): every count, length,
// index and enum is checked against the others before it is used, and a file that does
// not hold together throws io::InputError naming the file, the dataset or attribute, its
// value and what was expected (docs/stability.md, "Files and processes").
Checkpoint read_checkpoint(const std::filesystem::path& path);
// What the scene a checkpoint is resumed with determines, checked likewise: the number
// of free disks, x inside the cell, radii from the scene's range, the disks between the
// walls, a gap not beyond the loose packing's, the contact law's history size.
void validate_checkpoint(const Checkpoint& c, const dem::SceneParameters& scene, const std::filesystem::path& path);

}  // namespace gouge::io
