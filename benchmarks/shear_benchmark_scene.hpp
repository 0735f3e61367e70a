#pragma once
// The scene of the benchmark drivers: the paper's cell prepared fast (a large
// preparation viscosity), then a shear stage that never finishes, so that drivers time
// or replay blocks of steps. The same for every driver, so their figures compare.
#include <cstdio>
#include <string>

#include "dem/protocol.hpp"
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
  // Never finishes, and within the 1e15 steps a stage may take (scene.hpp) for the
  // tallest tiled cells (gap 1e4 R0 at v0 = 5e-4 and dt = 0.05: 4e13 steps).
  scene.protocol.shear_strain = 1e5;
  scene.output.samples_per_strain = 1000;
  return scene;
}

// Compression and relaxation of `run` up to the start of the shear (not timed). Prints
// the protocol's warnings to stderr and `prepared_at_rest<suffix>` (1 or 0): a
// preparation that did not come to rest would time a packing still on the move.
inline void prepare_for_shear(Protocol& run, const std::string& suffix = "") {
  while (run.stage() != Stage::shear) run.advance(10000);
  for (const std::string& w : run.warnings) std::fprintf(stderr, "warning%s: %s\n", suffix.c_str(), w.c_str());
  std::printf("prepared_at_rest%s %d\n", suffix.c_str(), run.warnings.empty() ? 1 : 0);
  run.warnings.clear();
}

}  // namespace gouge::dem
