// Coarse-graining of synthetic states built directly as dem::Snapshot: conservation of
// mass and momentum, rigid rotation, affine simple shear (with spins following the
// continuum rotation, and held at zero), the periodic seam, the stress virial, and the
// homothetic / antithetic split of a contact's Cosserat couple.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "cg_helpers.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/discrete_quantities.hpp"
#include "homogenization/field_sums.hpp"

namespace gouge::homogenization {
namespace {

using testing::add_neighbour_contacts;
using testing::random_packing;
using testing::triangular_lattice;

const KernelType all_kernels[] = {KernelType::gaussian, KernelType::lucy, KernelType::heaviside};

CoarseGrainResult cg_one(const dem::Snapshot& s, double length, KernelType kernel, double width, int nx = 0,
                         int ny = 0) {
  CoarseGrainOptions o;
  o.kernel = kernel;
  o.width = width;
  o.nx = nx;
  o.ny = ny;
  o.per_snapshot = false;
  return coarse_grain({s}, {0}, length, 1.0, o);
}

const std::vector<double>& field(const Fields& f, const char* name) {
  const std::size_t k = field_index(name);
  EXPECT_LT(k, field_count) << name;
  return f[k];
}

// Integral over the grid / the profile of density and momentum density.
struct Totals {
  double mass = 0, px = 0, py = 0;
};
Totals grid_totals(const CoarseGrainResult& r) {
  Totals t;
  const auto& rho = field(r.grid_mean, "density");
  const auto& ux = field(r.grid_mean, "velocity_x");
  const auto& uy = field(r.grid_mean, "velocity_y");
  for (std::size_t k = 0; k < rho.size(); ++k) {
    t.mass += rho[k] * r.grid.cell_area();
    if (!std::isnan(ux[k])) {
      t.px += rho[k] * ux[k] * r.grid.cell_area();
      t.py += rho[k] * uy[k] * r.grid.cell_area();
    }
  }
  return t;
}
Totals profile_totals(const CoarseGrainResult& r) {
  Totals t;
  const auto& rho = field(r.profile_mean, "density");
  const auto& ux = field(r.profile_mean, "velocity_x");
  const auto& uy = field(r.profile_mean, "velocity_y");
  const double strip = r.profile.length * r.profile.dy();
  for (std::size_t k = 0; k < rho.size(); ++k) {
    t.mass += rho[k] * strip;
    if (!std::isnan(ux[k])) {
      t.px += rho[k] * ux[k] * strip;
      t.py += rho[k] * uy[k] * strip;
    }
  }
  return t;
}

TEST(CoarseGrainSynthetic, IntegralsOfDensityAndMomentumEqualTheParticleTotals) {
  const double L = 40;
  dem::Snapshot s = random_packing(L, 20, 250, 7);
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0, 1e-3);
  double mass = 0, px = 0, py = 0;
  for (std::size_t p = 0; p < s.x.size(); ++p) {
    s.vx[p] = 2e-3 + g(rng);
    s.vy[p] = -1e-3 + g(rng);
    const double m = std::numbers::pi * s.radius[p] * s.radius[p];
    mass += m;
    px += m * s.vx[p];
    py += m * s.vy[p];
  }
  // Stated tolerance (docs/homogenization.md): relative 1e-3 (Gaussian, Lucy) and 5e-3
  // (Heaviside) with the default spacing (grid w/2, bins w/4): the kernels are sampled at
  // the nodes, and the jumps of the truncated Gaussian and the Heaviside dominate.
  for (KernelType t : all_kernels) {
    for (double w : {0.7, 1.5}) {
      const CoarseGrainResult r = cg_one(s, L, t, w);
      const double tol = t == KernelType::heaviside ? 5e-3 : 1e-3;
      for (const Totals& got : {grid_totals(r), profile_totals(r)}) {
        EXPECT_NEAR(got.mass / mass, 1.0, tol) << kernel_name(t) << " w=" << w;
        EXPECT_NEAR(got.px / px, 1.0, tol) << kernel_name(t) << " w=" << w;
        EXPECT_NEAR(got.py / py, 1.0, tol) << kernel_name(t) << " w=" << w;
      }
    }
  }
}

// Nodes of the grid at least `margin` inside the disks' region given by `inside`.
template <class F>
std::vector<std::size_t> interior_nodes(const Grid2D& g, F inside) {
  std::vector<std::size_t> out;
  for (int iy = 0; iy < g.ny; ++iy)
    for (int ix = 0; ix < g.nx; ++ix)
      if (inside(g.x(ix), g.y(iy))) out.push_back(static_cast<std::size_t>(iy) * g.nx + ix);
  return out;
}

TEST(CoarseGrainSynthetic, RigidRotationGivesZeroStrainRateAndZeroCosseratRotation) {
  // Touching equal disks (d = R_i + R_j), so that the contacts' branch rotation rate
  // Ω_ij = (v_j - v_i)·t/(R_i + R_j) is exactly the rigid rotation rate too.
  const double L = 60, cx = 30, cy = 30, radius = 16, rate = 2e-3;
  const dem::Snapshot all = triangular_lattice(L, 60, 0.5);
  dem::Snapshot s = all;
  s.x.clear(), s.y.clear(), s.radius.clear();
  for (std::size_t p = 0; p < all.x.size(); ++p)
    if (std::hypot(all.x[p] - cx, all.y[p] - cy) < radius) {
      s.x.push_back(all.x[p]);
      s.y.push_back(all.y[p]);
      s.radius.push_back(all.radius[p]);
    }
  const std::size_t n = s.x.size();
  s.vx.resize(n), s.vy.resize(n), s.spin.assign(n, rate), s.kind.assign(n, 0);
  s.displacement_x.assign(n, 0), s.displacement_y.assign(n, 0);
  for (std::size_t p = 0; p < n; ++p) {
    s.vx[p] = -rate * (s.y[p] - cy);
    s.vy[p] = rate * (s.x[p] - cx);
  }
  add_neighbour_contacts(s, L, 1.0001, 1e-3, 1e-4);
  ASSERT_GT(s.contact_i.size(), 1000u);
  for (KernelType t : all_kernels) {
    const double w = 1.0;
    const CoarseGrainResult r = cg_one(s, L, t, w);
    const auto nodes = interior_nodes(
        r.grid, [&](double x, double y) { return std::hypot(x - cx, y - cy) < radius - r.kernel.support_2d() - 1.5; });
    ASSERT_GT(nodes.size(), 100u);
    const double tol = 1e-9 * rate;
    for (std::size_t k : nodes) {
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_xx")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_xy")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_yy")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "continuum_rotation")[k], rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "spin")[k], rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation_contacts")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation_homothetic")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation_antithetic")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "rolling_intensity")[k], 0, tol) << kernel_name(t);
    }
  }
}

dem::Snapshot sheared_packing(double L, double H, double rate, bool spins_follow) {
  dem::Snapshot s = random_packing(L, H, 520, 5);
  for (std::size_t p = 0; p < s.x.size(); ++p) {
    s.vx[p] = rate * (s.y[p] - 0.5 * H);
    s.vy[p] = 0;
    s.spin[p] = spins_follow ? -0.5 * rate : 0.0;  // continuum rotation of v_x = γ̇ y (counter-clockwise)
  }
  add_neighbour_contacts(s, L, 1.2, 1e-3, 0);
  return s;
}

TEST(CoarseGrainSynthetic, AffineShearGivesTheExactStrainRateAndZeroCosseratRotation) {
  const double L = 40, H = 30, rate = 1e-3;
  const dem::Snapshot s = sheared_packing(L, H, rate, true);
  for (KernelType t : all_kernels) {
    const CoarseGrainResult r = cg_one(s, L, t, 1.0);
    const double margin = r.kernel.support_2d() + 1.5;
    const auto nodes = interior_nodes(r.grid, [&](double, double y) { return y > margin && y < H - margin; });
    ASSERT_GT(nodes.size(), 100u);
    const double tol = 1e-9 * rate;
    std::size_t defined = 0;
    for (std::size_t k : nodes) {
      // Undefined (NaN) where the kernel's support holds fewer than three disks that
      // span a plane: possible for the Heaviside in the holes of this loose packing.
      if (std::isnan(field(r.grid_mean, "velocity_gradient_yx")[k])) continue;
      ++defined;
      EXPECT_NEAR(field(r.grid_mean, "velocity_gradient_yx")[k], rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "velocity_gradient_xy")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_xx")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_yy")[k], 0, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "strain_rate_xy")[k], 0.5 * rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "continuum_rotation")[k], -0.5 * rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation")[k], 0, tol) << kernel_name(t);
    }
    EXPECT_GT(defined, 0.95 * nodes.size()) << kernel_name(t);
    // The profile across the layer sees the same.
    for (int b = 0; b < r.profile.n; ++b) {
      const double y = r.profile.y(b);
      if (y < r.kernel.support_1d() + 1.5 || y > H - r.kernel.support_1d() - 1.5) continue;
      const std::size_t k = static_cast<std::size_t>(b);
      EXPECT_NEAR(field(r.profile_mean, "strain_rate_xy")[k], 0.5 * rate, tol) << kernel_name(t);
      EXPECT_NEAR(field(r.profile_mean, "cosserat_rotation")[k], 0, tol) << kernel_name(t);
    }
  }
}

TEST(CoarseGrainSynthetic, WithSpinsHeldAtZeroTheCosseratRotationIsTheContinuumRotation) {
  const double L = 40, H = 30, rate = 1e-3;
  const dem::Snapshot s = sheared_packing(L, H, rate, false);
  const CoarseGrainResult r = cg_one(s, L, KernelType::lucy, 1.0);
  const double margin = r.kernel.support_2d() + 1.5;
  const auto nodes = interior_nodes(r.grid, [&](double, double y) { return y > margin && y < H - margin; });
  for (std::size_t k : nodes) {
    if (std::isnan(field(r.grid_mean, "cosserat_rotation")[k])) continue;
    // W = ω - Ω with ω = 0: -Ω = ½(∂u_x/∂y - ∂u_y/∂x), the paper's Eq. 2 expression.
    EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation")[k], 0.5 * rate, 1e-9 * rate);
    EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation")[k], -field(r.grid_mean, "continuum_rotation")[k], 1e-12);
    // Non-rotating disks: every couple is homothetic (W_ij = W_ji = -Ω_ij).
    EXPECT_EQ(field(r.grid_mean, "cosserat_rotation_antithetic")[k], 0.0);
    EXPECT_NEAR(field(r.grid_mean, "cosserat_rotation_homothetic")[k],
                field(r.grid_mean, "cosserat_rotation_contacts")[k], 1e-15);
  }
}

TEST(CoarseGrainSynthetic, PeriodicWrapIsSeamless) {
  const double L = 40;
  dem::Snapshot s = random_packing(L, 20, 250, 9);
  std::mt19937 rng(2);
  std::normal_distribution<double> g(0, 1e-3);
  for (std::size_t p = 0; p < s.x.size(); ++p) s.vx[p] = g(rng), s.vy[p] = g(rng), s.spin[p] = g(rng);
  add_neighbour_contacts(s, L, 1.15, 1e-3, 2e-4);
  dem::Snapshot shifted = s;
  const double shift = 10;  // 20 nodes of 0.5
  for (double& x : shifted.x) x = std::fmod(x + shift, L);
  for (KernelType t : all_kernels) {
    CoarseGrainOptions o;
    o.kernel = t;
    o.width = 1.0;
    o.nx = 80;
    o.ny = 60;
    o.per_snapshot = false;
    const CoarseGrainResult a = coarse_grain({s}, {0}, L, 1.0, o);
    // Every kernel sum at every node is the same after the shift (round-off only), so
    // every field derived from them is too.
    const Kernel kernel(t, 1.0);
    const FieldSums sa = accumulate(a.grid, kernel, s, disk_quantities(s, 1.0), contact_quantities(s, L));
    const FieldSums sb =
        accumulate(a.grid, kernel, shifted, disk_quantities(shifted, 1.0), contact_quantities(shifted, L));
    for (std::size_t q = 0; q < sum_count; ++q) {
      double scale = 0;
      for (std::size_t k = 0; k < sa.nodes; ++k) scale = std::max(scale, std::abs(sa(k, static_cast<Sum>(q))));
      for (int iy = 0; iy < 60; ++iy)
        for (int ix = 0; ix < 80; ++ix) {
          const std::size_t ka = static_cast<std::size_t>(iy * 80 + ix),
                            kb = static_cast<std::size_t>(iy * 80 + (ix + 20) % 80);
          ASSERT_NEAR(sa(ka, static_cast<Sum>(q)), sb(kb, static_cast<Sum>(q)), 1e-12 * scale + 1e-300)
              << "sum " << q << " " << kernel_name(t);
        }
    }
    // The profile does not see x at all.
    const CoarseGrainResult b = coarse_grain({shifted}, {0}, L, 1.0, o);
    for (const char* name : {"density", "velocity_x", "stress_yx", "stress_yy", "spin", "cosserat_rotation"}) {
      const auto& fa = field(a.profile_mean, name);
      const auto& fb = field(b.profile_mean, name);
      for (std::size_t k = 0; k < fa.size(); ++k)
        if (!std::isnan(fa[k])) {
          ASSERT_NEAR(fa[k], fb[k], 1e-9 * std::abs(fa[k]) + 1e-18) << name;
        }
    }
  }
}

TEST(CoarseGrainSynthetic, StressIntegratesToTheContactVirial) {
  const double L = 40;
  dem::Snapshot s = random_packing(L, 20, 250, 4);
  add_neighbour_contacts(s, L, 1.2, 0, 0);
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t c = 0; c < s.normal_force.size(); ++c) {
    s.normal_force[c] = 1e-3 * (1 + u(rng));
    s.tangential_force[c] = 3e-4 * u(rng);
  }
  const auto contacts = contact_quantities(s, L);
  double vxx = 0, vxy = 0, vyx = 0, vyy = 0;
  for (const auto& c : contacts) vxx += c.bx * c.fx, vxy += c.bx * c.fy, vyx += c.by * c.fx, vyy += c.by * c.fy;
  for (KernelType t : all_kernels) {
    const CoarseGrainResult r = cg_one(s, L, t, 1.0);
    double g[4] = {0, 0, 0, 0}, p[4] = {0, 0, 0, 0};
    const char* names[4] = {"stress_xx", "stress_xy", "stress_yx", "stress_yy"};
    for (int q = 0; q < 4; ++q) {
      for (double v : field(r.grid_mean, names[q]))
        if (!std::isnan(v)) g[q] += v * r.grid.cell_area();
      for (double v : field(r.profile_mean, names[q]))
        if (!std::isnan(v)) p[q] += v * r.profile.length * r.profile.dy();
    }
    const double virial[4] = {vxx, vxy, vyx, vyy};
    const double scale = std::abs(vxx) + std::abs(vyy);
    // Same sampling tolerance as for the mass: 1e-3 (Gaussian, Lucy), 5e-3 (Heaviside).
    const double tol = (t == KernelType::heaviside ? 5e-3 : 1e-3) * scale;
    for (int q = 0; q < 4; ++q) {
      EXPECT_NEAR(g[q], virial[q], tol) << names[q] << " " << kernel_name(t);
      EXPECT_NEAR(p[q], virial[q], tol) << names[q] << " " << kernel_name(t);
    }
  }
}

TEST(CoarseGrainSynthetic, CouplesStressBalancesTheContactTorques) {
  // Any snapshot at rest: d m_y/dy (profile) = Σ_c (τ_i + τ_j) Λ_c - Σ_p τ_p ψ_p, per unit
  // length, with τ_i = -R_i f_t + M, τ_j = -R_j f_t - M (docs/homogenization.md, "Couple
  // stress"; M the rolling resistance's contact moment, which τ_i + τ_j does not see).
  const double L = 40;
  dem::Snapshot s = random_packing(L, 20, 250, 12);
  add_neighbour_contacts(s, L, 1.2, 0, 0);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-1, 1);
  for (std::size_t c = 0; c < s.normal_force.size(); ++c) {
    s.normal_force[c] = 1e-3 * (1 + u(rng));
    s.tangential_force[c] = 3e-4 * u(rng);
    s.contact_moment.push_back(2e-4 * u(rng));
  }
  std::vector<double> torque(s.x.size(), 0.0);
  for (std::size_t c = 0; c < s.contact_i.size(); ++c) {
    torque[s.contact_i[c]] += -s.radius[s.contact_i[c]] * s.tangential_force[c] + s.contact_moment[c];
    torque[s.contact_j[c]] += -s.radius[s.contact_j[c]] * s.tangential_force[c] - s.contact_moment[c];
  }
  for (KernelType t : all_kernels) {
    CoarseGrainOptions o;
    o.kernel = t;
    o.width = 1.0;
    o.profile_bins = 2000;
    o.per_snapshot = false;
    const CoarseGrainResult r = coarse_grain({s}, {0}, L, 1.0, o);
    const auto& m = field(r.profile_mean, "couple_stress_y");
    const Kernel& k = r.kernel;
    // Integrated form (the kernels with jumps have a derivative with steps):
    // m(y) - m(y_0) against the trapezoidal integral of the right-hand side.
    std::vector<double> rhs(static_cast<std::size_t>(r.profile.n), 0.0);
    for (int b = 0; b < r.profile.n; ++b) {
      const double y = r.profile.y(b);
      double v = 0;
      for (std::size_t c = 0; c < s.contact_i.size(); ++c) {
        const std::uint32_t i = s.contact_i[c], j = s.contact_j[c];
        v -= (s.radius[i] + s.radius[j]) * s.tangential_force[c] * k.line_1d(s.y[i] - y, s.y[j] - s.y[i]);
      }
      for (std::size_t p = 0; p < s.x.size(); ++p) v -= torque[p] * k.value_1d(s.y[p] - y);
      rhs[static_cast<std::size_t>(b)] = v / L;
    }
    int first = 0;
    while (std::isnan(m[static_cast<std::size_t>(first)])) ++first;
    double integral = 0, worst = 0, scale = 0;
    for (int b = first + 1; b < r.profile.n; ++b) {
      const std::size_t bb = static_cast<std::size_t>(b);
      integral += 0.5 * (rhs[bb - 1] + rhs[bb]) * r.profile.dy();
      if (std::isnan(m[bb])) break;
      const double lhs = m[bb] - m[static_cast<std::size_t>(first)];
      scale = std::max(scale, std::abs(lhs));
      worst = std::max(worst, std::abs(lhs - integral));
    }
    ASSERT_GT(scale, 0);
    // The trapezoidal rule on bins of w/70 sets this, not the identity: 2e-3 for the
    // smooth kernels; the Heaviside's right-hand side is a sum of ~1000 steps (0.1).
    EXPECT_LT(worst / scale, t == KernelType::heaviside ? 0.1 : 2e-3) << kernel_name(t);
  }
}

TEST(CoarseGrainSynthetic, CoupleSplitFollowsThePaperClassification) {
  // Pure rolling (antithetic, R_i W_ij + R_j W_ji = 0): all antithetic.
  CoupleSplit a = split_couple(1.0, 0.5, 2e-3, -4e-3);
  EXPECT_DOUBLE_EQ(a.homothetic_i, 0);
  EXPECT_DOUBLE_EQ(a.homothetic_j, 0);
  EXPECT_DOUBLE_EQ(a.antithetic_i, 2e-3);
  EXPECT_DOUBLE_EQ(a.antithetic_j, -4e-3);
  EXPECT_DOUBLE_EQ(a.rolling, 2e-3);
  // Homothetic (same sense): no antithetic part, no rolling.
  CoupleSplit h = split_couple(1.0, 0.8, 1e-3, 3e-3);
  EXPECT_DOUBLE_EQ(h.antithetic_i, 0);
  EXPECT_DOUBLE_EQ(h.antithetic_j, 0);
  EXPECT_DOUBLE_EQ(h.homothetic_i, 1e-3);
  EXPECT_DOUBLE_EQ(h.homothetic_j, 3e-3);
  // General antithetic: rolling = the common part min(|s_ij|, |s_ji|); the rest is homothetic.
  CoupleSplit g = split_couple(1.0, 1.0, 3e-3, -1e-3);
  EXPECT_DOUBLE_EQ(g.rolling, 1e-3);
  EXPECT_DOUBLE_EQ(g.antithetic_i, 1e-3);
  EXPECT_DOUBLE_EQ(g.antithetic_j, -1e-3);
  EXPECT_DOUBLE_EQ(g.homothetic_i, 2e-3);
  EXPECT_DOUBLE_EQ(g.homothetic_j, 0);
}

}  // namespace
}  // namespace gouge::homogenization
