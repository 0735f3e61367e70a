#include "coupling/scene_check.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "coupling/calibration_output.hpp"

namespace gouge::coupling {

double required_strain(const CalibrationData& data) {
  double end = data.strain_max;
  for (const ProfileObservation& o : data.profiles) end = std::max(end, o.strain_to);
  return end;
}

SceneLoad default_scene_load(const CalibrationData& data, const CalibrationSettings& settings,
                             const CalibrationResult& result) {
  SceneLoad load;
  const MaterialParameters& m = result.material;
  // The column's cells may be fewer than the 2D layer needs: gouge fe asks for a nodal
  // spacing h/p <= l_c/2 with l_c = min(l, 1/k) (its mesh warning), so the scene gets
  // at least that many cells across the gap.
  const double lc = std::min(m.internal_length, constitutive_law(m).elasticity().boundary_layer_length());
  const double height = unloaded_height(m, data.initial_gap, data.pressure);
  const auto resolving = static_cast<unsigned int>(std::ceil(2.0 * height / lc / settings.degree));
  load.cells_y = std::max(settings.cells, resolving);
  load.required_strain = required_strain(data);
  // Half a percent beyond the last strain the data reach: the FE's strain is its top
  // displacement over its own compacted height, which the pressure step sets only to
  // within the model's elastic approximation of the DEM's gap.
  load.final_strain = 1.005 * load.required_strain;
  load.steps = settings.steps > 0 ? settings.steps
                                  : std::max(10u, static_cast<unsigned int>(std::ceil(load.final_strain / 0.04)));
  return load;
}

SceneTry column_try(const CalibrationData& data, const CalibrationSettings& settings, const MaterialParameters& m,
                    const bool rotation_fixed, const SceneLoad& load) {
  // The fit's cell and load, at the scene's resolution and load path.
  ForwardSettings f = forward_settings(data, settings);
  f.strain_max = load.final_strain;
  f.steps = load.steps;
  f.cells = load.cells_y;
  f.max_cuts = load.max_cuts;
  f.graded_start = false;  // gouge fe's equal steps
  f.rotation_fixed = rotation_fixed;
  const ForwardResult r = simulate(m, f);
  SceneTry t;
  t.ran = true;
  t.completed = r.converged;
  t.strain_reached = r.strain.empty() ? 0.0 : r.strain.back();
  t.message = r.converged ? "completed" : r.failure;
  return t;
}

namespace {
std::string describe(const char* check, const SceneLoad& load, const SceneTry& t) {
  std::ostringstream s;
  s.precision(6);
  s << check << ", " << load.cells_y << " cells, " << load.steps << " load steps to strain " << load.final_strain
    << ": ";
  if (!t.ran)
    s << "not run (" << t.message << ")";
  else if (!t.completed)
    s << "failed at strain " << t.strain_reached << " (" << t.message << ")";
  else
    s << "reached strain " << t.strain_reached;
  return s.str();
}

// A try passes when it ran to its end and reached the data's last strain.
bool covers(const SceneTry& t, const SceneLoad& load) {
  return t.completed && t.strain_reached >= load.required_strain * (1 - 1e-9);
}
}  // namespace

SceneCheck check_scene(const CalibrationData& data, const CalibrationSettings& settings,
                       const CalibrationResult& result, const SceneRunner& fe) {
  SceneCheck c;
  const SceneLoad first = default_scene_load(data, settings, result);
  std::string last_failure;
  for (const unsigned int factor : {1u, 2u, 4u, 8u}) {
    SceneLoad load = first;
    load.steps = first.steps * factor;
    c.load = load;
    const SceneTry column = column_try(data, settings, result.material, result.plate_rotation == "fixed", load);
    c.attempts.push_back(describe("column at the scene's resolution", load, column));
    if (!covers(column, load)) {
      last_failure = c.attempts.back();
      continue;
    }
    if (!fe) {
      c.passed = true;
      return c;
    }
    const SceneTry run = fe(calibrated_scene(data, settings, result, load));
    c.attempts.push_back(describe("gouge fe", load, run));
    if (!run.ran) {  // gouge fe not available here: the column's verdict stands
      c.passed = true;
      return c;
    }
    if (covers(run, load)) {
      c.passed = true;
      c.fe_checked = true;
      return c;
    }
    last_failure = c.attempts.back();
  }
  c.reason = "calibrated.prm does not run through the calibration's window with up to " + std::to_string(c.load.steps) +
             " load steps; last: " + last_failure;
  return c;
}

}  // namespace gouge::coupling
