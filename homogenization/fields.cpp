#include "fields.hpp"

#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <limits>

#include "io/input_error.hpp"

namespace gouge::homogenization {

std::size_t field_index(std::string_view name) {
  for (std::size_t f = 0; f < field_count; ++f)
    if (field_table[f].name == name) return f;
  return field_count;
}

std::string field_table_markdown() {
  std::string out = "| field | unit | definition |\n|---|---|---|\n";
  for (const FieldInfo& f : field_table) {
    std::string formula;
    for (const char c : f.formula) formula += c == '|' ? std::string("\\|") : std::string(1, c);
    out += "| `" + std::string(f.name) + "` | " + std::string(f.unit) + " | " + formula + " |\n";
  }
  return out;
}

FieldSet parse_field_list(std::string_view list) {
  FieldSet out;
  std::size_t begin = 0;
  while (begin <= list.size()) {
    const std::size_t end = std::min(list.find(',', begin), list.size());
    const std::string_view name = list.substr(begin, end - begin);
    begin = end + 1;
    if (name == "all") {
      out.set();
      continue;
    }
    if (const std::size_t f = field_index(name); f < field_count) {
      out.set(f);
      continue;
    }
    const auto group =
        std::find_if(field_groups.begin(), field_groups.end(), [&](const FieldGroup& g) { return g.name == name; });
    if (group == field_groups.end())
      throw io::InputError("option", "fields", "'" + std::string(list) + "'",
                           (name.empty() ? std::string("an empty name") : "unknown name '" + std::string(name) + "'") +
                               ": allowed a comma-separated list of " + field_list_names());
    for (auto f = static_cast<std::size_t>(group->first); f <= static_cast<std::size_t>(group->last); ++f) out.set(f);
  }
  return out;
}

namespace {

void append(std::string& list, std::string_view separator, std::string_view name) {
  if (!list.empty()) list += separator;
  list += name;
}

}  // namespace

std::string field_list(const FieldSet& fields) {
  std::string out;
  for (std::size_t f = 0; f < field_count; ++f)
    if (fields[f]) append(out, ",", field_table[f].name);
  return out;
}

std::string field_list_names() {
  std::string groups, fields;
  for (const FieldGroup& g : field_groups) append(groups, ", ", g.name);
  for (const FieldInfo& f : field_table) append(fields, ", ", f.name);
  return "all, the groups " + groups + ", or the fields " + fields;
}

std::string field_groups_markdown() {
  std::string out = "| group | fields | meaning |\n|---|---|---|\n";
  for (const FieldGroup& g : field_groups) {
    std::string fields;
    for (auto f = static_cast<std::size_t>(g.first); f <= static_cast<std::size_t>(g.last); ++f) {
      append(fields, ", ", "`");
      fields += field_table[f].name;
      fields += '`';
    }
    out += "| `";
    out += g.name;
    out += "` | " + fields + " | ";
    out += g.meaning;
    out += " |\n";
  }
  return out;
}

namespace {

// What each formula of derive_fields below reads. Velocities, stresses and rotations
// are ratios to the density, whose threshold is the largest s_mass; the contact ratios
// likewise divide by s_ends or s_contacts.
const std::initializer_list<Sum> velocity = {s_mass, s_px, s_py};
const std::initializer_list<Sum> gradient = {s_mass, s_px,   s_py,    s_mdx,   s_mdy,   s_mdxx,
                                             s_mdxy, s_mdyy, s_mdxvx, s_mdxvy, s_mdyvx, s_mdyvy};
const std::initializer_list<Sum> spin = {s_mass, s_inertia, s_iw};
const std::initializer_list<Sum> kinetic = {s_mass, s_px, s_py, s_mvxx, s_mvxy, s_mvyy};
const std::initializer_list<Sum> contact_stress = {s_sxx, s_sxy, s_syx, s_syy};
const std::initializer_list<Sum> ends = {s_ends, s_wc, s_wh, s_wa};
const std::initializer_list<Sum> contact_ratios = {s_contacts, s_roll, s_dis, s_slid, s_sliding};

SumSet set_of(std::initializer_list<std::initializer_list<Sum>> lists) {
  SumSet out;
  for (const auto& list : lists)
    for (const Sum s : list) out.set(s);
  return out;
}

}  // namespace

SumSet sums_read_by(Field f) {
  switch (f) {
    case Field::solid_fraction:
      return set_of({{s_area}});
    case Field::density:
      return set_of({{s_mass}});
    case Field::velocity_x:
    case Field::velocity_y:
      return set_of({velocity});
    case Field::velocity_gradient_xx:
    case Field::velocity_gradient_xy:
    case Field::velocity_gradient_yx:
    case Field::velocity_gradient_yy:
    case Field::strain_rate_xx:
    case Field::strain_rate_xy:
    case Field::strain_rate_yy:
    case Field::continuum_rotation:
      return set_of({gradient});
    case Field::spin:
      return set_of({velocity, spin});
    case Field::cosserat_rotation:
      return set_of({gradient, spin});
    case Field::cosserat_rotation_contacts:
    case Field::cosserat_rotation_homothetic:
    case Field::cosserat_rotation_antithetic:
      return set_of({ends});
    case Field::contact_density:
    case Field::rolling_intensity:
    case Field::dislocation_intensity:
    case Field::sliding_intensity:
    case Field::sliding_fraction:
      return set_of({contact_ratios});
    case Field::stress_xx:
    case Field::stress_xy:
    case Field::stress_yx:
    case Field::stress_yy:
    case Field::stress_antisymmetric:
    case Field::friction_ratio:
      return set_of({kinetic, contact_stress});
    case Field::kinetic_stress_xx:
    case Field::kinetic_stress_xy:
    case Field::kinetic_stress_yy:
    case Field::temperature_translational:
      return set_of({kinetic});
    case Field::couple_stress_x:
    case Field::couple_stress_y:
      return set_of({velocity, spin, {s_ivx, s_ivy, s_iwvx, s_iwvy, s_mx, s_my}});
    case Field::temperature_rotational:
      return set_of({velocity, spin, {s_iww}});
  }
  return all_sums();
}

SumSet sums_needed(const FieldSet& fields) {
  SumSet out;
  for (std::size_t f = 0; f < field_count; ++f)
    if (fields[f]) out |= sums_read_by(static_cast<Field>(f));
  return out;
}

Fields derive_fields(const FieldSums& sums, bool one_dimensional, const FieldSet& fields) {
  const std::size_t n = sums.nodes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  Fields out;
  for (auto& f : out) f.assign(n, nan);
  auto set = [&](Field f, std::size_t node, double value) { out[f][node] = value; };

  // Thresholds below which a ratio is undefined: a tiny fraction of the largest sum.
  double max_mass = 0, max_contacts = 0, max_ends = 0, max_inertia = 0;
  for (std::size_t k = 0; k < n; ++k) {
    max_mass = std::max(max_mass, sums(k, s_mass));
    max_contacts = std::max(max_contacts, sums(k, s_contacts));
    max_ends = std::max(max_ends, sums(k, s_ends));
    max_inertia = std::max(max_inertia, sums(k, s_inertia));
  }
  constexpr double tiny = 1e-9;

  for (std::size_t k = 0; k < n; ++k) {
    const double rho = sums(k, s_mass);
    set(Field::solid_fraction, k, sums(k, s_area));
    set(Field::density, k, rho);
    if (rho > tiny * max_mass && rho > 0) {
      const double ux = sums(k, s_px) / rho, uy = sums(k, s_py) / rho;
      set(Field::velocity_x, k, ux);
      set(Field::velocity_y, k, uy);

      // Least-squares gradient: minimise Σ m φ |v - u - Gᵀ(Δ - Δ̄)|², G_kj = ∂_k u_j.
      const double mx = sums(k, s_mdx) / rho, my = sums(k, s_mdy) / rho;
      const double axx = sums(k, s_mdxx) - rho * mx * mx, axy = sums(k, s_mdxy) - rho * mx * my,
                   ayy = sums(k, s_mdyy) - rho * my * my;
      const double bxx = sums(k, s_mdxvx) - rho * mx * ux, bxy = sums(k, s_mdxvy) - rho * mx * uy;
      const double byx = sums(k, s_mdyvx) - rho * my * ux, byy = sums(k, s_mdyvy) - rho * my * uy;
      double lxx = nan, lxy = nan, lyx = nan, lyy = nan;
      if (one_dimensional) {
        if (ayy > 0) {
          lxx = 0;
          lxy = 0;
          lyx = byx / ayy;
          lyy = byy / ayy;
        }
      } else {
        const double det = axx * ayy - axy * axy;
        if (det > 1e-4 * (axx + ayy) * (axx + ayy)) {  // else the disks nearly lie on a line
          // G = A⁻¹ B
          lxx = (ayy * bxx - axy * byx) / det;
          lxy = (ayy * bxy - axy * byy) / det;
          lyx = (-axy * bxx + axx * byx) / det;
          lyy = (-axy * bxy + axx * byy) / det;
        }
      }
      set(Field::velocity_gradient_xx, k, lxx);
      set(Field::velocity_gradient_xy, k, lxy);
      set(Field::velocity_gradient_yx, k, lyx);
      set(Field::velocity_gradient_yy, k, lyy);
      set(Field::strain_rate_xx, k, lxx);
      set(Field::strain_rate_xy, k, 0.5 * (lxy + lyx));
      set(Field::strain_rate_yy, k, lyy);
      const double rotation = 0.5 * (lxy - lyx);
      set(Field::continuum_rotation, k, rotation);

      const double inertia = sums(k, s_inertia);
      double spin = nan;
      if (inertia > tiny * max_inertia && inertia > 0) {
        spin = sums(k, s_iw) / inertia;
        set(Field::spin, k, spin);
        set(Field::cosserat_rotation, k, spin - rotation);
        set(Field::temperature_rotational, k, std::max(0.0, sums(k, s_iww) - inertia * spin * spin) / rho);
      }

      // Kinetic stress: Σ m (v - u)(v - u) φ = Σ m v v φ - ρ u u.
      const double kxx = sums(k, s_mvxx) - rho * ux * ux, kxy = sums(k, s_mvxy) - rho * ux * uy,
                   kyy = sums(k, s_mvyy) - rho * uy * uy;
      set(Field::kinetic_stress_xx, k, kxx);
      set(Field::kinetic_stress_xy, k, kxy);
      set(Field::kinetic_stress_yy, k, kyy);
      const double sxx = sums(k, s_sxx) + kxx, sxy = sums(k, s_sxy) + kxy, syx = sums(k, s_syx) + kxy,
                   syy = sums(k, s_syy) + kyy;
      set(Field::stress_xx, k, sxx);
      set(Field::stress_xy, k, sxy);
      set(Field::stress_yx, k, syx);
      set(Field::stress_yy, k, syy);
      set(Field::stress_antisymmetric, k, 0.5 * (sxy - syx));
      set(Field::friction_ratio, k, syy != 0 ? -syx / syy : nan);
      set(Field::temperature_translational, k, std::max(0.0, kxx + kyy) / (2 * rho));
      if (!std::isnan(spin)) {
        // Σ I (ω - ω̄)(v - u) φ = Σ I ω v φ - ω̄ Σ I v φ - u Σ I ω φ + ω̄ u Σ I φ.
        const double kx = sums(k, s_iwvx) - spin * sums(k, s_ivx) - ux * sums(k, s_iw) + spin * ux * inertia;
        const double ky = sums(k, s_iwvy) - spin * sums(k, s_ivy) - uy * sums(k, s_iw) + spin * uy * inertia;
        set(Field::couple_stress_x, k, sums(k, s_mx) + kx);
        set(Field::couple_stress_y, k, sums(k, s_my) + ky);
      }
    }
    const double ends = sums(k, s_ends);
    if (ends > tiny * max_ends && ends > 0) {
      set(Field::cosserat_rotation_contacts, k, sums(k, s_wc) / ends);
      set(Field::cosserat_rotation_homothetic, k, sums(k, s_wh) / ends);
      set(Field::cosserat_rotation_antithetic, k, sums(k, s_wa) / ends);
    }
    const double contacts = sums(k, s_contacts);
    set(Field::contact_density, k, contacts);
    if (contacts > tiny * max_contacts && contacts > 0) {
      set(Field::rolling_intensity, k, sums(k, s_roll) / contacts);
      set(Field::dislocation_intensity, k, sums(k, s_dis) / contacts);
      if (sums.sliding_velocity_known) set(Field::sliding_intensity, k, sums(k, s_slid) / contacts);
      set(Field::sliding_fraction, k, sums(k, s_sliding) / contacts);
    }
  }
  // Computed all, kept what was asked for: the formulas share their intermediate values.
  for (std::size_t f = 0; f < field_count; ++f)
    if (!fields[f]) out[f] = {};
  return out;
}

}  // namespace gouge::homogenization
