#pragma once
// fields.h5: the coarse-grained fields of a run (layout: docs/data-format-cg.md),
// written by `gouge cg` and read back by later stages (coupling/) and tests.
#include <filesystem>
#include <string>
#include <vector>

#include "coarse_grain.hpp"

namespace gouge::homogenization {

// Written atomically. `source` (the run file), `run_id` (its identity,
// io/run_identity.hpp) and `options_text` are stored as root attributes.
void write_fields_file(const std::filesystem::path& path, const CoarseGrainResult& result, const std::string& source,
                       const std::string& run_id, const std::string& options_text);

// Everything fields.h5 holds, in the shapes of CoarseGrainResult: 2D fields are
// ny × nx, row-major, as `grid`; profiles have `profile.n` bins.
struct FieldsFile {
  std::string source, options;     // the run file and the command line that made it
  std::string run_id;              // the run's identity; empty in files written before it
  FieldSet fields = all_fields();  // those in the file (root attribute fields; all if absent); the others are empty
  std::string kernel;              // "gaussian", "lucy", "heaviside"
  double width = 0, gaussian_cutoff = 0, support_2d = 0, support_1d = 0;
  double density = 0, mean_radius = 0;
  Grid2D grid;
  Profile profile;
  std::vector<double> x, y, profile_y;  // node and bin coordinates as written
  std::vector<SnapshotInfo> window;     // the snapshots averaged (stage is not stored: 0)
  Fields grid_mean, profile_mean;
  bool has_profile_noise = false;  // /profile_error present
  ProfileNoise profile_noise;
  std::vector<Fields> grid_snapshots, profile_snapshots;  // empty unless asked for and present
};

// Throws io::InputError naming the file and what is missing or inconsistent (not a
// fields file, a field of its selection absent, a dataset of the wrong size). Only the
// fields of the file's selection are read; the others are empty.
FieldsFile read_fields_file(const std::filesystem::path& path, bool with_snapshots = false);

// For the readers of fields.h5 (gouge calibrate, gouge compare): throws io::InputError
// naming the fields of `needed` that `file` (read from `path`) lacks, because gouge cg
// wrote it with --fields, and the --fields to rerun it with. `reader` names the reader.
void require_fields(const FieldsFile& file, const std::vector<Field>& needed, const std::string& path,
                    const std::string& reader);

}  // namespace gouge::homogenization
