#pragma once
// The coarse-grained fields, each defined once from the kernel sums (field_sums.hpp).
// Formulas, signs and units: docs/homogenization.md, "Fields". Conventions:
//   - angles and rates counter-clockwise positive (as the DEM's spin);
//   - L_ij = ∂_i u_j (i the derivative direction), from the kernel-weighted least-squares
//     fit of the disk velocities (exact for any affine motion on any packing);
//   - stress σ_ij: i the face normal, j the force direction (as gouge_continuum),
//     compression positive, so σ_yy = +p0 under the plates and σ_yx = -μ* p0 when the top
//     plate moves to +x; couple stress m_i with the same sign, so that the static balance
//     reads ∂_i m_i + σ_xy - σ_yx = 0 (up to the contacts' overlap, docs).
// Where a field's denominator vanishes (no material, no contacts) it is NaN.
#include <array>
#include <bitset>
#include <string>
#include <string_view>
#include <vector>

#include "field_sums.hpp"

namespace gouge::homogenization {

// The fields, in output order: the order of field_table (checked at compile time).
enum class Field : std::size_t {
  solid_fraction,
  density,
  velocity_x,
  velocity_y,
  velocity_gradient_xx,
  velocity_gradient_xy,
  velocity_gradient_yx,
  velocity_gradient_yy,
  strain_rate_xx,
  strain_rate_xy,
  strain_rate_yy,
  continuum_rotation,
  spin,
  cosserat_rotation,
  cosserat_rotation_contacts,
  cosserat_rotation_homothetic,
  cosserat_rotation_antithetic,
  contact_density,
  rolling_intensity,
  dislocation_intensity,
  sliding_intensity,
  sliding_fraction,
  stress_xx,
  stress_xy,
  stress_yx,
  stress_yy,
  kinetic_stress_xx,
  kinetic_stress_xy,
  kinetic_stress_yy,
  stress_antisymmetric,
  friction_ratio,
  couple_stress_x,
  couple_stress_y,
  temperature_translational,
  temperature_rotational,
};

struct FieldInfo {
  Field id;
  std::string_view name;     // the dataset name in fields.h5 (the enumerator's name)
  std::string_view unit;     // in the DEM's units (R0, ρ, t)
  std::string_view formula;  // one line; the full definition is in the docs
};

// The fields in output order.
inline constexpr std::array field_table = {
    FieldInfo{Field::solid_fraction, "solid_fraction", "1",
              "ν = Σ_p πR_p² φ_p (kernel-smeared disk area, not a geometric overlap)"},
    FieldInfo{Field::density, "density", "mass/area", "ρ = Σ_p m_p φ_p"},
    FieldInfo{Field::velocity_x, "velocity_x", "length/time", "u = Σ_p m_p v_p φ_p / ρ"},
    FieldInfo{Field::velocity_y, "velocity_y", "length/time", "u = Σ_p m_p v_p φ_p / ρ"},
    FieldInfo{Field::velocity_gradient_xx, "velocity_gradient_xx", "1/time",
              "L_ij = ∂_i u_j, kernel-weighted least-squares fit of the disk velocities"},
    FieldInfo{Field::velocity_gradient_xy, "velocity_gradient_xy", "1/time", "L_xy = ∂_x u_y"},
    FieldInfo{Field::velocity_gradient_yx, "velocity_gradient_yx", "1/time", "L_yx = ∂_y u_x"},
    FieldInfo{Field::velocity_gradient_yy, "velocity_gradient_yy", "1/time", "L_yy = ∂_y u_y"},
    FieldInfo{Field::strain_rate_xx, "strain_rate_xx", "1/time", "D = (L + Lᵀ)/2"},
    FieldInfo{Field::strain_rate_xy, "strain_rate_xy", "1/time", "D_xy = (∂_x u_y + ∂_y u_x)/2"},
    FieldInfo{Field::strain_rate_yy, "strain_rate_yy", "1/time", "D_yy = ∂_y u_y"},
    FieldInfo{Field::continuum_rotation, "continuum_rotation", "1/time",
              "Ω = (∂_x u_y − ∂_y u_x)/2 (counter-clockwise)"},
    FieldInfo{Field::spin, "spin", "1/time", "ω = Σ_p I_p ω_p φ_p / Σ_p I_p φ_p (inertia-weighted)"},
    FieldInfo{Field::cosserat_rotation, "cosserat_rotation", "1/time", "W = ω − Ω (paper Eq. 2, counter-clockwise)"},
    FieldInfo{Field::cosserat_rotation_contacts, "cosserat_rotation_contacts", "1/time",
              "W_c = Σ_ends W_ij φ_i / Σ_ends φ_i (the paper's average over pair contacts)"},
    FieldInfo{Field::cosserat_rotation_homothetic, "cosserat_rotation_homothetic", "1/time",
              "W^h = Σ_ends W^h_ij φ_i / Σ_ends φ_i"},
    FieldInfo{Field::cosserat_rotation_antithetic, "cosserat_rotation_antithetic", "1/time",
              "W^a = Σ_ends W^a_ij φ_i / Σ_ends φ_i; W_c = W^h + W^a"},
    FieldInfo{Field::contact_density, "contact_density", "1/area", "n_c = Σ_c Λ_c (contacts per unit area)"},
    FieldInfo{Field::rolling_intensity, "rolling_intensity", "length/time", "Σ_c |V_roll| Λ_c / n_c"},
    FieldInfo{Field::dislocation_intensity, "dislocation_intensity", "length/time", "Σ_c |V_dis| Λ_c / n_c"},
    FieldInfo{Field::sliding_intensity, "sliding_intensity", "length/time", "Σ_c |V_slid| Λ_c / n_c"},
    FieldInfo{Field::sliding_fraction, "sliding_fraction", "1", "Σ_c [sliding] Λ_c / n_c"},
    FieldInfo{Field::stress_xx, "stress_xx", "force/length",
              "σ_ij = Σ_c b_i F_j Λ_c + Σ_p m_p v'_i v'_j φ_p (contact + kinetic, not symmetrised)"},
    FieldInfo{Field::stress_xy, "stress_xy", "force/length", "σ_xy: face normal x, force along y"},
    FieldInfo{Field::stress_yx, "stress_yx", "force/length", "σ_yx: face normal y, force along x"},
    FieldInfo{Field::stress_yy, "stress_yy", "force/length", "σ_yy (compression positive)"},
    FieldInfo{Field::kinetic_stress_xx, "kinetic_stress_xx", "force/length",
              "Σ_p m_p v'_i v'_j φ_p = Σ m v⊗v φ − ρ u⊗u"},
    FieldInfo{Field::kinetic_stress_xy, "kinetic_stress_xy", "force/length", "(symmetric)"},
    FieldInfo{Field::kinetic_stress_yy, "kinetic_stress_yy", "force/length", ""},
    FieldInfo{Field::stress_antisymmetric, "stress_antisymmetric", "force/length", "(σ_xy − σ_yx)/2"},
    FieldInfo{Field::friction_ratio, "friction_ratio", "1", "−σ_yx / σ_yy"},
    FieldInfo{Field::couple_stress_x, "couple_stress_x", "force",
              "m_i = Σ_c b_i (f_t (R_i Λ¹_c − R_j Λ²_c) − M_c Λ_c) + Σ_p I_p ω'_p v'_i φ_p"},
    FieldInfo{Field::couple_stress_y, "couple_stress_y", "force", "Λ¹ = ∫(1−s)φ ds, Λ² = ∫ s φ ds along the branch; M the contact moment"},
    FieldInfo{Field::temperature_translational, "temperature_translational", "length²/time²",
              "T = Σ_p m_p |v'|² φ_p / (2ρ) (per degree of freedom, per unit mass)"},
    FieldInfo{Field::temperature_rotational, "temperature_rotational", "length²/time²",
              "T_r = Σ_p I_p ω'² φ_p / ρ (one degree of freedom, per unit mass)"},
};
inline constexpr std::size_t field_count = field_table.size();

constexpr bool field_table_in_enum_order() {
  for (std::size_t f = 0; f < field_count; ++f)
    if (static_cast<std::size_t>(field_table[f].id) != f) return false;
  return true;
}
static_assert(field_table_in_enum_order(), "field_table must list the fields in the order of enum Field");

constexpr std::string_view field_name(Field f) { return field_table[static_cast<std::size_t>(f)].name; }

// Index of a field by name (a name read from a file), or field_count.
std::size_t field_index(std::string_view name);

// A selection of fields (`gouge cg --fields`), bit f for field_table[f].
using FieldSet = std::bitset<field_count>;
inline FieldSet all_fields() { return FieldSet().set(); }

// Named groups of fields for `--fields`: each a run of consecutive fields of field_table.
struct FieldGroup {
  std::string_view name;
  Field first, last;  // inclusive
  std::string_view meaning;
};
inline constexpr std::array field_groups = {
    FieldGroup{"mass", Field::solid_fraction, Field::density, "solid fraction and density"},
    FieldGroup{"kinematics", Field::velocity_x, Field::continuum_rotation,
               "velocity, its gradient, the strain rate and the continuum rotation"},
    FieldGroup{"rotation", Field::spin, Field::cosserat_rotation_antithetic,
               "spin and the Cosserat rotations (of the disks and at the contacts)"},
    FieldGroup{"contacts", Field::contact_density, Field::sliding_fraction,
               "contact density and the rolling, dislocation and sliding intensities"},
    FieldGroup{"stress", Field::stress_xx, Field::friction_ratio,
               "contact and kinetic stress, its antisymmetric part and the friction ratio"},
    FieldGroup{"couple_stress", Field::couple_stress_x, Field::couple_stress_y, "couple stress"},
    FieldGroup{"temperature", Field::temperature_translational, Field::temperature_rotational, "granular temperatures"},
};

// "a,b,c" of field and group names (or "all") into a selection. Throws io::InputError
// (kind "option", name "fields") naming the unknown name and the allowed ones.
FieldSet parse_field_list(std::string_view list);
// The names of the selected fields, comma-separated, in field_table order.
std::string field_list(const FieldSet& fields);
// The allowed names of parse_field_list, for help texts and errors.
std::string field_list_names();
// The Markdown table of the groups (name, fields, meaning) that docs/homogenization.md
// carries between its "field groups" markers; a test keeps the two equal.
std::string field_groups_markdown();

// The sums each field's formula in derive_fields reads (including the sums whose
// maximum sets its threshold): the other sums may hold anything, the field comes out
// the same (a test checks this against derive_fields with the others NaN).
SumSet sums_read_by(Field f);
SumSet sums_needed(const FieldSet& fields);

// The Markdown table of every field (name, unit, definition) that docs/homogenization.md
// carries between its "field table" markers; a test keeps the two equal.
std::string field_table_markdown();

// The fields at every node: fields[f][node] (empty for a field not computed). `one_dimensional`: the sums are a
// profile (no x-dependence), so only y-derivatives exist and ∂_x = 0.
struct Fields : std::array<std::vector<double>, field_count> {
  using std::array<std::vector<double>, field_count>::operator[];
  std::vector<double>& operator[](Field f) { return (*this)[static_cast<std::size_t>(f)]; }
  const std::vector<double>& operator[](Field f) const { return (*this)[static_cast<std::size_t>(f)]; }
};
// Only the fields in `fields` are kept; the others are left empty.
Fields derive_fields(const FieldSums& sums, bool one_dimensional, const FieldSet& fields = all_fields());

}  // namespace gouge::homogenization
