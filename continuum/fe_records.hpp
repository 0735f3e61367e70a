// What a run of the FE model records per converged load step: one row of the
// load-step table and the profiles across the layer. Plain data, no deal.II:
// the model (shear_layer.hpp) fills them, the fe.h5 writer and reader
// (fe_hdf5.hpp) and later stages (calibration, comparison) use them without
// linking the FE code. Layout in docs/data-format-fe.md.
#pragma once

#include "continuum/profile_fields.hpp"

#include <array>
#include <string>
#include <vector>

namespace gouge::continuum {
struct LoadStepRecord {
  unsigned int step = 0;
  double time = 0.0;                // top displacement / top velocity
  double top_displacement = 0.0;    // imposed u_x on the top plate
  double top_displacement_y = 0.0;  // mean u_y of the top plate (compaction < 0, dilation > 0)
  double force_x = 0.0;             // x force the plate exerts on the layer (per unit thickness)
  double force_y = 0.0;             // y force from the internal stresses at the top (= -p0 L in equilibrium)
  unsigned int newton_iterations = 0;
  unsigned int cuts = 0;    // cut level of the step: its size is nominal / 2^cuts
  double band_width = 0.0;  // of the plastic strain increment (0 if none)
};

// x-averaged fields at the y-levels of the Gauss points, one vector per
// Profile (each of y's size once filled).
struct Profiles {
  std::vector<double> y;
  std::array<std::vector<double>, n_profiles> values;

  std::vector<double>& operator[](const Profile p) { return values[profile_index(p)]; }
  const std::vector<double>& operator[](const Profile p) const { return values[profile_index(p)]; }
  // By the name in fe.h5; throws std::out_of_range for a name that is no profile.
  const std::vector<double>& get(const std::string& name) const;
};
}  // namespace gouge::continuum
