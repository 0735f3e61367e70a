#include "field_sums.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::homogenization {
namespace {

// Adds disk p with weight `phi` and separation (Δx, Δy) = x_p - r to the slots of the
// groups asked for at `v`.
inline void add_disk(double* v, const SumGroups& g, double phi, double ddx, double ddy, double m, double inertia,
                     double area, double vx, double vy, double w) {
  const double mp = m * phi, ip = inertia * phi;
  if (g.disk_mass) {
    v[s_area] += area * phi;
    v[s_mass] += mp;
    v[s_px] += mp * vx;
    v[s_py] += mp * vy;
  }
  if (g.disk_kinetic) {
    v[s_mvxx] += mp * vx * vx;
    v[s_mvxy] += mp * vx * vy;
    v[s_mvyy] += mp * vy * vy;
  }
  if (g.disk_inertia) {
    v[s_inertia] += ip;
    v[s_iw] += ip * w;
    v[s_iww] += ip * w * w;
    v[s_ivx] += ip * vx;
    v[s_ivy] += ip * vy;
    v[s_iwvx] += ip * w * vx;
    v[s_iwvy] += ip * w * vy;
  }
  if (g.disk_gradient) {
    v[s_mdx] += mp * ddx;
    v[s_mdy] += mp * ddy;
    v[s_mdxx] += mp * ddx * ddx;
    v[s_mdxy] += mp * ddx * ddy;
    v[s_mdyy] += mp * ddy * ddy;
    v[s_mdxvx] += mp * ddx * vx;
    v[s_mdxvy] += mp * ddx * vy;
    v[s_mdyvx] += mp * ddy * vx;
    v[s_mdyvy] += mp * ddy * vy;
  }
}

inline void add_ends(double* v, double phi, double count, double w, double wh, double wa) {
  v[s_ends] += phi * count;
  v[s_wc] += phi * w;
  v[s_wh] += phi * wh;
  v[s_wa] += phi * wa;
}

// Λ and its first moment Λs = ∫ s φ ds. The couple stress carries each end's torque
// along the branch with weights 1 - s (from i) and s (from j); the law's moment M (on i,
// -M on j) is carried unchanged from i to j:
//   m_k += b_k (f_t (R_i (Λ - Λs) - R_j Λs) - M Λ)   (compression positive, as σ)
// so that ∂_k m_k = Σ_c (τ_i + τ_j) Λ - Σ_p τ_p φ_p exactly (docs/homogenization.md).
inline void add_contact(double* v, double lambda, double moment, const ContactQuantities& c) {
  v[s_contacts] += lambda;
  v[s_sxx] += lambda * c.bx * c.fx;
  v[s_sxy] += lambda * c.bx * c.fy;
  v[s_syx] += lambda * c.by * c.fx;
  v[s_syy] += lambda * c.by * c.fy;
  const double couple = c.tangential_force * (c.radius_i * (lambda - moment) - c.radius_j * moment) - c.moment * lambda;
  v[s_mx] += c.bx * couple;
  v[s_my] += c.by * couple;
  v[s_roll] += lambda * std::abs(c.rolling);
  v[s_dis] += lambda * std::abs(c.dislocation);
  if (!std::isnan(c.sliding_velocity)) v[s_slid] += lambda * std::abs(c.sliding_velocity);  // unknown: flagged
  v[s_sliding] += lambda * (c.sliding ? 1.0 : 0.0);
}

// Each contact end counts at its disk's centre: sum them per disk first, so that the
// kernel is evaluated once per disk and node, not twice per contact and node.
struct EndSums {
  std::vector<double> count, w, wh, wa;
};
EndSums end_sums(std::size_t disks, const std::vector<ContactQuantities>& contacts) {
  EndSums e{std::vector<double>(disks, 0.0), std::vector<double>(disks, 0.0), std::vector<double>(disks, 0.0),
            std::vector<double>(disks, 0.0)};
  for (const ContactQuantities& q : contacts) {
    e.count[q.i] += 1;
    e.w[q.i] += q.cosserat_i;
    e.wh[q.i] += q.homothetic_i;
    e.wa[q.i] += q.antithetic_i;
    e.count[q.j] += 1;
    e.w[q.j] += q.cosserat_j;
    e.wh[q.j] += q.homothetic_j;
    e.wa[q.j] += q.antithetic_j;
  }
  return e;
}

bool sliding_known(const std::vector<ContactQuantities>& contacts) {
  return std::none_of(contacts.begin(), contacts.end(),
                      [](const ContactQuantities& c) { return std::isnan(c.sliding_velocity); });
}

bool any_of(const SumSet& needed, Sum first, Sum last) {
  for (std::size_t k = first; k <= last; ++k)
    if (needed[k]) return true;
  return false;
}

}  // namespace

SumGroups sum_groups(const SumSet& needed) {
  SumGroups g;
  g.disk_mass = any_of(needed, s_area, s_py);
  g.disk_kinetic = any_of(needed, s_mvxx, s_mvyy);
  g.disk_inertia = any_of(needed, s_inertia, s_iwvy);
  g.disk_gradient = any_of(needed, s_mdx, s_mdyvy);
  g.contact_ends = any_of(needed, s_ends, s_wa);
  g.contact_lines = any_of(needed, s_contacts, s_sliding);
  return g;
}

void FieldSums::add(const FieldSums& other, double weight) {
  for (std::size_t k = 0; k < value.size(); ++k) value[k] += weight * other.value[k];
  sliding_velocity_known = sliding_velocity_known && other.sliding_velocity_known;
}

void FieldSums::scale(double factor) {
  for (double& x : value) x *= factor;
}

FieldSums accumulate(const Grid2D& grid, const Kernel& kernel, const dem::Snapshot& s, const DiskQuantities& disks,
                     const std::vector<ContactQuantities>& contacts, const SumGroups& groups) {
  FieldSums sums(grid.size());
  sums.sliding_velocity_known = sliding_known(contacts);
  const double c = kernel.support_2d();
  const EndSums ends = groups.contact_ends ? end_sums(s.x.size(), contacts) : end_sums(s.x.size(), {});
  const std::size_t disk_count = groups.any_disk() ? s.x.size() : 0;
  for (std::size_t p = 0; p < disk_count; ++p) {
    const double xp = s.x[p], yp = s.y[p];
    grid.for_each_node_near(xp, xp, yp, yp, c, [&](std::size_t node, double rx, double ry) {
      const double ddx = xp - rx, ddy = yp - ry;
      const double phi = kernel.value_2d(ddx, ddy);
      if (phi == 0) return;
      double* v = sums.at(node);
      add_disk(v, groups, phi, ddx, ddy, disks.mass[p], disks.inertia[p], disks.area[p], s.vx[p], s.vy[p], s.spin[p]);
      if (ends.count[p] > 0) add_ends(v, phi, ends.count[p], ends.w[p], ends.wh[p], ends.wa[p]);
    });
  }
  if (!groups.contact_lines) return sums;
  for (const ContactQuantities& q : contacts) {
    const double xi = s.x[q.i], yi = s.y[q.i];
    const double xj = xi + q.bx, yj = yi + q.by;  // j's image next to i
    grid.for_each_node_near(std::min(xi, xj), std::max(xi, xj), std::min(yi, yj), std::max(yi, yj), c,
                            [&](std::size_t node, double rx, double ry) {
                              double moment = 0;
                              const double lambda = kernel.line_2d(xi - rx, yi - ry, q.bx, q.by, &moment);
                              if (lambda != 0) add_contact(sums.at(node), lambda, moment, q);
                            });
  }
  return sums;
}

FieldSums accumulate(const Profile& profile, const Kernel& kernel, const dem::Snapshot& s, const DiskQuantities& disks,
                     const std::vector<ContactQuantities>& contacts, const SumGroups& groups) {
  FieldSums sums(profile.size());
  sums.sliding_velocity_known = sliding_known(contacts);
  const double c = kernel.support_1d();
  const double per_length = 1.0 / profile.length;  // x-average over the periodic cell
  const EndSums ends = groups.contact_ends ? end_sums(s.x.size(), contacts) : end_sums(s.x.size(), {});
  const std::size_t disk_count = groups.any_disk() ? s.x.size() : 0;
  for (std::size_t p = 0; p < disk_count; ++p) {
    const double yp = s.y[p];
    profile.for_each_node_near(yp, yp, c, [&](std::size_t node, double ry) {
      const double ddy = yp - ry;
      const double phi = kernel.value_1d(ddy) * per_length;
      if (phi == 0) return;
      double* v = sums.at(node);
      add_disk(v, groups, phi, 0.0, ddy, disks.mass[p], disks.inertia[p], disks.area[p], s.vx[p], s.vy[p], s.spin[p]);
      if (ends.count[p] > 0) add_ends(v, phi, ends.count[p], ends.w[p], ends.wh[p], ends.wa[p]);
    });
  }
  if (!groups.contact_lines) return sums;
  for (const ContactQuantities& q : contacts) {
    const double yi = s.y[q.i], yj = yi + q.by;
    profile.for_each_node_near(std::min(yi, yj), std::max(yi, yj), c, [&](std::size_t node, double ry) {
      const double lambda = kernel.line_1d(yi - ry, q.by) * per_length;
      if (lambda != 0) add_contact(sums.at(node), lambda, kernel.line_moment_1d(yi - ry, q.by) * per_length, q);
    });
  }
  return sums;
}

}  // namespace gouge::homogenization
