// The small plastic shear layer of the load-stepping tests (2 x 8 Q2 cells,
// runs in well under a second), shared by physics_load_step_failure.cpp and
// physics_fe_extremes.cpp.
#pragma once

#include "continuum/shear_layer_parameters.hpp"

namespace gouge::continuum {
inline ShearLayerParameters plastic_layer() {
  ShearLayerParameters p;
  p.length = 0.25;
  p.height = 1.0;
  p.cells_x = 2;
  p.cells_y = 8;
  p.elasticity = {100.0, 0.4, 50.0, 0.1};  // nu = 0.4: the K0 pressure step is elastic
  p.plasticity_enabled = true;
  p.plasticity.friction_coefficient = 0.5;
  p.normal_pressure = 1.0;
  p.final_top_displacement = 0.05;  // elastic limit is near 0.005
  p.load_steps = 2;
  p.vtu_interval = 0;
  return p;
}
}  // namespace gouge::continuum
