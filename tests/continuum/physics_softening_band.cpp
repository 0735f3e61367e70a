// Softening Cosserat plasticity in the shear layer: the shear-band width is
// set by the internal length, not by the mesh (docs/continuum.md, section
// "Shear-band width"; the table of band widths comes from here), with the
// skew-symmetric and couple stresses in the yield invariant (default
// weights) and, as a second case, with both kept elastic.
#include "continuum/band_width.hpp"
#include "continuum/shear_layer.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

using namespace gouge::continuum;

namespace {
// Yield-invariant weights and coupling modulus of a case (docs/continuum.md,
// section 6, table of band widths).
struct BandCase {
  double a1, a2, a3, coupling_modulus;
  double load_step;         // top displacement per load step
  unsigned int load_steps;  // to the end of the run (peak at about 0.0051-0.0056)
};

// Default weights of DruckerPragerCosserat (3/8, 1/8, 1/4): skew-symmetric
// and couple stresses both yield; G_c = G keeps the slip-mode stiffness
// positive (Eq. (P10); G_c = G/2 collapses, measured).
BandCase skew_and_couple_yield() {
  // Steps of 5e-5: with 1e-4 a step cut before the peak (80 cells) shifted
  // the onset of localisation and the width by 7 % (measured).
  const DruckerPragerCosserat d;
  return {d.a1, d.a2, d.a3, 100.0, 5e-5, 120};
}
// Skew-symmetric and couple stresses elastic (a1 = a2 = 1/4, a3 = 0).
BandCase skew_and_couple_elastic() { return {0.25, 0.25, 0.0, 50.0, 1e-4, 65}; }

ShearLayerParameters softening_layer(const BandCase& c, unsigned int cells_y, double internal_length) {
  ShearLayerParameters p;
  p.length = 0.125;
  p.height = 1.0;
  p.cells_x = 2;
  p.cells_y = cells_y;
  p.elasticity = {100.0, 0.4, c.coupling_modulus, internal_length};
  p.plasticity_enabled = true;
  p.plasticity.friction_coefficient = 0.5;  // phi = 30 deg
  p.plasticity.residual_friction_coefficient = std::sin(17.5 * M_PI / 180.0);
  p.plasticity.friction_hardening = -20.0;
  p.plasticity.dilatancy_coefficient = 0.0;
  p.plasticity.a1 = c.a1;
  p.plasticity.a2 = c.a2;
  p.plasticity.a3 = c.a3;
  p.imperfection_amplitude = 0.05;
  p.imperfection_position = 0.5;
  p.imperfection_width = 0.05;
  p.normal_pressure = 1.0;
  p.final_top_displacement = c.load_step * c.load_steps;
  p.load_steps = c.load_steps;
  p.max_cuts = 6;
  return p;
}

// Width of the plastic-strain-increment profile of the load step that ends
// a fixed top displacement (5e-4) after the friction peak: the band that carries the softening. Later, once its centre
// has reached the residual friction, the active zone becomes two fronts that widen the band (docs/continuum.md) and the
// increment no longer measures a width. The displacement, not the record index, is fixed, so that a cut step (two
// records) does not shift the measurement.
double band_width_after_peak(const BandCase& c, unsigned int cells_y, double internal_length) {
  ShearLayer layer(softening_layer(c, cells_y, internal_length), MPI_COMM_WORLD);
  const auto s = layer.run(false);
  EXPECT_TRUE(s.completed) << s.message;
  const auto& h = layer.history();
  std::size_t peak = 0;
  for (std::size_t k = 0; k < h.size(); ++k)
    if (-h[k].force_x / h[k].force_y > -h[peak].force_x / h[peak].force_y) peak = k;
  // The increment of one nominal step that ends 5e-4 after the peak,
  // taken between the two records at those displacements: a cut step (two
  // records of half a step) does not change what is measured.
  const double target = h[peak].top_displacement + 5e-4;
  std::size_t k = h.size(), k0 = h.size();
  for (std::size_t j = peak; j < h.size(); ++j) {
    if (std::abs(h[j].top_displacement - target) < 1e-9) k = j;
    if (std::abs(h[j].top_displacement - (target - c.load_step)) < 1e-9) k0 = j;
  }
  EXPECT_LT(k, h.size()) << "no load step ends at top displacement " << target;
  EXPECT_LT(k0, k);
  if (k >= h.size() || k0 >= k) return 0.0;
  // Softening really happened: the plate friction dropped below its peak.
  EXPECT_LT(-h[k].force_x / h[k].force_y, 0.999 * (-h[peak].force_x / h[peak].force_y));
  const auto& prof = layer.profile_history()[k];
  const auto &gp1 = prof.get("plastic_strain"), &gp0 = layer.profile_history()[k0].get("plastic_strain");
  std::vector<double> increment(gp1.size());
  for (std::size_t j = 0; j < gp1.size(); ++j) increment[j] = gp1[j] - gp0[j];
  const auto b = half_maximum_width(prof.y, increment);
  EXPECT_FALSE(b.touches_boundary);
  EXPECT_NEAR(b.centre, 0.5, 0.02);  // the band forms on the imperfection
  if (k0 + 1 == k)                   // the recorded value uses this definition (one record for the step)
  {
    EXPECT_NEAR(b.width, h[k].band_width, 1e-12);
  }
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf(
        "  a1 = %.3f a2 = %.3f a3 = %.3f G_c = %g  l = %.3f  cells_y = %3u  peak at delta = %.4f (friction %.4f)"
        "  band width = %.4f  (%.2f l)  Newton %u  cuts %u\n",
        c.a1, c.a2, c.a3, c.coupling_modulus, internal_length, cells_y, h[peak].top_displacement,
        -h[peak].force_x / h[peak].force_y, b.width, b.width / internal_length, s.total_newton_iterations,
        s.total_cuts);
  return b.width;
}

// Three meshes, two internal lengths: widths within `spread` of their mean
// on each l, and their ratio for l = 0.1 / 0.05 between 1.5 and 2.5.
void check_band(const BandCase& c, double spread) {
  std::vector<double> w1, w2;
  for (unsigned int n : {40u, 80u, 160u}) w1.push_back(band_width_after_peak(c, n, 0.05));
  for (unsigned int n : {40u, 80u, 160u}) w2.push_back(band_width_after_peak(c, n, 0.10));
  for (const auto* w : {&w1, &w2}) {
    const double mean = (w->at(0) + w->at(1) + w->at(2)) / 3.0;
    for (double x : *w) EXPECT_NEAR(x / mean, 1.0, spread) << "band width depends on the mesh";
    // Resolved: at least two cells of the coarsest mesh across the band.
    EXPECT_GT(w->front(), 2.0 / 40.0);
  }
  const double ratio = w2.back() / w1.back();
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    std::printf("  width(l = 0.10) / width(l = 0.05) on the finest mesh = %.3f\n", ratio);
  // Doubling l doubles the width: a Cosserat band, not a mesh band.
  EXPECT_GT(ratio, 1.5);
  EXPECT_LT(ratio, 2.5);
}
}  // namespace

TEST(SofteningBand, SkewAndCoupleStressYieldWidthIsMeshIndependentAndScalesWithInternalLength) {
  // Measured spread 0.6 %, ratio 2.06 (docs/continuum.md); the issue asks for 10 %.
  check_band(skew_and_couple_yield(), 0.05);
}

TEST(SofteningBand, ElasticSkewAndCoupleStressWidthIsMeshIndependentAndScalesWithInternalLength) {
  // Measured spread 0.3 %, ratio 1.92.
  check_band(skew_and_couple_elastic(), 0.05);
}
