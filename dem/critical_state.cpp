#include "critical_state.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iterator>
#include <limits>
#include <utility>

namespace gouge::dem {

std::size_t mser_truncation(const std::vector<double>& x) {
  const std::size_t batch = 5;
  std::vector<double> b(x.size() / batch);
  for (std::size_t i = 0; i < b.size(); ++i) {
    double s = 0;
    for (std::size_t k = 0; k < batch; ++k) s += x[i * batch + k];
    b[i] = s / batch;
  }
  if (b.size() < 4) return 0;
  // Suffix sums give every truncation's mean and variance in one pass.
  double best = std::numeric_limits<double>::infinity();
  std::size_t best_d = 0;
  double sum = 0, sum2 = 0;
  std::vector<double> s1(b.size() + 1, 0), s2(b.size() + 1, 0);
  for (std::size_t i = b.size(); i-- > 0;) {
    sum += b[i];
    sum2 += b[i] * b[i];
    s1[i] = sum;
    s2[i] = sum2;
  }
  for (std::size_t d = 0; d <= b.size() / 2; ++d) {
    const double n = static_cast<double>(b.size() - d);
    const double m = s1[d] / n;
    const double ss = s2[d] - n * m * m;
    const double mser = ss / (n * n);
    if (mser < best) {
      best = mser;
      best_d = d;
    }
  }
  return best_d * batch;
}

CriticalState critical_state(const TimeSeries& series, double shear_velocity) {
  CriticalState cs;
  std::size_t first = 0;
  // The shear rows follow the preparation's (0, 1) and the elastic probe's (4).
  while (first < series.size() && series[first].stage != stage_value(Stage::shear)) ++first;
  if (series.size() - first < 20) return cs;

  std::vector<double> mu;
  for (std::size_t i = first; i < series.size(); ++i) mu.push_back(series[i].mu_eff);
  const std::size_t d = mser_truncation(mu);
  cs.first_sample = first + d;
  cs.samples = series.size() - cs.first_sample;
  cs.start_strain = series[cs.first_sample].shear_strain;

  std::vector<double> window(mu.begin() + static_cast<std::ptrdiff_t>(d), mu.end());
  cs.mu_s = stats::block_average(window);
  double fn = 0;
  for (std::size_t i = cs.first_sample; i < series.size(); ++i) fn += series[i].force_normal;
  cs.mean_force_normal = fn / static_cast<double>(cs.samples);
  // A plate that carried no load (a wall too heavy to reach the layer in the
  // preparation) has no mu_h: it stays 0, as mu_s of a stage too short for averages.
  if (cs.mean_force_normal > 0) {
    std::vector<double> q;
    for (std::size_t i = cs.first_sample; i < series.size(); ++i)
      q.push_back(series[i].power / (cs.mean_force_normal * 2 * shear_velocity));
    cs.mu_h = stats::block_average(q);
  }
  auto window_of = [&](double Sample::*member) {
    std::vector<double> w;
    for (std::size_t i = cs.first_sample; i < series.size(); ++i) w.push_back(series[i].*member);
    return stats::block_average(w);
  };
  cs.mean_abs_rolling = window_of(&Sample::mean_abs_rolling);
  cs.mean_abs_dislocation = window_of(&Sample::mean_abs_dislocation);
  cs.mean_abs_sliding = window_of(&Sample::mean_abs_sliding);
  cs.mean_abs_rigid_body = window_of(&Sample::mean_abs_rigid_body);
  cs.antithetic_fraction = window_of(&Sample::antithetic_fraction);

  // Energy audit over the whole shear stage: plate work = dissipation + Δ(stored).
  const Sample& a = series[first];
  const Sample& b = series.back();
  EnergyTerms& t = cs.terms;
  t.drive_work = b.drive_work - a.drive_work;
  t.load_work = b.load_work - a.load_work;
  t.friction_heat = b.heat - a.heat;
  t.viscous_dissipation = b.viscous_dissipation - a.viscous_dissipation;
  t.rolling_dissipation = b.rolling_dissipation - a.rolling_dissipation;
  t.elastic_energy = b.elastic_energy - a.elastic_energy;
  t.kinetic_energy = b.kinetic_energy - a.kinetic_energy;
  cs.plate_work = t.drive_work + t.load_work;
  const double dissipated = t.friction_heat + t.viscous_dissipation + t.rolling_dissipation;
  const double stored = t.elastic_energy + t.kinetic_energy;
  cs.energy_residual = cs.plate_work != 0 ? (cs.plate_work - dissipated - stored) / cs.plate_work : 0;
  return cs;
}

std::string energy_audit_failure(const CriticalState& cs, double time_step, double contact_duration) {
  if (cs.samples == 0 || std::abs(cs.energy_residual) <= energy_audit_bound) return {};
  const EnergyTerms& t = cs.terms;
  const double w = cs.plate_work;
  // The balance cannot tell which term is wrong, only which side is too large: the
  // terms are listed, and the largest on that side is named.
  const std::pair<const char*, double> out[] = {{"the friction heat", t.friction_heat},
                                                {"the viscous dissipation", t.viscous_dissipation},
                                                {"the rolling dissipation", t.rolling_dissipation},
                                                {"the change of elastic energy", t.elastic_energy},
                                                {"the change of kinetic energy", t.kinetic_energy}};
  std::size_t largest = 0;
  for (std::size_t k = 1; k < std::size(out); ++k)
    if (out[k].second / w > out[largest].second / w) largest = k;
  char text[900];
  std::snprintf(text, sizeof text,
                "the energy audit does not close: over the shear stage the plates put in %.4g (drive %.3g, load %.3g); "
                "per unit of it the friction heat is %.4f, the viscous dissipation %.4f, the rolling dissipation "
                "%.4f, the change of elastic energy %.4f and of kinetic energy %.4f, leaving a residual of %.3g, "
                "beyond the bound %.2g. ",
                w, t.drive_work, t.load_work, t.friction_heat / w, t.viscous_dissipation / w, t.rolling_dissipation / w,
                t.elastic_energy / w, t.kinetic_energy / w, cs.energy_residual, energy_audit_bound);
  std::string message = text;
  if (cs.energy_residual < 0) {
    std::snprintf(text, sizeof text,
                  "More energy went out than the plates put in: the integration created energy, most of it seen in %s. "
                  "The time step is 1/%.3g of a contact duration; accurate runs use 1/10 or less (docs/accuracy.md).",
                  out[largest].first, contact_duration / time_step);
  } else {
    std::snprintf(text, sizeof text,
                  "Energy went missing that no dissipation term accounts for (largest term: %s): a force without "
                  "its work in the audit.",
                  out[largest].first);
  }
  return message + text;
}

}  // namespace gouge::dem
