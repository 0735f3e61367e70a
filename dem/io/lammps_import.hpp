#pragma once
// The dumps and series of a LAMMPS run of an exported deck (lammps_deck.hpp) as Gouge's
// time series and snapshots, in run.h5's order and conventions (docs/lammps.md,
// "Import"). Trusts nothing: a missing, truncated or inconsistent file throws
// InputError naming the file, the line or the value, and what was expected.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/io/lammps_deck.hpp"
#include "dem/scene.hpp"
#include "dem/snapshot.hpp"
#include "dem/time_series.hpp"

namespace gouge::io {

struct ImportedRun {
  LammpsExport info;
  dem::TimeSeries series;  // the shear stage, one row per sample from its start
  std::vector<dem::Snapshot> snapshots;
  // The series columns LAMMPS does not measure (NaN in the series): the frictional power
  // and heat, the springs' energy, the viscous work, the acoustic emission, the sliding
  // fraction.
  std::vector<std::string> unmeasured;
  std::string engine;  // "LAMMPS (29 Sep 2021 - Update 2)", from log.lammps when present
};

// Reads the export folder `dir` after `lmp -in in.gouge` ran in it. `scene` is the
// exported scene (DIR/scene.prm): its contact law gives the tangential displacement
// and the sliding flag, its output settings the contact kinematics.
ImportedRun import_lammps(const std::filesystem::path& dir, const dem::SceneParameters& scene);

}  // namespace gouge::io
