// Shear-band width of a profile across the layer (docs/continuum.md,
// section "Shear-band width"): the full width at half maximum above the
// profile's minimum, with the two crossings located by linear interpolation
// between samples. Pure function, shared with the DEM profiles by coupling/.
#pragma once

#include <vector>

namespace gouge::continuum {
struct BandWidth {
  double width = 0.0;   // y_right - y_left
  double centre = 0.0;  // y of the maximum
  double y_left = 0.0, y_right = 0.0;
  double peak = 0.0, baseline = 0.0;
  bool touches_boundary = false;  // a crossing was not found before the end of the profile
};

// y ascending, same size as f, at least 3 samples.
BandWidth half_maximum_width(const std::vector<double>& y, const std::vector<double>& f);
}  // namespace gouge::continuum
