#pragma once
// The scene of the benchmark drivers: the paper's cell prepared fast (a large
// preparation viscosity), then a shear stage that never finishes, so that drivers time
// or replay blocks of steps. The same for every driver, so their figures compare.
#include "dem/scene.hpp"

namespace gouge::dem {

inline SceneParameters shear_benchmark_scene(double friction, double shear_velocity) {
  SceneParameters scene;
  scene.material.contact.friction = friction;
  scene.loading.shear_velocity = shear_velocity;
  scene.protocol.preparation_viscosity = 1e-2;
  scene.protocol.compression_time = 2000;
  scene.protocol.relaxation_kinetic_energy = 1e-9;
  // A frictionless packing compacts under the large viscosity for ~35 000 time units
  // before it comes to rest; a frictional one is at rest far sooner.
  scene.protocol.relaxation_max_time = 1e5;
  scene.protocol.shear_strain = 1e9;  // never finishes
  scene.output.samples_per_strain = 1000;
  return scene;
}

}  // namespace gouge::dem
