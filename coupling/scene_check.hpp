#pragma once
// The calibrated scene checked before it is handed over (docs/coupling.md, "The
// calibrated scene"): calibrated.prm must run with `gouge fe` and reach the last strain
// of every window the calibration used, or calibrate says why not (exit 3). Its load
// path is run through the column at the scene's own resolution (its cells, degree, load
// steps and step cuts: the exact 1D reduction of the 2D model), and, where the caller
// can, through `gouge fe` itself; where either fails, the load steps are doubled and the
// scene is tried again.
#include <functional>
#include <string>
#include <vector>

#include "coupling/calibration.hpp"

namespace gouge::coupling {

// What calibrated.prm's Loading and Geometry sections hold.
struct SceneLoad {
  unsigned int cells_y = 0;         // at least the column's, and enough to resolve the length for gouge fe
  unsigned int steps = 0;           // shear steps after the pressure step
  double final_strain = 0;          // the plates' displacement over the loaded gap h0
  unsigned int max_cuts = 6;        // 'Loading/Maximum step cuts' (gouge fe's default)
  double required_strain = 0;       // the last strain the calibration's data reach (series and windows)
};

// The last strain the data reach: the series' last sample or a window's last snapshot.
double required_strain(const CalibrationData& data);

// The default load path: one shear step per 0.04 of strain (or the fit's --steps), to
// the required strain and half a percent beyond, so that the FE's strain (over its own
// compacted height) covers the last snapshot.
SceneLoad default_scene_load(const CalibrationData& data, const CalibrationSettings& settings,
                             const CalibrationResult& result);

// One try of a scene: whether it ran to its end, why not, and the strain it reached.
struct SceneTry {
  bool ran = false;        // false: this check was not available (e.g. no gouge fe in the build)
  bool completed = false;  // reached its last load step
  double strain_reached = 0;
  std::string message;
};

// The calibrated material through the scene's load path in the column at the scene's
// resolution (cells_y, the calibration's degree, `load.steps`, `load.max_cuts`), with
// the plates' rotation condition `rotation_fixed`.
SceneTry column_try(const CalibrationData& data, const CalibrationSettings& settings, const MaterialParameters& m,
                    bool rotation_fixed, const SceneLoad& load);

struct SceneCheck {
  bool passed = false;
  SceneLoad load;                     // the load path that passed (or the last one tried)
  std::vector<std::string> attempts;  // one line per try: which check, how many steps, what happened
  std::string reason;                 // why not, when not passed
  bool fe_checked = false;            // gouge fe itself ran the scene that passed
};

// Tries the scene with the default load path and then with 2, 4 and 8 times its steps:
// first through the column, then through `fe` when given (it runs the scene text with
// gouge fe and reports; a try that was not `ran` leaves the column's verdict).
using SceneRunner = std::function<SceneTry(const std::string& scene_text)>;
SceneCheck check_scene(const CalibrationData& data, const CalibrationSettings& settings,
                       const CalibrationResult& result, const SceneRunner& fe = {});

}  // namespace gouge::coupling
