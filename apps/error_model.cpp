#include "error_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>
#include <stdexcept>

namespace gouge::apps {

extern const char* const error_model_csv;  // generated from docs/accuracy/error_model.csv

namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
// The energy residual grows as dt²: a step 10 % coarser than the accurate one measured
// has a residual 21 % larger, still well inside the audit's bound where that one was
// measured accurate (|residual| < 0.002, a fifth of the bound).
constexpr double coarsest_accurate_step = 1.1;

double number(const std::string& text) {
  if (text.empty() || text == "nan") return nan;
  return std::stod(text);
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::string cell;
  std::istringstream in(line);
  while (std::getline(in, cell, ',')) out.push_back(cell);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

// ⟨r²⟩ / R0² of radii uniform in [a, b] R0.
double mean_square_radius(const dem::CellParameters& c) {
  const double a = c.min_radius_factor, b = c.max_radius_factor;
  return b > a ? (b * b * b - a * a * a) / (3 * (b - a)) : a * a;
}

double mean_diameter(const dem::SceneParameters& s) {
  return (s.cell.min_radius_factor + s.cell.max_radius_factor) * s.material.contact.mean_radius;
}

// The relative error of `quantity` per √(strain averaged × N/400): the runs' block-average
// errors, corrected to the scatter of independent windows (docs/accuracy.md).
std::optional<double> statistics_coefficient(const ErrorModel& model, const std::string& quantity, double mu,
                                             bool rotation) {
  const auto stat = model.at(quantity, mu, rotation, "relative_error_sqrt_strain_400");
  if (!stat) return std::nullopt;
  return stat->value * model.global("block_error_underestimate").value_or(1.0);
}

}  // namespace

ErrorModel parse_error_model(const std::string& csv) {
  ErrorModel m;
  std::istringstream in(csv);
  std::string line;
  bool header = true;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    if (header) {
      header = false;
      continue;
    }
    const std::vector<std::string> c = split(line);
    if (c.size() != 6) throw std::runtime_error("error model: a row without 6 columns: '" + line + "'");
    m.entries.push_back({c[0], number(c[1]), c[2], c[3], number(c[4]), number(c[5])});
  }
  return m;
}

const ErrorModel& measured_error_model() {
  static const ErrorModel m = parse_error_model(error_model_csv);
  return m;
}

std::vector<double> ErrorModel::measured_mu(const std::string& quantity, bool rotation) const {
  std::vector<double> mus;
  const std::string rot = rotation ? "true" : "false";
  for (const ModelEntry& e : entries)
    if (e.quantity == quantity && e.rotation == rot && e.term == "plateau" && std::isfinite(e.mu)) mus.push_back(e.mu);
  std::sort(mus.begin(), mus.end());
  mus.erase(std::unique(mus.begin(), mus.end()), mus.end());
  return mus;
}

std::optional<ModelValue> ErrorModel::at(const std::string& quantity, double mu, bool rotation,
                                         const std::string& term) const {
  const std::string rot = rotation ? "true" : "false";
  std::vector<const ModelEntry*> found;
  for (const ModelEntry& e : entries)
    if (e.quantity == quantity && e.rotation == rot && e.term == term && std::isfinite(e.mu) && std::isfinite(e.value))
      found.push_back(&e);
  if (found.empty()) return std::nullopt;
  std::sort(found.begin(), found.end(), [](auto* a, auto* b) { return a->mu < b->mu; });
  const auto away = [mu](const ModelEntry* e) { return std::abs(std::log(mu / e->mu)) > 1e-9; };
  if (found.size() == 1) return ModelValue{found.front()->value, found.front()->error, away(found.front())};
  if (mu <= found.front()->mu) return ModelValue{found.front()->value, found.front()->error, away(found.front())};
  if (mu >= found.back()->mu) return ModelValue{found.back()->value, found.back()->error, away(found.back())};
  for (std::size_t k = 1; k < found.size(); ++k)
    if (mu <= found[k]->mu) {
      const double t = std::log(mu / found[k - 1]->mu) / std::log(found[k]->mu / found[k - 1]->mu);
      return ModelValue{(1 - t) * found[k - 1]->value + t * found[k]->value,
                        std::max(found[k - 1]->error, found[k]->error), false};
    }
  return std::nullopt;
}

std::optional<double> ErrorModel::global(const std::string& term) const {
  for (const ModelEntry& e : entries)
    if (e.quantity == "all" && e.term == term && e.rotation.empty()) return e.value;
  return std::nullopt;
}

double estimated_gap(const dem::SceneParameters& scene, const ErrorModel& model) {
  const double phi = model.global("solid_fraction").value_or(0.74);
  const double r0 = scene.material.contact.mean_radius;
  const double disk_area = std::numbers::pi * r0 * r0 * mean_square_radius(scene.cell);
  return scene.cell.disk_count * disk_area / (scene.cell.length * phi);
}

double inertial_number(const dem::SceneParameters& scene, double gap) {
  return 2 * scene.loading.shear_velocity / gap * mean_diameter(scene) *
         std::sqrt(scene.material.density / scene.loading.pressure);
}

ErrorBudget predict(const ErrorModel& model, const dem::SceneParameters& scene, const std::string& quantity) {
  ErrorBudget b;
  const bool rot = scene.material.rotation;
  const double mu = scene.material.contact.friction;
  const double gap = estimated_gap(scene, model);
  const double inertial = inertial_number(scene, gap);
  const auto plateau = model.at(quantity, mu, rot, "plateau");
  const auto slope = model.at(quantity, mu, rot, "slope_per_inertial_number");
  const auto stat = statistics_coefficient(model, quantity, mu, rot);
  if (!plateau || !slope || !stat) {
    b.notes.push_back("no error model measured for " + quantity + (rot ? " with rotating disks" : " without rotation"));
    b.total = nan;
    return b;
  }
  const auto format = [](double x) {
    std::ostringstream o;
    o.precision(3);
    o << x;
    return o.str();
  };
  if (plateau->outside)
    b.notes.push_back("mu = " + format(mu) + " lies outside the measured mu; the nearest measured mu's model is used");
  if (const auto fit = model.at(quantity, mu, rot, "plateau_fit_chi2_per_dof"); fit && fit->value > 2) {
    b.notes.push_back("the line mu_s(I) fits this mu and rotation poorly (chi2/dof " + format(fit->value) +
                      "): mu_s depends on I more than linearly (docs/accuracy.md), the rate bias may be larger");
  }
  // The slope's upper 1σ bound: a slope the runs did not resolve still costs its error.
  b.rate = (std::abs(slope->value) + slope->error) * inertial / plateau->value;
  const double start = model.global("critical_state_start_strain").value_or(0.2);
  const double averaged = scene.protocol.shear_strain - start;
  if (averaged <= 0) {
    b.notes.push_back("the shear strain is shorter than the measured start of the critical state");
    b.statistics = nan;
  } else {
    b.statistics = *stat / std::sqrt(averaged * scene.cell.disk_count / 400.0);
  }
  const double t_n = dem::contact_duration(scene);
  const double accurate = accurate_steps_per_contact(model, scene);
  if (scene.integration.time_step > coarsest_accurate_step * t_n / accurate) {
    b.notes.push_back("the time step is 1/" + format(t_n / scene.integration.time_step) +
                      " of a contact duration, coarser than the measured accurate 1/" + format(accurate) +
                      " (its error is not in the total)");
  }
  b.total = std::sqrt(b.rate * b.rate + b.statistics * b.statistics + b.time_step * b.time_step);
  b.dominant = b.rate > b.statistics ? "the shear velocity (rate bias)" : "the strain averaged (statistics)";
  if (const auto lo = model.global("inertial_number_min"); lo && inertial < *lo * 0.999)
    b.notes.push_back("I = " + format(inertial) +
                      " is below the slowest measured run; the rate bias is the linear model's");
  if (const auto hi = model.global("inertial_number_max"); hi && inertial > *hi * 1.001)
    b.notes.push_back("I is above the fastest measured run: the rate bias is extrapolated");

  const double rate = model.global("particle_steps_per_cpu_second").value_or(4e7);
  const double plates = 0.95 * scene.cell.length / scene.material.contact.mean_radius;  // 38 at L = 40
  const double particles = scene.cell.disk_count + plates;
  const double measured_preparation = model.global("preparation_time").value_or(nan);
  // The measured preparation is that of the quick scene's (viscosity 0.01); another one
  // is bounded by its own maximum times.
  double preparation = scene.protocol.compression_time + scene.protocol.relaxation_max_time;
  if (std::abs(scene.protocol.preparation_viscosity - 0.01) < 1e-12 && std::isfinite(measured_preparation))
    preparation = std::min(preparation, measured_preparation);
  const double shear_time = scene.protocol.shear_strain * gap / (2 * scene.loading.shear_velocity);
  b.cpu_seconds = particles * (preparation + shear_time) / scene.integration.time_step / rate;
  return b;
}

Advice advise(const ErrorModel& model, const dem::SceneParameters& scene, const std::string& quantity,
              double tolerance) {
  Advice best;
  best.why_not = "no measured setting reaches the tolerance";
  const auto lo = model.global("inertial_number_min"), hi = model.global("inertial_number_max");
  const double accurate = accurate_steps_per_contact(model, scene);
  const double start = model.global("critical_state_start_strain").value_or(0.2);
  std::vector<int> sizes;
  for (const ModelEntry& e : model.entries)
    if (e.quantity == "all" && e.term == "measured_disks") sizes.push_back(static_cast<int>(e.value));
  if (sizes.empty()) sizes = {scene.cell.disk_count};
  const auto stat = statistics_coefficient(model, quantity, scene.material.contact.friction, scene.material.rotation);
  if (!lo || !hi || !stat) {
    best.why_not = "the error model holds no shear-velocity study for " + quantity;
    return best;
  }
  double cheapest = std::numeric_limits<double>::infinity();
  for (const int n : sizes) {
    dem::SceneParameters s = scene;
    // The cell's aspect kept: L ∝ √N (the study's cells: L = 40 √(N/400) at 400 disks).
    s.cell.length = scene.cell.length * std::sqrt(static_cast<double>(n) / scene.cell.disk_count);
    s.cell.disk_count = n;
    s.integration.time_step = dem::contact_duration(s) / accurate;  // the coarsest step measured accurate
    const double gap = estimated_gap(s, model);
    for (int k = 0; k <= 60; ++k) {
      const double inertial = *lo * std::pow(*hi / *lo, k / 60.0);
      s.loading.shear_velocity =
          inertial * gap / (2 * mean_diameter(s) * std::sqrt(s.material.density / s.loading.pressure));
      ErrorBudget b = predict(model, s, quantity);
      if (!std::isfinite(b.rate) || b.rate >= tolerance) continue;
      // The strain whose statistical error fills what the rate bias leaves.
      const double room = std::sqrt(tolerance * tolerance - b.rate * b.rate);
      const double averaged = *stat * *stat / (room * room) * 400.0 / n;
      s.protocol.shear_strain = std::max(1.0, std::ceil((averaged + start) * 10) / 10);
      b = predict(model, s, quantity);
      if (!(b.total <= tolerance * (1 + 1e-9))) continue;
      try {
        s.validate();
      } catch (const std::exception&) {
        continue;  // e.g. a cell too short for its disks
      }
      if (b.cpu_seconds < cheapest) {
        cheapest = b.cpu_seconds;
        best.feasible = true;
        best.scene = s;
        best.budget = b;
        best.why_not.clear();
      }
    }
  }
  if (best.feasible && best.scene.cell.disk_count != scene.cell.disk_count)
    best.budget.notes.push_back("a cell of " + std::to_string(best.scene.cell.disk_count) + " disks instead of " +
                                std::to_string(scene.cell.disk_count) +
                                ": its finite-size bias is not in the budget (not resolved by the measured cell "
                                "sizes, docs/accuracy.md 'Cell size')");
  return best;
}

double accurate_steps_per_contact(const ErrorModel& model, const dem::SceneParameters& scene) {
  if (const auto v =
          model.at("all", scene.material.contact.friction, scene.material.rotation, "accurate_steps_per_contact"))
    return v->value;
  return model.global("accurate_steps_per_contact").value_or(10);
}

std::vector<std::string> measured_range_warnings(const ErrorModel& model, const dem::SceneParameters& scene) {
  std::vector<std::string> out;
  const double mu = scene.material.contact.friction;
  const bool rot = scene.material.rotation;
  const double t_n = dem::contact_duration(scene), dt = scene.integration.time_step;
  const double accurate = accurate_steps_per_contact(model, scene);
  if (dt > coarsest_accurate_step * t_n / accurate) {
    std::ostringstream w;
    w.precision(4);
    w << "'Time step' = " << dt << " is 1/" << t_n / dt << " of a contact duration (" << t_n
      << "): runs at this mu and rotation were measured accurate up to 1/" << accurate << " (" << t_n / accurate
      << ", docs/accuracy.md); the energy audit at the end will say whether this one is";
    out.push_back(w.str());
  }
  const auto limit = model.at("mu_s", mu, rot, "inertial_number_5pct");
  if (!limit) return out;
  const double gap = estimated_gap(scene, model);
  const double inertial = inertial_number(scene, gap);
  if (inertial > limit->value) {
    std::ostringstream w;
    w.precision(3);
    w << "the inertial number I = " << inertial << " (v0 = " << scene.loading.shear_velocity << ", gap about " << gap
      << ") is above the quasi-static plateau measured for mu = " << mu << (rot ? " with" : " without")
      << " rotation: halving v0 changes mu_s by more than 5 % above I = " << limit->value
      << " (docs/accuracy.md); `gouge advise` gives the v0 for a tolerance";
    out.push_back(w.str());
  }
  return out;
}

}  // namespace gouge::apps
