// The parameters of a scene file of examples/, as `gouge fe` reads them, for the tests
// that run an example (GOUGE_SOURCE_DIR is a compile definition of their executables).
#pragma once

#include <deal.II/base/parameter_handler.h>

#include <string>

#include "continuum/shear_layer_parameters.hpp"

namespace gouge::continuum {

inline ShearLayerParameters example_parameters(const std::string& file) {
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  prm.parse_input(std::string(GOUGE_SOURCE_DIR) + "/examples/" + file);
  ShearLayerParameters p;
  p.parse(prm);
  return p;
}

}  // namespace gouge::continuum
