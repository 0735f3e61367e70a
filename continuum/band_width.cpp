#include "continuum/band_width.hpp"

#include <algorithm>
#include <stdexcept>

namespace gouge::continuum {
BandWidth half_maximum_width(const std::vector<double>& y, const std::vector<double>& f) {
  if (y.size() != f.size() || y.size() < 3)
    throw std::invalid_argument("half_maximum_width: y and f must have the same size >= 3");
  BandWidth b;
  const auto imax = static_cast<std::size_t>(std::max_element(f.begin(), f.end()) - f.begin());
  b.peak = f[imax];
  b.baseline = *std::min_element(f.begin(), f.end());
  b.centre = y[imax];
  if (!(b.peak > b.baseline)) return b;  // flat profile: no band
  const double level = b.baseline + 0.5 * (b.peak - b.baseline);

  // Linear interpolation of the crossing between samples j and j+1.
  auto crossing = [&](std::size_t j) { return y[j] + (level - f[j]) / (f[j + 1] - f[j]) * (y[j + 1] - y[j]); };

  b.y_left = y.front();
  b.touches_boundary = true;
  for (std::size_t j = imax; j-- > 0;)
    if (f[j] < level) {
      b.y_left = crossing(j);
      b.touches_boundary = false;
      break;
    }
  bool right_found = false;
  b.y_right = y.back();
  for (std::size_t j = imax + 1; j < f.size(); ++j)
    if (f[j] < level) {
      b.y_right = crossing(j - 1);
      right_found = true;
      break;
    }
  b.touches_boundary = b.touches_boundary || !right_found;
  b.width = b.y_right - b.y_left;
  return b;
}
}  // namespace gouge::continuum
