#pragma once
// What the coarse-graining needs from a DEM run file (run.h5, docs/data-format.md):
// its snapshots, the cell length, the material density and the critical-state start,
// all from datasets and attributes (the parameter text is not parsed).
#include <filesystem>
#include <string>
#include <vector>

#include "dem/snapshot.hpp"

namespace gouge::homogenization {

struct RunInput {
  std::filesystem::path path;
  std::string run_id;                    // the run's identity (io/run_identity.hpp); empty in files before it
  std::vector<dem::Snapshot> snapshots;  // in file order (index = /snapshots/NNNNNN)
  double cell_length = 0;
  double density = 1;                       // /timeseries@density
  bool density_recorded = false;            // false: a file older than that attribute; the DEM default 1 assumed
  double critical_state_start_strain = -1;  // < 0: the run has no critical state
  double pressure = 0, shear_velocity = 0;
  bool contacts_read = true;  // false: the snapshots' contact arrays were left empty
};

// Throws io::InputError for a file that is not a DEM run file (root attribute format
// other than "gouge-dem-run 1"), holds no snapshots or does not hold together, naming the
// file, the dataset or attribute and what was expected: /timeseries@cell_length and
// @density finite and > 0, the snapshots as io::read_snapshots checks them (extents,
// finite numbers, kinds, contact partners), x in [0, L) and radii below L/2. Whatever
// HDF5 cannot read in the file is an io::InputError too. Without `contacts`, only the disks of each
// snapshot are read (for fields that need no contact, coarse_grain.hpp needs_contacts):
// the contacts are most of a snapshot's bytes.
RunInput read_run_input(const std::filesystem::path& run_file, bool contacts = true);

}  // namespace gouge::homogenization
