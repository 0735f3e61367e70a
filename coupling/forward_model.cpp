#include "coupling/forward_model.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <sstream>

#include "continuum/cosserat_column.hpp"
#include "continuum/void_ratio_profile.hpp"
#include "coupling/observation.hpp"

namespace gouge::coupling {

namespace {
double sin_degrees(const double angle) { return std::sin(angle * std::numbers::pi / 180.0); }

// Profiles needed for the rates, at the Gauss levels.
struct State {
  std::vector<double> ux, w, cosserat, couple;
  double top = 0, height = 0;
};

State state_of(const continuum::CosseratColumn& column, const double height0) {
  const continuum::Profiles p = column.profiles();
  State s;
  s.ux = p[continuum::Profile::displacement_x];
  s.w = p[continuum::Profile::rotation];
  s.cosserat = p[continuum::Profile::cosserat_rotation];
  s.couple = p[continuum::Profile::couple_stress];
  s.top = column.top_displacement();
  s.height = height0 + column.top_displacement_y();
  return s;
}
}  // namespace

continuum::ConstitutiveLaw constitutive_law(const MaterialParameters& m, const double initial_void_ratio) {
  continuum::CosseratElasticity e;
  e.shear_modulus = m.shear_modulus;
  e.poisson_ratio = m.poisson_ratio;
  e.coupling_modulus = m.coupling_modulus;
  e.internal_length = m.internal_length;
  continuum::DruckerPragerCosserat p;  // a1, a2, a3 and the cohesion: FE defaults
  p.friction_coefficient = sin_degrees(m.friction_angle);
  p.residual_friction_coefficient = sin_degrees(m.residual_friction_angle);
  p.friction_hardening = m.friction_hardening;
  p.dilatancy_coefficient = sin_degrees(m.dilatancy_angle);
  if (m.critical_state) {
    p.dilatancy_coefficient = 0;
    p.critical_state.enabled = true;
    p.critical_state.critical_void_ratio = m.critical_void_ratio;
    p.critical_state.initial_void_ratio = initial_void_ratio;
    p.critical_state.dilatancy_rate = m.dilatancy_rate;
    p.critical_state.strength_rate = m.strength_rate;
  }
  return continuum::ConstitutiveLaw(e, p);
}

namespace {
// −ε_yy of the elastic pressure step: p0 / M, M = λ + 2G (uniaxial strain).
double pressure_compaction(const continuum::CosseratElasticity& e, const double pressure) {
  return pressure / (e.lame_lambda() + 2 * e.shear_modulus);
}
double pressure_compaction(const MaterialParameters& material, const double pressure) {
  return pressure_compaction(constitutive_law(material).elasticity(), pressure);
}
}  // namespace

double unloaded_height(const MaterialParameters& material, const double loaded, const double pressure) {
  return loaded / (1 - pressure_compaction(material, pressure));
}

ForwardResult simulate(const MaterialParameters& material, const ForwardSettings& settings) {
  const continuum::ConstitutiveLaw law = constitutive_law(material, settings.initial_void_ratio);
  // A critical-state material `gouge fe` would refuse (a state dilatancy beyond sin ψ = 1
  // at e0, a state strength that makes μ leave [0, 1)) is a failed forward solve, not a
  // material the fit may use.
  try {
    if (material.critical_state) continuum::validate(*law.plasticity());
  } catch (const std::exception& e) {
    ForwardResult out;
    out.failure = std::string("the material is outside the model's range: ") + e.what();
    return out;
  }
  return simulate(law, settings);
}

ForwardResult simulate(const continuum::ConstitutiveLaw& law, const ForwardSettings& settings) {
  ForwardResult out;
  continuum::ColumnSettings cs;
  const double compaction = pressure_compaction(law.elasticity(), settings.pressure);
  if (!(compaction < 0.5)) {
    std::ostringstream why;
    why << "the pressure step compacts the layer by " << compaction << " of its height (p0/M >= 0.5, M = lambda + 2G): "
        << "beyond the small-strain model";
    out.failure = why.str();
    return out;
  }
  cs.height = settings.height / (1 - compaction);  // unloaded_height()
  cs.cells = settings.cells;
  cs.displacement_degree = cs.rotation_degree = settings.degree;
  cs.normal_pressure = settings.pressure;
  cs.rotation_fixed = settings.rotation_fixed;
  cs.relative_tolerance = 1e-11;
  if (!settings.initial_void_ratio_profile.empty())
    cs.initial_void_ratio = [&settings, height = cs.height](const double y) {
      return continuum::void_ratio_at(settings.initial_void_ratio_profile, y / height);
    };
  continuum::CosseratColumn column(law, cs);
  unsigned int iterations = 0;
  if (!column.solve_step(0.0, continuum::Response::elastic, iterations)) {
    out.failure = "the pressure step did not converge";
    return out;
  }
  const double y0 = column.top_displacement_y();
  // The load path: `steps` equal steps, the first two of them in eighths (graded_start).
  // The elastic
  // rise and the peak of μ*(γ) lie there (the rise takes μ* p0/G ≈ 0.01 of strain on the
  // round trips' and the quick cell, a quarter of a default step), and the series'
  // observation, the model's mean over each of the data's bins, needs them resolved.
  const double coarse = settings.strain_max * settings.height / settings.steps;
  std::vector<double> targets;
  for (unsigned int k = 1; k <= settings.steps; ++k)
    for (unsigned int j = 1, parts = settings.graded_start && k <= 2 ? 8 : 1; j <= parts; ++j)
      targets.push_back((k - 1 + static_cast<double>(j) / parts) * coarse);
  std::vector<std::vector<State>> in_window(settings.windows.size());
  std::vector<std::vector<State>> before(settings.windows.size());
  State previous = state_of(column, cs.height);
  for (std::size_t k = 0; k < targets.size(); ++k) {
    // A step Newton cannot take is cut in halves (up to max_cuts times), as `gouge fe` does.
    const double target = targets[k], du = target - (k == 0 ? 0.0 : targets[k - 1]);
    double reached = column.top_displacement();
    unsigned int cuts = 0;
    while (reached < target - 1e-12 * du) {
      const double next = std::min(target, reached + du / (1u << cuts));
      if (column.solve_step(next, continuum::Response::elastoplastic, iterations)) {
        reached = next;
      } else if (column.last_failure() == continuum::StepFailure::singular_tangent) {
        // No smaller step removes a zero-stiffness mode of the tangent.
        std::ostringstream why;
        why << "the column's tangent is singular at shear strain " << next / settings.height << " (a zero-stiffness "
            << "mode, as a perfectly plastic, non-associated flow at psi <= 0 can have): its rate problem is not "
            << "unique for this material";
        out.failure = why.str();
        return out;
      } else if (++cuts > settings.max_cuts) {
        std::ostringstream why;
        why << "Newton failed at shear strain " << next / settings.height << " after " << settings.max_cuts
            << " step cuts";
        out.failure = why.str();
        return out;
      }
    }
    const State now = state_of(column, cs.height);
    const double strain = target / settings.height;
    out.strain.push_back(strain);
    out.mu.push_back(column.force_x() / settings.pressure);
    out.dilation.push_back(column.top_displacement_y() - y0);
    for (std::size_t w = 0; w < settings.windows.size(); ++w) {
      const double from = settings.windows[w].from, to = settings.windows[w].to;
      if (strain - du / settings.height < from - 1e-12 || strain > to + 1e-12) continue;
      if (before[w].empty()) before[w].push_back(previous);
      in_window[w].push_back(now);
    }
    previous = now;
  }
  const continuum::Profiles levels = column.profiles();
  for (std::size_t w = 0; w < settings.windows.size(); ++w) {
    WindowProfiles p;
    // In the layer as the pressure step leaves it, h0 high, as the DEM's gap is measured.
    p.y = loaded_levels(levels.y, cs.height, settings.height);
    p.reference_height = settings.height;
    if (in_window[w].empty()) {
      std::ostringstream why;
      why << "no load step lies in the strain window " << settings.windows[w].from << ":" << settings.windows[w].to;
      out.failure = why.str();
      return out;
    }
    // Rates over the window: the increments from its start to its end per unit of the
    // plate's displacement, i.e. the window's mean rates (the DEM averages its rates
    // over the snapshots of the window likewise).
    const State& a = before[w].front();
    const State& b = in_window[w].back();
    const double dU = b.top - a.top;
    double height = 0;
    for (const State& s : in_window[w]) height += s.height;
    p.height = height / in_window[w].size();
    p.couple_stress.assign(p.y.size(), 0.0);
    for (const State& s : in_window[w])
      for (std::size_t q = 0; q < p.y.size(); ++q)
        p.couple_stress[q] += s.couple[q] / (settings.pressure * in_window[w].size());
    const double dgamma = dU / p.height;  // the DEM's γ̇ dt = 2 v0 dt / h
    for (std::size_t q = 0; q < p.y.size(); ++q) {
      p.velocity.push_back(2.0 * (b.ux[q] - a.ux[q]) / dU - 1.0);
      p.spin.push_back((b.w[q] - a.w[q]) / dgamma);
      p.cosserat_rotation.push_back((b.cosserat[q] - a.cosserat[q]) / dgamma);
    }
    // Between plates at ±v0 a shear layer's velocity stays between theirs; far beyond
    // it the column has followed a zero-stiffness mode of its tangent (a perfectly plastic,
    // non-associated flow at ψ ≤ 0 can have one: the rate problem is not unique there),
    // which its step predictor carries on and no Newton iteration removes.
    for (std::size_t q = 0; q < p.y.size(); ++q)
      if (!(std::abs(p.velocity[q]) < 2)) {
        std::ostringstream why;
        why << "the column's velocity is " << p.velocity[q] << " times the plates' at y = " << p.y[q]
            << " in the window " << settings.windows[w].from << ":" << settings.windows[w].to
            << ": its rate problem is not unique for this material";
        out.failure = why.str();
        return out;
      }
    out.windows.push_back(std::move(p));
  }
  out.converged = true;
  return out;
}

}  // namespace gouge::coupling
