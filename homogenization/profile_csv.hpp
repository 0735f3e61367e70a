#pragma once
// profiles.csv: the time-averaged profile across the layer, one row per bin
// (columns: y, then every field of `selected` in fields.hpp order; NaN written as "nan").
#include <filesystem>

#include "coarse_grain.hpp"

namespace gouge::homogenization {

void write_profile_csv(const std::filesystem::path& path, const Profile& profile, const Fields& fields,
                       const FieldSet& selected = all_fields());

}  // namespace gouge::homogenization
