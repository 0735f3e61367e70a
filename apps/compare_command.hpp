#pragma once
// `gouge compare FE.h5 FIELDS.h5 [--run RUN.h5] [--output DIR]`: the FE Cosserat layer
// against the coarse-grained DEM through one observation operator (coupling/compare.hpp,
// docs/coupling.md "gouge compare"). argv[0] = "compare".
namespace gouge::apps {

int compare_main(int argc, char** argv);

}  // namespace gouge::apps
