#pragma once
// What `gouge calibrate` writes (layout: docs/data-format-calibration.md): calibration.h5
// (every estimate, the fit, its diagnostics, the data and the model over it, the inputs'
// hashes), calibrated.prm (a complete `gouge fe` scene of the DEM's cell with the
// calibrated material) and the printed table.
#include <filesystem>
#include <ostream>
#include <string>
#include <vector>

#include "coupling/calibration.hpp"
#include "coupling/scene_check.hpp"

namespace gouge::coupling {

struct CalibrationInputs {
  std::string run, command_line;
  std::vector<std::string> fields;
};

// FNV-1a 64 of a file's bytes, as 16 hex digits: enough to tell which inputs made a result.
std::string file_hash(const std::filesystem::path& path);

void write_calibration_file(const std::filesystem::path& path, const CalibrationInputs& inputs,
                            const CalibrationData& data, const CalibrationSettings& settings,
                            const CalibrationResult& result, const SceneCheck& scene_check);

// The `gouge fe` scene: the DEM's cell (L, its gap at the shear's start as H, p0, the plates'
// displacement over the run's strain, ω = 0 at the plates, top velocity 2 v0 so that the
// FE's rates are the DEM's) with the calibrated material.
std::string calibrated_scene(const CalibrationData& data, const CalibrationSettings& settings,
                             const CalibrationResult& result, const SceneLoad& load);

// parameter | value ± error | identified | note, and the direct estimates.
void print_calibration_table(std::ostream& out, const CalibrationResult& result);

}  // namespace gouge::coupling
