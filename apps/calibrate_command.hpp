#pragma once
// `gouge calibrate RUN.h5 [FIELDS.h5 ...] [--output DIR]`: identifies `gouge fe`'s
// Cosserat Drucker–Prager model from a DEM run (docs/coupling.md, "gouge calibrate")
// and writes DIR/calibration.h5, DIR/calibrated.prm and the table. argv[0] = "calibrate".
#include <string>

namespace gouge::apps {

int calibrate_main(int argc, char** argv);

// The `gouge` executable that runs calibrated.prm through `gouge fe` before calibrate
// hands it over (docs/coupling.md, "The calibrated scene"). gouge's main registers
// itself when it has the FE model; without one, calibrate checks the scene with the
// column at the scene's resolution alone, and says so.
void set_fe_executable(const std::string& path);

}  // namespace gouge::apps
