#pragma once
namespace gouge::apps {
// `gouge advise SCENE.prm [--tolerance T] [--quantity mu_s|mu_h] [--set ...]`: the
// cheapest shear velocity, time step, strain and cell size that keep a critical-state
// quantity within a relative tolerance, from the measured error models
// (apps/error_model.hpp, docs/accuracy.md). argv[0] is "advise".
int advise_main(int argc, char** argv);
}  // namespace gouge::apps
