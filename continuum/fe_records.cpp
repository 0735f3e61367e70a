#include "continuum/fe_records.hpp"

#include <stdexcept>

namespace gouge::continuum {
const std::vector<double>& Profiles::get(const std::string& name) const {
  if (const auto p = profile_by_name(name)) return (*this)[*p];
  throw std::out_of_range("no profile named '" + name + "'");
}
}  // namespace gouge::continuum
