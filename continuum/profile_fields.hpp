// The profiles of the FE model across the layer (x-averages at the Gauss-point
// levels), each named once: the enum gives code a compile-checked name, the
// table in the same order gives the name in fe.h5, the unit and the meaning
// (docs/data-format-fe.md, group `profiles`, is generated from it and checked
// by a test). Names are shared with the coarse-grained DEM fields
// (homogenization/fields.hpp) where the quantity is the same.
#pragma once

#include <cstddef>
#include <iterator>
#include <optional>
#include <string>
#include <string_view>

namespace gouge::continuum {
enum class Profile : unsigned int {
  displacement_x,
  displacement_y,
  rotation,
  continuum_rotation,
  cosserat_rotation,
  shear_strain,
  stress_xx,
  stress_yy,
  stress_xy,
  stress_yx,
  stress_zz,
  couple_stress,
  plastic_strain,
  void_ratio,
  // Increments between two converged load steps (zero at the pressure step).
  velocity_x,
  velocity_y,
  spin,
  shear_strain_rate,
  plastic_strain_rate,
  plastic_strain_increment,
};

struct ProfileInfo {
  Profile id;
  std::string_view name;     // dataset in fe.h5 `profiles/`
  std::string_view unit;     // in the units of the parameter file
  std::string_view meaning;  // one line, Markdown
  // Files written before the profile was added lack it: readers leave it empty.
  bool optional = false;
};

// Rates are increments divided by the step's pseudo-time Δt = Δ(top displacement) / v0.
// (A plain array: std::array with deduced size trips -Wmissing-braces under deal.II's flags.)
inline constexpr ProfileInfo profile_table[] = {
    ProfileInfo{Profile::displacement_x, "displacement_x", "length", "u_x"},
    ProfileInfo{Profile::displacement_y, "displacement_y", "length", "u_y"},
    ProfileInfo{Profile::rotation, "rotation", "1", "micro-rotation ω (counter-clockwise positive)"},
    ProfileInfo{Profile::continuum_rotation, "continuum_rotation", "1", "Ω = (∂x u_y − ∂y u_x)/2"},
    ProfileInfo{Profile::cosserat_rotation, "cosserat_rotation", "1", "ω − Ω"},
    ProfileInfo{Profile::shear_strain, "shear_strain", "1", "∂y u_x"},
    ProfileInfo{Profile::stress_xx, "stress_xx", "stress", "normal stress σ_xx (tension positive)"},
    ProfileInfo{Profile::stress_yy, "stress_yy", "stress", "normal stress σ_yy (tension positive)"},
    ProfileInfo{Profile::stress_xy, "stress_xy", "stress",
                "**shear traction on planes y = const** (x force per area on a face with normal y; σ_yx in "
                "the index convention of docs/continuum.md). On the top plate this is force_x / L."},
    ProfileInfo{Profile::stress_yx, "stress_yx", "stress", "the other shear component (face normal x, force along y)"},
    ProfileInfo{Profile::stress_zz, "stress_zz", "stress", "out-of-plane normal stress σ_zz (plane strain)"},
    ProfileInfo{Profile::couple_stress, "couple_stress", "stress·length", "m_y: couple per area on planes y = const"},
    ProfileInfo{Profile::plastic_strain, "plastic_strain", "1", "accumulated plastic multiplier γp"},
    ProfileInfo{Profile::void_ratio, "void_ratio", "1",
                "the state's void ratio e: 'Initial void ratio' moved by the plastic volume change, de = (1 + e) "
                "tr(dE^p) (solid fraction 1/(1 + e)); 0 in an elastic layer, which has no state",
                true},
    ProfileInfo{Profile::velocity_x, "velocity_x", "length/time", "Δu_x / Δt"},
    ProfileInfo{Profile::velocity_y, "velocity_y", "length/time", "Δu_y / Δt"},
    ProfileInfo{Profile::spin, "spin", "1/time", "Δω / Δt (the grains' angular velocity in the DEM)"},
    ProfileInfo{Profile::shear_strain_rate, "shear_strain_rate", "1/time", "Δ(∂y u_x) / Δt"},
    ProfileInfo{Profile::plastic_strain_rate, "plastic_strain_rate", "1/time", "Δγp / Δt"},
    ProfileInfo{Profile::plastic_strain_increment, "plastic_strain_increment", "1", "Δγp of the step"},
};
inline constexpr std::size_t n_profiles = std::size(profile_table);

// The enum and the table share their order: profile_table[profile_index(p)].id == p.
constexpr std::size_t profile_index(const Profile p) { return static_cast<std::size_t>(p); }
constexpr bool table_follows_enum() {
  for (std::size_t i = 0; i < n_profiles; ++i)
    if (profile_index(profile_table[i].id) != i) return false;
  return profile_index(Profile::plastic_strain_increment) + 1 == n_profiles;
}
static_assert(table_follows_enum(), "profile_table must list every Profile once, in enum order");

constexpr std::string_view profile_name(const Profile p) { return profile_table[profile_index(p)].name; }

// For names that come from files or users.
std::optional<Profile> profile_by_name(std::string_view name);

// The Markdown table of docs/data-format-fe.md (group `profiles`): header,
// separator and one row per profile, each line ending in '\n'.
std::string profile_table_markdown();
}  // namespace gouge::continuum
