#pragma once
// `gouge cg RUN.h5 [options] [--output DIR]`: coarse-grains a DEM run into fields.h5,
// profiles.csv and (with VTK) fields.pvd / .vti. argv[0] = "cg".
namespace gouge::apps {

int cg_main(int argc, char** argv);

}  // namespace gouge::apps
