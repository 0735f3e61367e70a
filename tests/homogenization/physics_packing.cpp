// The coarse-grained fields of a real DEM run (the shared 400-disk quick-scene run):
// a relaxed packing under the plates carries σ_yy = p0 with a vanishing antisymmetric
// part; in the sheared critical state -σ_yx/σ_yy across the layer is the plates' μ*;
// profiles agree when the kernel width doubles and across kernels. Tolerances are stated
// with each check and in docs/homogenization.md.
#include <gtest/gtest.h>

#include <cmath>

#include "cg_helpers.hpp"
#include "dem/io/run_file.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/discrete_quantities.hpp"

namespace gouge::homogenization {
namespace {

struct Bulk {
  double lo, hi;  // y-range of the bulk: away from the plates' disks by the kernel's reach
};

Bulk bulk_of(const RunInput& run, const CoarseGrainResult& r) {
  double bottom = -1e300, top = 1e300;
  for (const SnapshotInfo& w : r.window) {
    const dem::Snapshot& s = run.snapshots[w.source_index];
    for (std::size_t p = 0; p < s.y.size(); ++p) {
      if (s.kind[p] == 1) bottom = std::max(bottom, s.y[p] + s.radius[p]);
      if (s.kind[p] == 2) top = std::min(top, s.y[p] - s.radius[p]);
    }
  }
  const double margin = r.kernel.support_1d() + 1.0;
  return {bottom + margin, top - margin};
}

// Mean over the bulk bins of a profile field, and its largest deviation from that mean.
struct BulkMean {
  double mean = 0, worst = 0;
  int bins = 0;
};
BulkMean bulk_mean(const CoarseGrainResult& r, const Bulk& b, const char* name) {
  const auto& f = r.profile_mean[field_index(name)];
  BulkMean m;
  for (int k = 0; k < r.profile.n; ++k)
    if (r.profile.y(k) > b.lo && r.profile.y(k) < b.hi) m.mean += f[static_cast<std::size_t>(k)], ++m.bins;
  m.mean /= std::max(1, m.bins);
  for (int k = 0; k < r.profile.n; ++k)
    if (r.profile.y(k) > b.lo && r.profile.y(k) < b.hi)
      m.worst = std::max(m.worst, std::abs(f[static_cast<std::size_t>(k)] - m.mean));
  return m;
}

const RunInput& run() {
  static const RunInput r = read_run_input(testing::shared_run().file);
  return r;
}

std::size_t relaxed_index() {
  for (std::size_t k = 0; k < run().snapshots.size(); ++k)
    if (run().snapshots[k].stage == 1) return k;
  ADD_FAILURE() << "no relaxation snapshot";
  return 0;
}

// The x-force of the gouge on the top plate's disks per unit length, summed from the
// snapshot's contact forces (no kernel, no virial): in static balance the layer's σ_yx
// equals it.
double top_plate_traction_x(const dem::Snapshot& s, double length) {
  double fx = 0;
  for (const ContactQuantities& q : contact_quantities(s, length)) {  // q.fx: force of i on j
    if (s.kind[q.j] == 2) fx += q.fx;
    if (s.kind[q.i] == 2) fx -= q.fx;
  }
  return fx / length;
}

TEST(CoarseGrainPhysics, RelaxedPackingCarriesThePressureWithoutAntisymmetricStress) {
  const double p0 = testing::shared_run().pressure;
  for (KernelType t : {KernelType::gaussian, KernelType::lucy, KernelType::heaviside}) {
    CoarseGrainOptions o;
    o.kernel = t;
    o.window.kind = TimeWindow::Kind::indices;
    o.window.first = o.window.last = static_cast<long>(relaxed_index());
    o.per_snapshot = false;
    const CoarseGrainResult r = coarse_grain(run(), o);
    const Bulk b = bulk_of(run(), r);
    const BulkMean syy = bulk_mean(r, b, "stress_yy");
    const BulkMean anti = bulk_mean(r, b, "stress_antisymmetric");
    const BulkMean sxy = bulk_mean(r, b, "stress_yx");
    const double plate = top_plate_traction_x(run().snapshots[relaxed_index()], run().cell_length);
    ASSERT_GT(syy.bins, 20);
    std::printf(
        "relaxed, %s: sigma_yy/p0 = %.4f (worst bin %.4f off), antisymmetric/p0 = %.2e, sigma_yx/p0 = %.2e, "
        "top plate traction/p0 = %.2e\n",
        kernel_name(t), syy.mean / p0, syy.worst / p0, anti.mean / p0, sxy.mean / p0, plate / p0);
    // Static balance: σ_yy is p0 in every bulk bin (1 %; measured 0.05 %), the mean
    // antisymmetric part vanishes (0.2 % of p0; measured 4e-4), and σ_yx is the traction
    // the plates hold. A frictional packing at rest may keep a residual shear (measured
    // 5e-3 to 5e-2 of p0 depending on the realisation), so it is compared with the top
    // plate's contact forces, within 1 % of p0.
    EXPECT_NEAR(syy.mean / p0, 1.0, 0.01) << kernel_name(t);
    EXPECT_LT(syy.worst / p0, 0.01) << kernel_name(t);
    EXPECT_LT(std::abs(anti.mean) / p0, 0.002) << kernel_name(t);
    EXPECT_NEAR(sxy.mean / p0, plate / p0, 0.01) << kernel_name(t);
  }
}

TEST(CoarseGrainPhysics, CriticalStateStressRatioMatchesThePlateFriction) {
  CoarseGrainOptions o;  // default window: the critical state
  o.per_snapshot = false;
  const CoarseGrainResult r = coarse_grain(run(), o);
  ASSERT_GE(r.window.size(), 5u);
  const Bulk b = bulk_of(run(), r);
  // μ* of the plates over the same strain window, from the time series.
  const dem::TimeSeries series = io::read_time_series(testing::shared_run().file);
  const double lo = r.window.front().shear_strain, hi = r.window.back().shear_strain;
  double mu = 0, fn = 0;
  int samples = 0;
  for (const auto& s : series)
    if (s.stage == 2 && s.shear_strain >= lo && s.shear_strain <= hi) mu += s.mu_eff, fn += s.force_normal, ++samples;
  ASSERT_GT(samples, 50);
  mu /= samples;
  fn /= samples;
  const BulkMean syx = bulk_mean(r, b, "stress_yx");
  const BulkMean syy = bulk_mean(r, b, "stress_yy");
  const double ratio = -syx.mean / syy.mean;
  std::printf("critical state: -sigma_yx/sigma_yy = %.4f, mu* = %.4f, sigma_yy = %.4g, F_n/L = %.4g (%zu snapshots)\n",
              ratio, mu, syy.mean, fn / run().cell_length, r.window.size());
  // Stated tolerance: 0.03 in the ratio (the snapshots are instants, μ* a mean over
  // every step of the window), 5 % in σ_yy against the plates' F_n / L.
  EXPECT_NEAR(ratio, mu, 0.03);
  EXPECT_NEAR(syy.mean / (fn / run().cell_length), 1.0, 0.05);
  // Across the layer (each bulk bin), the ratio stays within 0.06 of μ*.
  const auto& fr = r.profile_mean[field_index("friction_ratio")];
  for (int k = 0; k < r.profile.n; ++k)
    if (r.profile.y(k) > b.lo && r.profile.y(k) < b.hi) {
      EXPECT_NEAR(fr[static_cast<std::size_t>(k)], mu, 0.06) << "y = " << r.profile.y(k);
    }
}

TEST(CoarseGrainPhysics, ProfilesAgreeWhenTheWidthDoublesAndAcrossKernels) {
  const double v0 = testing::shared_run().shear_velocity, p0 = testing::shared_run().pressure;
  auto profile = [&](KernelType t, double w) {
    CoarseGrainOptions o;
    o.kernel = t;
    o.width = w;
    o.per_snapshot = false;
    o.profile_bins = 0;
    return coarse_grain(run(), o);
  };
  const CoarseGrainResult ref = profile(KernelType::gaussian, 1.0);
  const Bulk b = bulk_of(run(), profile(KernelType::gaussian, 2.0));  // the wider kernel's bulk
  struct Case {
    KernelType kernel;
    double width;
  };
  for (const Case c : {Case{KernelType::gaussian, 2.0}, Case{KernelType::lucy, 1.0}, Case{KernelType::lucy, 2.0},
                       Case{KernelType::heaviside, 1.0}}) {
    const CoarseGrainResult r = profile(c.kernel, c.width);
    // Compare at the reference's bins (linear interpolation of the other profile).
    auto at = [&](const CoarseGrainResult& q, const char* name, double y) {
      const auto& f = q.profile_mean[field_index(name)];
      const double s = (y - q.profile.y_lo) / q.profile.dy() - 0.5;
      const int k = std::clamp(static_cast<int>(std::floor(s)), 0, q.profile.n - 2);
      const double a = s - k;
      return (1 - a) * f[static_cast<std::size_t>(k)] + a * f[static_cast<std::size_t>(k + 1)];
    };
    double dv = 0, dsyy = 0, dsyx = 0, dnu = 0;
    for (int k = 0; k < ref.profile.n; ++k) {
      const double y = ref.profile.y(k);
      if (y < b.lo || y > b.hi) continue;
      dv = std::max(dv, std::abs(at(r, "velocity_x", y) - at(ref, "velocity_x", y)) / v0);
      dsyy = std::max(dsyy, std::abs(at(r, "stress_yy", y) - at(ref, "stress_yy", y)) / p0);
      dsyx = std::max(dsyx, std::abs(at(r, "stress_yx", y) - at(ref, "stress_yx", y)) / p0);
      dnu = std::max(dnu, std::abs(at(r, "solid_fraction", y) - at(ref, "solid_fraction", y)));
    }
    std::printf("%s w=%.1f vs gaussian w=1: max |du_x|/v0 = %.3f, |dsyy|/p0 = %.3f, |dsyx|/p0 = %.3f, |dnu| = %.3f\n",
                kernel_name(c.kernel), c.width, dv, dsyy, dsyx, dnu);
    // Stated tolerances (steady state, time-averaged over the window): 0.1 v0 in u_x,
    // 0.03 p0 in the stresses, 0.05 in ν (0.2 for the Heaviside, whose box of half-width
    // √3 w resolves the layering of the disks where the smooth kernels average it out).
    EXPECT_LT(dv, 0.1);
    EXPECT_LT(dsyy, 0.03);
    EXPECT_LT(dsyx, 0.03);
    EXPECT_LT(dnu, c.kernel == KernelType::heaviside ? 0.2 : 0.05);
  }
}

}  // namespace
}  // namespace gouge::homogenization
