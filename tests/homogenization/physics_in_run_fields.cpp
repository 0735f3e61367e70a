// The in-run fields (homogenization/in_run_fields.hpp) against what the plates measure,
// on the quick scene (examples/shear_cell_quick.prm) at reduced size: 400 disks, L = 40,
// shear strain 0.6, window 0.2-0.6 in 16 batches, a sample every 500 steps. Each check is
// made per batch (the bulk field minus the independent value over the same strain), so
// that its error is the batch means' standard error of the difference itself:
//   (a) bulk σ_yy = F_n / L of the top plate (every step of the series) and of the bottom
//       plate (the contact forces on its disks at the samples);
//   (b) -σ_yx / σ_yy in the bulk = μ* = F_t / F_n of the top plate;
//   (c) with rolling resistance (μ_r = 1), the torque balance integrated from outside the
//       layer to each end of the bulk: ∂_y m_y + σ_xy - σ_yx = -Σ_p τ_p ψ_p, whose right
//       side there is the plates' disks' contact torques (held by the walls; computed from
//       the contact forces and moments), so m_y(y1) + ∫_{y_lo}^{y1} (σ_xy - σ_yx) dy
//       + T_bottom / L = 0 and -m_y(y2) + ∫_{y2}^{y_hi} (σ_xy - σ_yx) dy + T_top / L = 0.
// Tolerance: 3 standard errors + 2e-3 p0 for (a), (b) (the contacts' overlap, δ/R ~ 1e-3,
// is the only term the balances omit; docs/homogenization.md, "Couple stress"); for (c)
// + 1 % of the plate's torque (also the trapezoid rule across the plates' rows).
// Measured (quick scene reduced as above, Release): (a) 0.9998 p0, top -0.00014 +- 0.0013,
// bottom +0.0021 +- 0.0013; (b) 0.264, -0.0003 +- 0.001; (c) residuals -0.0014 +- 0.0002
// and +0.0003 +- 0.0004 p0 R0 against a plate torque of 0.19 p0 R0.
// Shown to fail with broken physics (each by editing the code, then reverting):
//   - contact forces 1 % short (F -> 0.99 F in contact_quantities): (a) fails, -0.010 +-
//     0.0013 against the top plate;
//   - the tangential force left out of F (q.fx = fn nx, q.fy = fn ny): (b) fails,
//     -0.028 +- 0.0025;
//   - the rolling moment left out of the couple stress (field_sums.cpp, "- c.moment *
//     lambda" dropped): (c) fails, the top residual -0.050 +- 0.003 (at μ_r = 0.1 the
//     moment's part is within the noise, hence μ_r = 1).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "dem/protocol.hpp"
#include "homogenization/in_run_fields.hpp"

namespace gouge {
namespace {

using homogenization::Field;

struct Measured {
  homogenization::CoarseGrainResult fields;
  homogenization::InRunFieldOptions options;
  std::vector<double> top_normal, top_tangential, bottom_normal;  // per batch, mean force
  // Per batch, the mean torque of the contacts on each plate's disks (about their centres,
  // counter-clockwise; the walls hold it, the plates' disks never rotate).
  std::vector<double> bottom_torque, top_torque;
  double bottom_reach = -1e300, top_reach = 1e300;  // plates' disks' inner surfaces over the window
  double length = 0, pressure = 0;
};

dem::SceneParameters quick_scene(double rolling_friction) {
  dem::SceneParameters s;  // examples/shear_cell_quick.prm, reduced
  s.cell.disk_count = 400;
  s.cell.length = 40;
  s.material.contact.friction = 0.5;
  s.material.rolling.friction = rolling_friction;
  s.loading.shear_velocity = 5e-4;
  s.protocol.preparation_viscosity = 0.01;
  s.protocol.compression_time = 2000;
  s.protocol.relaxation_kinetic_energy = 1e-10;
  s.protocol.relaxation_max_time = 50000;
  s.protocol.shear_strain = 0.6;
  s.output.samples_per_strain = 1000;
  s.output.snapshots_per_strain = 1e-3;
  s.output.in_run.enabled = true;
  s.output.in_run.interval = 500;
  s.output.in_run.start_fraction = 1.0 / 3;
  s.output.in_run.batches = 16;
  return s;
}

std::size_t batch_of(const homogenization::InRunFieldOptions& o, double strain) {
  const double width = (o.strain_to - o.strain_from) / static_cast<double>(o.batches);
  return std::min(o.batches - 1, static_cast<std::size_t>(std::floor((strain - o.strain_from) / width)));
}

Measured run(double rolling_friction, double width) {
  const dem::SceneParameters scene = quick_scene(rolling_friction);
  Measured m;
  m.length = scene.cell.length;
  m.pressure = scene.loading.pressure;
  m.options = homogenization::in_run_field_options(scene);
  m.options.cg.width = width;
  homogenization::InRunFields fields(m.options, scene.cell.length, scene.material.density);
  const auto& o = m.options;
  std::vector<double> bottom_sum(o.batches, 0.0), bottom_count(o.batches, 0.0);
  std::vector<double> bottom_torque(o.batches, 0.0), top_torque(o.batches, 0.0);
  dem::Protocol protocol(scene);
  protocol.set_shear_observer(scene.output.in_run.interval, [&](const dem::Snapshot& s) {
    fields.add(s);
    if (s.shear_strain < o.strain_from || s.shear_strain > o.strain_to) return;
    // The gouge's push on the bottom plate's disks, from the contact forces (F of i on j).
    double force = 0, torque_bottom = 0, torque_top = 0;
    for (std::size_t c = 0; c < s.contact_i.size(); ++c) {
      const std::uint32_t i = s.contact_i[c], j = s.contact_j[c];
      // Torques τ_i = -R_i f_t + M, τ_j = -R_j f_t - M (dem/contact_pair.hpp).
      const double moment = s.contact_moment.empty() ? 0.0 : s.contact_moment[c];
      const double ft = s.tangential_force[c];
      for (const auto& [p, tau] : {std::pair{i, -s.radius[i] * ft + moment}, std::pair{j, -s.radius[j] * ft - moment}}) {
        if (s.kind[p] == 1) torque_bottom += tau;
        if (s.kind[p] == 2) torque_top += tau;
      }
      const bool on_i = s.kind[i] == 1 && s.kind[j] == 0, on_j = s.kind[j] == 1 && s.kind[i] == 0;
      if (!on_i && !on_j) continue;
      double bx = s.x[j] - s.x[i];
      bx -= m.length * std::round(bx / m.length);
      const double by = s.y[j] - s.y[i], d = std::hypot(bx, by);
      const double fy = s.normal_force[c] * by / d + s.tangential_force[c] * bx / d;  // F·y, t = (-n_y, n_x)
      force += on_j ? -fy : fy;  // downward push on the plate, > 0
    }
    const std::size_t b = batch_of(o, s.shear_strain);
    bottom_sum[b] += force;
    bottom_torque[b] += torque_bottom;
    top_torque[b] += torque_top;
    bottom_count[b] += 1;
    for (std::size_t p = 0; p < s.y.size(); ++p) {
      if (s.kind[p] == 1) m.bottom_reach = std::max(m.bottom_reach, s.y[p] + s.radius[p]);
      if (s.kind[p] == 2) m.top_reach = std::min(m.top_reach, s.y[p] - s.radius[p]);
    }
  });
  while (!protocol.finished()) protocol.advance(100000);
  m.fields = fields.result();
  std::vector<double> fn(o.batches, 0.0), ft(o.batches, 0.0), count(o.batches, 0.0);
  for (const dem::Sample& s : protocol.series())
    if (s.stage == 2 && s.shear_strain >= o.strain_from && s.shear_strain <= o.strain_to) {
      const std::size_t b = batch_of(o, s.shear_strain);
      fn[b] += s.force_normal;
      ft[b] += s.force_tangential;
      count[b] += 1;
    }
  for (const homogenization::SnapshotInfo& w : m.fields.window) {
    const std::size_t b = w.source_index;
    m.top_normal.push_back(fn[b] / count[b]);
    m.top_tangential.push_back(ft[b] / count[b]);
    m.bottom_normal.push_back(bottom_sum[b] / bottom_count[b]);
    m.bottom_torque.push_back(bottom_torque[b] / bottom_count[b]);
    m.top_torque.push_back(top_torque[b] / bottom_count[b]);
  }
  return m;
}

struct MeanError {
  double mean, error;
};
MeanError mean_error(const std::vector<double>& v) {
  double mean = 0, square = 0;
  for (const double x : v) mean += x;
  mean /= static_cast<double>(v.size());
  for (const double x : v) square += (x - mean) * (x - mean);
  return {mean, std::sqrt(square / (static_cast<double>(v.size()) * static_cast<double>(v.size() - 1)))};
}

// The bulk: from the plates' disks inwards by the 1D support and one radius.
std::vector<std::size_t> bulk_bins(const Measured& m) {
  const double margin = m.fields.kernel.support_1d() + 1;
  std::vector<std::size_t> bins;
  for (int k = 0; k < m.fields.profile.n; ++k) {
    const double y = m.fields.profile.y(k);
    if (y > m.bottom_reach + margin && y < m.top_reach - margin) bins.push_back(static_cast<std::size_t>(k));
  }
  return bins;
}

double bulk_mean(const homogenization::Fields& f, Field field, const std::vector<std::size_t>& bins) {
  double sum = 0;
  for (const std::size_t b : bins) sum += f[field][b];
  return sum / static_cast<double>(bins.size());
}

const Measured& plain_run() {
  static const Measured m = run(0, 0);
  return m;
}

TEST(InRunFields, BulkNormalStressEqualsBothPlatesForce) {
  const Measured& m = plain_run();
  const std::vector<std::size_t> bulk = bulk_bins(m);
  ASSERT_GE(m.fields.window.size(), 12u);
  ASSERT_GE(bulk.size(), 40u);
  const double scale = m.pressure;
  std::vector<double> top, bottom;
  for (std::size_t b = 0; b < m.fields.window.size(); ++b) {
    const double sigma = bulk_mean(m.fields.profile_snapshots[b], Field::stress_yy, bulk);
    top.push_back((sigma - m.top_normal[b] / m.length) / scale);
    bottom.push_back((sigma - m.bottom_normal[b] / m.length) / scale);
  }
  const MeanError t = mean_error(top), d = mean_error(bottom);
  const double sigma = bulk_mean(m.fields.profile_mean, Field::stress_yy, bulk) / scale;
  std::printf("bulk sigma_yy %.5f p0; minus top plate %.5f +- %.5f, minus bottom plate %.5f +- %.5f (p0)\n", sigma,
              t.mean, t.error, d.mean, d.error);
  EXPECT_LT(std::abs(t.mean), 3 * t.error + 2e-3);
  EXPECT_LT(std::abs(d.mean), 3 * d.error + 2e-3);
}

TEST(InRunFields, BulkFrictionRatioEqualsPlateFriction) {
  const Measured& m = plain_run();
  const std::vector<std::size_t> bulk = bulk_bins(m);
  std::vector<double> diff;
  for (std::size_t b = 0; b < m.fields.window.size(); ++b) {
    const auto& f = m.fields.profile_snapshots[b];
    const double ratio = -bulk_mean(f, Field::stress_yx, bulk) / bulk_mean(f, Field::stress_yy, bulk);
    diff.push_back(ratio - m.top_tangential[b] / m.top_normal[b]);
  }
  const MeanError e = mean_error(diff);
  const double ratio = -bulk_mean(m.fields.profile_mean, Field::stress_yx, bulk) /
                       bulk_mean(m.fields.profile_mean, Field::stress_yy, bulk);
  std::printf("bulk -sigma_yx/sigma_yy %.4f; minus mu* of the top plate %.5f +- %.5f\n", ratio, e.mean, e.error);
  EXPECT_LT(std::abs(e.mean), 3 * e.error + 2e-3);
}

TEST(InRunFields, TorqueBalanceClosesWithRollingResistance) {
  // A narrower kernel keeps more of the layer clear of the plates' rows.
  const Measured m = run(1.0, 0.5);
  const std::vector<std::size_t> bulk = bulk_bins(m);
  ASSERT_GE(bulk.size(), 40u);
  const std::size_t first = bulk.front(), last = bulk.back(), bins = m.fields.profile.size();
  const double dy = m.fields.profile.dy();
  const double scale = m.pressure;  // a couple stress of p0 R0
  // ∫ (σ_xy - σ_yx) dy over bins [a, b], trapezoid; stress_antisymmetric = ½ (σ_xy - σ_yx).
  const auto skew = [&](const homogenization::Fields& f, std::size_t a, std::size_t b) {
    double sum = 0;
    const auto& v = f[Field::stress_antisymmetric];
    const auto at = [&](std::size_t k) { return std::isnan(v[k]) ? 0.0 : v[k]; };  // NaN: no contact, no stress
    for (std::size_t k = a; k < b; ++k) sum += dy * (at(k) + at(k + 1));
    return sum;
  };
  std::vector<double> bottom, top, couple, plate;
  for (std::size_t b = 0; b < m.fields.window.size(); ++b) {
    const auto& f = m.fields.profile_snapshots[b];
    const auto& my = f[Field::couple_stress_y];
    bottom.push_back((my[first] + skew(f, 0, first) + m.bottom_torque[b] / m.length) / scale);
    top.push_back((-my[last] + skew(f, last, bins - 1) + m.top_torque[b] / m.length) / scale);
    couple.push_back(my[first] / scale);
    plate.push_back(m.bottom_torque[b] / m.length / scale);
  }
  const MeanError rb = mean_error(bottom), rt = mean_error(top), c = mean_error(couple), t = mean_error(plate);
  std::printf("bottom plate's torque / L %.5f p0 R0, m_y at the bulk's bottom %.5f +- %.5f; residual of the balance "
              "below it %.5f +- %.5f, above the bulk's top %.5f +- %.5f\n",
              t.mean, c.mean, c.error, rb.mean, rb.error, rt.mean, rt.error);
  // Beyond the statistics: the trapezoid rule on bins of w/4 across the plates' rows, where
  // the skew stress varies over w, and the overlap term: 1 % of the plate's torque.
  const double floor = 0.01 * std::abs(t.mean);
  EXPECT_LT(std::abs(rb.mean), 3 * rb.error + floor);
  EXPECT_LT(std::abs(rt.mean), 3 * rt.error + floor);
}

}  // namespace
}  // namespace gouge
