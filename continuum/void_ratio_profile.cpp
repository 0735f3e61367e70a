#include "continuum/void_ratio_profile.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <iomanip>
#include <limits>
#include <sstream>

#include "io/input_error.hpp"

namespace gouge::continuum {

double void_ratio_at(const VoidRatioProfile& profile, const double fraction) {
  if (profile.empty()) return std::numeric_limits<double>::quiet_NaN();
  if (fraction <= profile.front().first) return profile.front().second;
  if (fraction >= profile.back().first) return profile.back().second;
  const auto above = std::upper_bound(profile.begin(), profile.end(), fraction,
                                      [](const double f, const std::pair<double, double>& p) { return f < p.first; });
  const auto below = above - 1;
  const double t = (fraction - below->first) / (above->first - below->first);
  return below->second + t * (above->second - below->second);
}

double mean_void_ratio(const VoidRatioProfile& profile) {
  if (profile.empty()) return std::numeric_limits<double>::quiet_NaN();
  double sum = profile.front().first * profile.front().second + (1 - profile.back().first) * profile.back().second;
  for (std::size_t k = 0; k + 1 < profile.size(); ++k)
    sum += 0.5 * (profile[k].second + profile[k + 1].second) * (profile[k + 1].first - profile[k].first);
  return sum;
}

void validate(const VoidRatioProfile& profile, const std::string& entry) {
  if (profile.size() < 2)
    throw io::InputError("parameter", entry, std::to_string(profile.size()) + " points",
                         "at least 2 points y/H:e (or empty: the uniform 'Initial void ratio')");
  for (std::size_t k = 0; k < profile.size(); ++k) {
    const auto [f, e] = profile[k];
    std::ostringstream where;
    where << std::setprecision(17) << f << ":" << e << " (point " << k + 1 << ")";
    if (!(f >= 0 && f <= 1)) throw io::InputError("parameter", entry, where.str(), "y/H in [0, 1]");
    if (k > 0 && !(f > profile[k - 1].first))
      throw io::InputError("parameter", entry, where.str(), "y/H strictly ascending");
    if (!(e > 0 && e <= 10)) throw io::InputError("parameter", entry, where.str(), "e in (0, 10]");
  }
}

VoidRatioProfile parse_void_ratio_profile(const std::string& text, const std::string& entry) {
  VoidRatioProfile profile;
  std::istringstream in(text);
  std::string item;
  while (std::getline(in, item, ',')) {
    const auto first = item.find_first_not_of(" \t"), last = item.find_last_not_of(" \t");
    if (first == std::string::npos) {
      if (text.find_first_not_of(" \t") == std::string::npos) break;  // an empty text: no profile
      throw io::InputError("parameter", entry, "'" + text + "'", "points y/H:e separated by commas (an empty item)");
    }
    const std::string point = item.substr(first, last - first + 1);
    const auto colon = point.find(':');
    char* end_f = nullptr;
    char* end_e = nullptr;
    const std::string a = colon == std::string::npos ? "" : point.substr(0, colon);
    const std::string b = colon == std::string::npos ? "" : point.substr(colon + 1);
    const double f = std::strtod(a.c_str(), &end_f), e = std::strtod(b.c_str(), &end_e);
    if (a.empty() || b.empty() || *end_f != '\0' || *end_e != '\0' || !std::isfinite(f) || !std::isfinite(e))
      throw io::InputError("parameter", entry, "'" + point + "'", "a point y/H:e of two finite numbers");
    profile.emplace_back(f, e);
  }
  if (!profile.empty()) validate(profile, entry);
  return profile;
}

std::string format_void_ratio_profile(const VoidRatioProfile& profile) {
  std::ostringstream out;
  out << std::setprecision(10);
  for (std::size_t k = 0; k < profile.size(); ++k)
    out << (k ? ", " : "") << profile[k].first << ":" << profile[k].second;
  return out.str();
}

}  // namespace gouge::continuum
