// fe.h5 writer (layout in docs/data-format-fe.md), over the project's HDF5
// layer (io/hdf5_file.hpp), called on one rank; the whole file is rewritten
// atomically at each checkpoint so that it always holds the last converged
// state.
#pragma once

#include "continuum/shear_layer.hpp"

#include <string>
#include <vector>

namespace gouge::continuum
{
struct FeFileContent
{
  std::string                 parameters; // text of the parameter file used
  std::string                 status;     // "completed" or the reason the run stopped
  bool                        completed = false;
  double                      length = 0.0, height = 0.0, normal_pressure = 0.0;
  std::vector<LoadStepRecord> steps;
  std::vector<Profiles>       profiles; // one per step, same y and names
};

void write_fe_file(const std::string &path, const FeFileContent &content);

// Reading back (tests, coupling/): one profile [n_steps][n_y] and one
// load-step column.
std::vector<std::vector<double>> read_fe_profile(const std::string &path, const std::string &name);
std::vector<double>              read_fe_load_steps(const std::string &path, const std::string &name);
std::string                      read_fe_status(const std::string &path);
} // namespace gouge::continuum
