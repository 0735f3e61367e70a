#include "stats/correlated_series.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <utility>

namespace gouge::stats {
namespace {

double mean(const std::vector<double>& x) {
  double s = 0;
  for (const double v : x) s += v;
  return s / static_cast<double>(x.size());
}

}  // namespace

MeanWithError block_average(const std::vector<double>& x, std::size_t min_blocks) {
  MeanWithError r;
  if (x.empty()) return r;
  r.mean = mean(x);
  std::vector<double> level = x;
  while (level.size() >= std::max<std::size_t>(min_blocks, 2)) {
    const double m = mean(level);
    double var = 0;
    for (double v : level) var += (v - m) * (v - m);
    var /= static_cast<double>(level.size() - 1);
    const double error = std::sqrt(var / static_cast<double>(level.size()));
    if (error >= r.error) {
      r.error = error;
      r.blocks = level.size();
    }
    std::vector<double> next(level.size() / 2);
    for (std::size_t i = 0; i < next.size(); ++i) next[i] = 0.5 * (level[2 * i] + level[2 * i + 1]);
    level = std::move(next);
  }
  return r;
}

double integrated_correlation_time(const std::vector<double>& series) {
  const std::size_t n = series.size();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  if (n < 3) return nan;
  double m = 0;
  for (double v : series) m += v;
  m /= static_cast<double>(n);
  double c0 = 0;
  for (double v : series) c0 += (v - m) * (v - m);
  if (!(c0 > 0)) return nan;
  // Sokal's window: sum the autocorrelation up to the smallest lag M with M >= 5 τ(M),
  // beyond which the estimate of ρ is mostly noise.
  constexpr double window_factor = 5;
  double tau = 1;
  for (std::size_t lag = 1; lag <= n / 2; ++lag) {
    double c = 0;
    for (std::size_t k = 0; k + lag < n; ++k) c += (series[k] - m) * (series[k + lag] - m);
    tau += 2 * c / c0;
    if (static_cast<double>(lag) >= window_factor * tau) break;
  }
  return tau;
}

MovingBlockBootstrap::MovingBlockBootstrap(std::size_t n, std::size_t block, std::uint64_t seed)
    : n_(n),
      block_(std::clamp<std::size_t>(block, 1, std::max<std::size_t>(n, 1))),
      random_(seed),
      start_(0, n >= block_ ? n - block_ : 0) {
  if (n == 0) throw std::invalid_argument("MovingBlockBootstrap: no items");
  chosen_.reserve(n);
}

const std::vector<std::size_t>& MovingBlockBootstrap::next() {
  chosen_.clear();
  while (chosen_.size() < n_) {
    const std::size_t first = start_(random_);
    for (std::size_t k = first; k < first + block_ && chosen_.size() < n_; ++k) chosen_.push_back(k);
  }
  return chosen_;
}

}  // namespace gouge::stats
