#pragma once
// The measured error models of the DEM's speed/accuracy knobs (docs/accuracy.md), as
// `gouge advise` and `gouge dem`'s start-up warning use them. The numbers are those of
// docs/accuracy/error_model.csv (written by scripts/accuracy_tables.py from the study's
// runs), compiled in: nothing here is a guess, and a knob outside the measured range is
// said to be so rather than extrapolated silently.
#include <optional>
#include <string>
#include <vector>

#include "dem/scene.hpp"

namespace gouge::apps {

struct ModelEntry {
  std::string quantity;  // mu_s, mu_h, mean_abs_*, or "all"
  double mu = 0;         // microscopic friction of the runs; NaN: every μ
  std::string rotation;  // "true", "false", or "" (every scene)
  std::string term;
  double value = 0, error = 0;
};

struct ModelValue {
  double value = 0, error = 0;
  bool outside = false;  // μ outside the measured ones: the nearest measured value
};

struct ErrorModel {
  std::vector<ModelEntry> entries;
  // The term for (quantity, μ, rotation), linear in log μ between the measured μ.
  std::optional<ModelValue> at(const std::string& quantity, double mu, bool rotation, const std::string& term) const;
  // A term measured once for every scene (quantity "all", no μ).
  std::optional<double> global(const std::string& term) const;
  std::vector<double> measured_mu(const std::string& quantity, bool rotation) const;
};

ErrorModel parse_error_model(const std::string& csv);
const ErrorModel& measured_error_model();  // docs/accuracy/error_model.csv as compiled in

// The gap of a scene's cell under p0, from the measured solid fraction of sheared packings.
double estimated_gap(const dem::SceneParameters& scene, const ErrorModel& model);
// I = γ̇ d sqrt(ρ / p0), γ̇ = 2 v0 / gap, d the mean diameter.
double inertial_number(const dem::SceneParameters& scene, double gap);

// The expected relative error of a critical-state quantity (mu_s or mu_h) of a scene,
// one standard deviation, by source, and the CPU time of the run on this machine.
struct ErrorBudget {
  double rate = 0;         // bias of a finite v0 against the quasi-static limit
  double statistics = 0;   // of the time average over the strain averaged
  double time_step = 0;    // 0 within the measured accurate range
  double total = 0;        // in quadrature
  double cpu_seconds = 0;  // preparation and shear
  std::string dominant;
  std::vector<std::string> notes;  // where the scene lies outside what was measured
};
ErrorBudget predict(const ErrorModel& model, const dem::SceneParameters& scene, const std::string& quantity);

struct Advice {
  bool feasible = false;
  dem::SceneParameters scene;  // the recommended settings
  ErrorBudget budget;
  std::string why_not;  // when not feasible
};
// The cheapest v0, time step, strain and cell size (among the measured sizes, the
// cell's aspect kept) whose predicted error is within `tolerance`.
Advice advise(const ErrorModel& model, const dem::SceneParameters& scene, const std::string& quantity,
              double tolerance);

// What `gouge dem` and `gouge advise` say at start about a valid scene outside what was
// measured accurate: a time step coarser than the accurate one for its μ and rotation
// (the energy audit at the end decides), an inertial number above the plateau.
std::vector<std::string> measured_range_warnings(const ErrorModel& model, const dem::SceneParameters& scene);
// The coarsest time step, in steps per contact duration, measured accurate for the
// scene's μ and rotation (the nearest measured group; the table's overall value else).
double accurate_steps_per_contact(const ErrorModel& model, const dem::SceneParameters& scene);

}  // namespace gouge::apps
