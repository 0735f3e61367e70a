#pragma once
// `gouge calibrate RUN.h5 [FIELDS.h5 ...] [--output DIR]`: identifies `gouge fe`'s
// Cosserat Drucker–Prager model from a DEM run (docs/coupling.md, "gouge calibrate")
// and writes DIR/calibration.h5, DIR/calibrated.prm and the table. argv[0] = "calibrate".
namespace gouge::apps {

int calibrate_main(int argc, char** argv);

}  // namespace gouge::apps
