// fe.h5, the file between `gouge fe` and the later stages (layout in
// docs/data-format-fe.md), over the project's HDF5 layer (io/hdf5_file.hpp).
// The writer is called on one rank; the whole file is rewritten atomically at
// each checkpoint so that it always holds the last converged state. The
// reader gives back everything the writer stored. No deal.II: part of
// gouge_continuum_core, usable by calibration and comparison without the FE.
#pragma once

#include "continuum/fe_records.hpp"

#include <string>
#include <vector>

namespace gouge::continuum {
struct FeFileContent {
  std::string parameters;  // text of the parameter file used
  std::string status;      // "completed", "running" or "stopped: <reason>"
  bool completed = false;
  double length = 0.0, height = 0.0, normal_pressure = 0.0;
  std::string run_id;  // the DEM run of a calibrated scene ('Output/Source run id'); empty: none
  std::vector<LoadStepRecord> steps;
  std::vector<Profiles> profiles;  // one per step, same y
};

// Every profile of every step must have y's size (std::invalid_argument otherwise).
void write_fe_file(const std::string& path, const FeFileContent& content);

// The whole file. Throws std::runtime_error naming the file when it is not a
// gouge-fe file of a version this code reads, or a profile is missing.
FeFileContent read_fe_file(const std::string& path);

// Single items, without reading the rest: one profile [n_steps][n_y] by its
// dataset name, one load-step column, the status.
std::vector<std::vector<double>> read_fe_profile(const std::string& path, const std::string& name);
std::vector<double> read_fe_load_steps(const std::string& path, const std::string& name);
std::string read_fe_status(const std::string& path);
}  // namespace gouge::continuum
