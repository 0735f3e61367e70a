#include "observation.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gouge::coupling {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();

// Gauss–Legendre nodes on [0, 1] (ascending) and weights, by Newton on P_n.
void gauss_legendre(std::size_t n, std::vector<double>& nodes, std::vector<double>& weights) {
  nodes.assign(n, 0);
  weights.assign(n, 0);
  const double pi = std::acos(-1.0);
  for (std::size_t i = 0; i < n; ++i) {
    double x = std::cos(pi * (static_cast<double>(i) + 0.75) / (static_cast<double>(n) + 0.5));
    double dp = 1;
    for (int iteration = 0; iteration < 100; ++iteration) {
      double p0 = 1, p1 = x;
      for (std::size_t k = 2; k <= n; ++k) {
        const double kk = static_cast<double>(k);
        const double p2 = ((2 * kk - 1) * x * p1 - (kk - 1) * p0) / kk;
        p0 = p1;
        p1 = p2;
      }
      dp = static_cast<double>(n) * (x * p1 - p0) / (x * x - 1);
      const double step = p1 / dp;
      x -= step;
      if (std::abs(step) < 1e-16) break;
    }
    // x descends with i; map to [0, 1] ascending.
    nodes[n - 1 - i] = 0.5 * (1 + x);
    weights[n - 1 - i] = 1.0 / ((1 - x * x) * dp * dp);  // 2/((1-x²)P'²) on [-1,1], halved
  }
}

// A piece of the layer on which the profile is the Lagrange polynomial through `nodes`
// (the values of levels first_level … first_level + nodes.size() − 1).
struct Segment {
  double lo = 0, hi = 0;
  std::size_t first_level = 0;
  std::vector<double> nodes;
};

double lagrange(const std::vector<double>& nodes, std::size_t j, double y) {
  double l = 1;
  for (std::size_t m = 0; m < nodes.size(); ++m)
    if (m != j) l *= (y - nodes[m]) / (nodes[j] - nodes[m]);
  return l;
}

std::vector<Segment> segments(const std::vector<double>& levels, double height, const LevelLayout& layout) {
  std::vector<Segment> s;
  if (layout.gauss_cells) {
    const double h = height / static_cast<double>(layout.cells);
    for (std::size_t c = 0; c < layout.cells; ++c) {
      Segment g;
      g.lo = static_cast<double>(c) * h;
      g.hi = g.lo + h;
      g.first_level = c * layout.points_per_cell;
      g.nodes.assign(levels.begin() + static_cast<long>(g.first_level),
                     levels.begin() + static_cast<long>(g.first_level + layout.points_per_cell));
      s.push_back(g);
    }
    return s;
  }
  const std::size_t n = levels.size();
  if (levels.front() > 0) s.push_back(Segment{0, levels.front(), 0, {levels.front()}});
  for (std::size_t i = 0; i + 1 < n; ++i) s.push_back(Segment{levels[i], levels[i + 1], i, {levels[i], levels[i + 1]}});
  if (levels.back() < height) s.push_back(Segment{levels.back(), height, n - 1, {levels.back()}});
  return s;
}

}  // namespace

std::vector<double> gauss_levels(std::size_t cells, std::size_t points_per_cell, double height) {
  if (cells == 0 || points_per_cell == 0 || points_per_cell > 8 || !(height > 0))
    throw std::invalid_argument("gauss_levels: cells >= 1, points_per_cell in [1, 8], height > 0");
  std::vector<double> nodes, weights;
  gauss_legendre(points_per_cell, nodes, weights);
  const double h = height / static_cast<double>(cells);
  std::vector<double> y;
  for (std::size_t c = 0; c < cells; ++c)
    for (const double xi : nodes) y.push_back((static_cast<double>(c) + xi) * h);
  return y;
}

LevelLayout recognise_levels(const std::vector<double>& levels, double height) {
  const std::size_t n = levels.size();
  for (std::size_t q = 1; q <= 8; ++q) {
    if (n % q != 0) continue;
    const std::vector<double> expected = gauss_levels(n / q, q, height);
    double worst = 0;
    for (std::size_t i = 0; i < n; ++i) worst = std::max(worst, std::abs(expected[i] - levels[i]));
    if (worst < 1e-8 * height) return LevelLayout{true, n / q, q};
  }
  return LevelLayout{};
}

ObservationOperator::ObservationOperator(const homogenization::Kernel& kernel, const LayerMap& map,
                                         const std::vector<double>& levels, const std::vector<double>& bins)
    : n_levels_(levels.size()) {
  if (levels.empty() || !(map.height > 0)) throw std::invalid_argument("ObservationOperator: no levels or H <= 0");
  for (std::size_t i = 0; i < levels.size(); ++i)
    if (levels[i] < -1e-12 * map.height || levels[i] > map.height * (1 + 1e-12) ||
        (i > 0 && levels[i] <= levels[i - 1]))
      throw std::invalid_argument("ObservationOperator: levels must ascend inside [0, H]");
  layout_ = recognise_levels(levels, map.height);
  const std::vector<Segment> pieces = segments(levels, map.height, layout_);
  std::vector<double> xi, wq;
  gauss_legendre(4, xi, wq);
  const double support = kernel.support_1d(), step = kernel.width() / 8;
  weights_.assign(bins.size() * n_levels_, 0);
  layer_weight_.assign(bins.size(), 0);
  for (std::size_t b = 0; b < bins.size(); ++b) {
    const double yb = bins[b] - map.offset;  // the bin in FE coordinates
    double* row = &weights_[b * n_levels_];
    for (const Segment& p : pieces) {
      // The kernel's support clipped to the piece: ψ is smooth inside it.
      // and split at the kernel's centre, where Lucy's ψ(|y|) has a kink.
      const double lo = std::max(p.lo, yb - support), hi = std::min(p.hi, yb + support);
      if (!(hi > lo)) continue;
      const double cuts[3] = {lo, std::clamp(yb, lo, hi), hi};
      for (int half = 0; half < 2; ++half) {
        const double a = cuts[half], z = cuts[half + 1];
        if (!(z > a)) continue;
        const std::size_t parts = static_cast<std::size_t>(std::ceil((z - a) / step));
        const double dy = (z - a) / static_cast<double>(parts);
        for (std::size_t part = 0; part < parts; ++part)
          for (std::size_t q = 0; q < xi.size(); ++q) {
            const double y = a + (static_cast<double>(part) + xi[q]) * dy;
            const double w = wq[q] * dy * kernel.value_1d(yb - y);
            layer_weight_[b] += w;
            for (std::size_t j = 0; j < p.nodes.size(); ++j) row[p.first_level + j] += w * lagrange(p.nodes, j, y);
          }
      }
    }
  }
}

std::vector<double> ObservationOperator::apply(const std::vector<double>& values,
                                               KernelNormalisation normalisation) const {
  if (values.size() != n_levels_) throw std::invalid_argument("ObservationOperator::apply: wrong number of values");
  std::vector<double> out(layer_weight_.size(), nan);
  for (std::size_t b = 0; b < out.size(); ++b) {
    // A bin the kernel barely reaches is undefined, as the DEM's ratio fields are where
    // their denominator falls below 1e-9 of its largest value.
    if (!(layer_weight_[b] > 1e-9)) continue;
    double sum = 0;
    const double* row = &weights_[b * n_levels_];
    for (std::size_t i = 0; i < n_levels_; ++i) sum += row[i] * values[i];
    out[b] = normalisation == KernelNormalisation::renormalised ? sum / layer_weight_[b] : sum;
  }
  return out;
}

bool beyond_last_step(const std::vector<double>& step_strain, const double s) {
  const std::size_t n = step_strain.size();
  const double last = step_strain[n - 1], tolerance = 1e-3 * (last - step_strain[n - 2]);
  return s > last + tolerance && s - last > 1e-9 * std::max(1.0, std::abs(s));
}

StrainWindowAverage strain_window_average(const std::vector<double>& step_strain,
                                          const std::vector<double>& snapshot_strain) {
  const std::size_t n = step_strain.size();
  if (n < 2) throw std::invalid_argument("strain_window_average: no shear step");
  if (snapshot_strain.empty()) throw std::invalid_argument("strain_window_average: no snapshot");
  const auto close = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(1.0, std::abs(b)); };
  StrainWindowAverage r;
  r.weights.assign(n, 0);
  r.coincide = true;
  const double share = 1.0 / static_cast<double>(snapshot_strain.size());
  for (const double s : snapshot_strain) {
    bool matched = false;
    for (std::size_t k = 1; k < n; ++k) matched = matched || close(step_strain[k], s);
    r.coincide = r.coincide && matched;
    if (beyond_last_step(step_strain, s))
      throw std::invalid_argument("strain_window_average: a snapshot beyond the last FE step");
    if (s <= step_strain[1] || n == 2) {
      r.weights[1] += share;
      continue;
    }
    std::size_t k = 1;
    while (k + 1 < n - 1 && step_strain[k + 1] < s) ++k;
    const double t = std::clamp((s - step_strain[k]) / (step_strain[k + 1] - step_strain[k]), 0.0, 1.0);
    r.weights[k] += share * (1 - t);
    r.weights[k + 1] += share * t;
  }
  const auto [lo, hi] = std::minmax_element(snapshot_strain.begin(), snapshot_strain.end());
  for (std::size_t k = 1; k < n; ++k)
    if ((step_strain[k] >= *lo || close(step_strain[k], *lo)) && (step_strain[k] <= *hi || close(step_strain[k], *hi)))
      r.steps.push_back(k);
  return r;
}

std::vector<double> weighted_average(const std::vector<std::vector<double>>& profiles,
                                     const std::vector<double>& weights) {
  if (profiles.size() != weights.size() || profiles.empty())
    throw std::invalid_argument("weighted_average: one weight per profile");
  std::vector<double> out(profiles.front().size(), 0);
  for (std::size_t k = 0; k < profiles.size(); ++k) {
    if (weights[k] == 0) continue;
    for (std::size_t i = 0; i < out.size(); ++i) out[i] += weights[k] * profiles[k][i];
  }
  return out;
}

}  // namespace gouge::coupling
