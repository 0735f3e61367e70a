// The initial void ratio as a profile across the layer: e at height fractions y/H of the
// layer, piecewise linear between them and held beyond the ends. The critical-state law's
// initial state where the packing is not uniform (the DEM's relaxed packing, written by
// `gouge calibrate`; docs/continuum.md, section 4b). In the parameter file the entry
// 'Plasticity/Initial void ratio profile' holds it as "y/H:e, y/H:e, ...".
#pragma once

#include <string>
#include <utility>
#include <vector>

namespace gouge::continuum {
using VoidRatioProfile = std::vector<std::pair<double, double>>;  // (y/H, e), y/H ascending

// e at `fraction` = y/H; NaN for an empty profile.
double void_ratio_at(const VoidRatioProfile& profile, double fraction);
// The mean of e over y/H in [0, 1] (the profile's integral; held beyond its ends).
double mean_void_ratio(const VoidRatioProfile& profile);

// Throws io::InputError naming `entry` for a profile that is not at least two points with
// y/H strictly ascending in [0, 1] and every e in (0, 10].
void validate(const VoidRatioProfile& profile, const std::string& entry);

// "y/H:e, ..." and back (ten significant digits). An empty text
// is the empty profile (none); a malformed one throws io::InputError naming `entry`.
VoidRatioProfile parse_void_ratio_profile(const std::string& text, const std::string& entry);
std::string format_void_ratio_profile(const VoidRatioProfile& profile);
}  // namespace gouge::continuum
