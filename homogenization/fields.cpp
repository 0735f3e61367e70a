#include "fields.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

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

Fields derive_fields(const FieldSums& sums, bool one_dimensional) {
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
  return out;
}

}  // namespace gouge::homogenization
