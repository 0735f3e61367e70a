// The elastic probe (dem/protocol.cpp; docs/physics.md, "Elastic probe") on the small
// scene of the engine tests (200 disks, L = 30): the moduli against an independent
// upper bound (the affine field), against the time series read independently, and the
// probe's linearity, its scaling with the contact stiffness and its reversibility.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "dem/protocol.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

// The small scene relaxed to its criterion (with the 3000 of small_scene it runs out of
// time, and the probe's first hold still settles), probed at γ_p = 5e-5: this packing is
// linear below about 6e-5 (G = 0.0669 from 1e-5 to 5e-5, 0.0637 at 1e-4 (the default is 3e-5) and
// 0.0603 at 2e-4, where contacts near the Coulomb limit slip; the hysteresis, 3e-4 at
// 5e-5, grows to 0.011 at 1e-4).
SceneParameters probe_scene(double stiffness_factor = 1) {
  SceneParameters s = test_scenes::small_scene(0.001, true);
  s.protocol.relaxation_max_time = 30000;
  s.protocol.probe_shear_strain = 5e-5;
  s.material.contact.normal_stiffness *= stiffness_factor;
  s.material.contact.tangential_stiffness *= stiffness_factor;
  s.protocol.elastic_probe = true;
  return s;
}

// The scene's run up to the first step of the probe.
Protocol until_probe(const SceneParameters& scene) {
  Protocol run(scene);
  while (run.stage() != Stage::probe) run.advance(1);
  EXPECT_TRUE(run.state().relaxed);
  return run;
}

// The probe of `scene` from the state `prepared` (at the probe's first step), to its end.
Protocol probe_from(const Protocol& prepared, const SceneParameters& scene) {
  Protocol run(scene, prepared.cell().state(), prepared.state(), prepared.series());
  // To the probe's last step exactly (the shear starts there).
  const ProtocolState& ps = prepared.state();
  const std::int64_t end = ps.probe_start_step + probe_phases * probe_samples_per_phase * ps.sample_interval;
  run.advance(end - run.cell().state().totals.steps);
  EXPECT_EQ(run.stage(), Stage::shear);
  EXPECT_TRUE(run.state().probe.measured);
  return run;
}

// The affine (Voigt) upper bound of the probe's G from the contact network of `run`
// (listed at its last step: the probe's start state).
//
// Derivation. Shear the layer by a small γ with the field u_x = γ (y - y_bottom) on the
// free disks, 0 on the bottom plate's disks and γ h on the top plate's (their prescribed
// motion, h the wall gap), free disks turned by θ = -γ/2 (the material rotation of the
// simple shear), plate disks not turned (they never rotate). A contact i→j with unit
// normal n (from i to j) and t = z × n = (-n_y, n_x) then changes its normal spring by
// δ_n = (u_j - u_i)·n and its tangential spring by the slip of i's contact point past
// j's (contact_law.hpp: v_t = ω_i R_i + ω_j R_j + (v_i - v_j)·t), δ_t = (u_i - u_j)·t +
// θ_i R_i + θ_j R_j. Its energy is ½ kn δ_n² + ½ kt δ_t². Between two free disks at
// branch vector ℓ n (ℓ ≈ R_i + R_j): u_j - u_i = γ ℓ n_y e_x, so δ_n = γ ℓ n_x n_y and
// δ_t = -γ ℓ n_y² + γ ℓ / 2 = γ ℓ (n_x² - n_y²) / 2, and with (n_x² - n_y²)² / 4 =
// 1/4 - n_x² n_y² the energy density ½ G γ² gives the classic
//   G_affine = (1/A) Σ_c ℓ_c² [kn n_x² n_y² + kt (1/4 - n_x² n_y²)],   A = L h,
// (contacts with a plate disk are summed with their own δ_n, δ_t above). The field is
// admissible (it moves the plates as the probe does and keeps the walls), so by the
// principle of minimum potential energy the relaxed response stores less: G ≤ G_affine;
// contacts at the Coulomb limit and the compressive prestress (its geometric stiffness
// -f_n / ℓ) only soften it further.
double affine_shear_modulus(const Protocol& run) {
  const CellState& st = run.cell().state();
  const Particles& p = st.particles;
  const double L = run.cell().cell().length, h = st.walls.gap(), gamma = 1;
  const auto& law = run.scene().material.contact;
  std::vector<double> ux(p.size()), theta(p.size());
  for (std::size_t i = 0; i < p.size(); ++i) {
    const bool top = i >= p.top_begin(), bottom = i >= p.bottom_begin() && !top;
    ux[i] = top ? gamma * h : bottom ? 0.0 : gamma * (p.y[i] - st.walls.bottom_y);
    theta[i] = i < p.free_count ? -0.5 * gamma : 0.0;
  }
  double energy = 0;
  std::size_t counted = 0;
  for (const ContactRecord& c : run.cell().contacts()) {
    double dx = p.x[c.j] - p.x[c.i];
    dx -= L * std::round(dx / L);
    const double dy = p.y[c.j] - p.y[c.i], l = std::hypot(dx, dy);
    const double nx = dx / l, ny = dy / l, tx = -ny;
    const double du = ux[c.j] - ux[c.i];  // u_j - u_i, along x only
    const double normal = du * nx;
    const double tangential = -du * tx + theta[c.i] * p.radius[c.i] + theta[c.j] * p.radius[c.j];
    energy += 0.5 * (law.normal_stiffness * normal * normal + law.tangential_stiffness * tangential * tangential);
    ++counted;
  }
  EXPECT_GT(counted, p.free_count) << "the start state's contacts must be listed";
  return 2 * energy / (gamma * gamma * L * h);
}

// G and M read from the probe's rows of the time series (stage 4), independently of the
// protocol's own sums: the second half of each hold (128 samples a phase), τ = F_t / L
// against the series' strain, F_n / L against the relative gap.
struct SeriesModuli {
  double shear = 0, constrained = 0;
};
SeriesModuli moduli_from_series(const Protocol& run) {
  const TimeSeries& s = run.series();
  std::size_t first = 0;
  while (s[first].stage != 4) ++first;
  const double L = run.cell().cell().length;
  auto hold = [&](int k, auto value) {
    double sum = 0;
    const std::size_t begin = first + static_cast<std::size_t>(2 * k) * 128 + 64;
    for (std::size_t i = begin; i < begin + 64; ++i) sum += value(s[i]);
    return sum / 64;
  };
  auto stress = [&](const Sample& r) { return r.force_tangential / L; };
  auto strain = [&](const Sample& r) { return r.shear_strain; };
  auto normal = [&](const Sample& r) { return r.force_normal / L; };
  auto gap = [&](const Sample& r) { return r.plate_top_y - r.plate_bottom_y; };
  SeriesModuli m;
  m.shear = (hold(1, stress) - 0.5 * (hold(0, stress) + hold(2, stress))) /
            (hold(1, strain) - 0.5 * (hold(0, strain) + hold(2, strain)));
  const double h = 0.5 * (hold(2, gap) + hold(4, gap));
  m.constrained = (hold(3, normal) - 0.5 * (hold(2, normal) + hold(4, normal))) / ((h - hold(3, gap)) / h);
  return m;
}

void print(const char* what, const ProbeResult& r) {
  std::printf(
      "%s: G = %.5g +- %.2g, M = %.5g +- %.2g, nu = %.4f +- %.2g, hysteresis %.3g, gap %.4g, "
      "de %.2e, dz %.2e\n",
      what, r.shear_modulus, r.shear_modulus_err, r.constrained_modulus, r.constrained_modulus_err, r.poisson_ratio,
      r.poisson_ratio_err, r.hysteresis, r.gap, r.void_ratio_change, r.coordination_change);
}

class ElasticProbe : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    prepared_ = new Protocol(until_probe(probe_scene()));
    probed_ = new Protocol(probe_from(*prepared_, probe_scene()));
    print("probe", probed_->state().probe);
  }
  static void TearDownTestSuite() {
    delete probed_;
    delete prepared_;
  }
  static Protocol* prepared_;
  static Protocol* probed_;
};
Protocol* ElasticProbe::prepared_ = nullptr;
Protocol* ElasticProbe::probed_ = nullptr;

// 0 < G ≤ G_affine and M > G; measured G = 0.06686, G_affine = 0.2545, G / G_affine =
// 0.263: the non-affine relaxation of this loose frictional packing (coordination 2.8,
// rattlers counted, kt / kn = 0.1) removes three quarters of the affine energy. Errors:
// G and M to better than 5 % (measured 0.02 % and 5e-6: the holds are quiet; the
// systematic part is the hysteresis, below). -1 < ν < 1/2 (measured 0.373).
TEST_F(ElasticProbe, ModuliArePositiveAndBelowTheAffineBound) {
  const ProbeResult& r = probed_->state().probe;
  const double affine = affine_shear_modulus(*prepared_);
  std::printf("G = %.5g, G_affine = %.5g: G / G_affine = %.3f\n", r.shear_modulus, affine, r.shear_modulus / affine);
  EXPECT_GT(r.shear_modulus, 0);
  EXPECT_GT(r.constrained_modulus, r.shear_modulus);
  EXPECT_LE(r.shear_modulus, affine);
  EXPECT_LT(r.shear_modulus_err, 0.05 * r.shear_modulus);
  EXPECT_LT(r.constrained_modulus_err, 0.05 * r.constrained_modulus);
  EXPECT_GT(r.poisson_ratio, -1);
  EXPECT_LT(r.poisson_ratio, 0.5);
  EXPECT_EQ(r.shear_strain, probe_scene().protocol.probe_shear_strain);
  EXPECT_EQ(r.pressure, probe_scene().loading.pressure);
}

// The protocol's G and M against the same differences taken in the test from the time
// series (strain from the series' column, the load from F_n): within 1 % (measured 2e-7
// and 3e-7; they differ by the series' strain ∫ 2 v / gap dt against γ_p, and by
// F_n against the applied load).
TEST_F(ElasticProbe, ModuliAgreeWithTheTimeSeries) {
  const ProbeResult& r = probed_->state().probe;
  const SeriesModuli m = moduli_from_series(*probed_);
  std::printf("series: G = %.5g, M = %.5g; protocol / series - 1: %.2e, %.2e\n", m.shear, m.constrained,
              r.shear_modulus / m.shear - 1, r.constrained_modulus / m.constrained - 1);
  EXPECT_NEAR(r.shear_modulus / m.shear, 1, 0.01);
  EXPECT_NEAR(r.constrained_modulus / m.constrained, 1, 0.01);
}

// Reversibility: shearing back returns τ to within 1 % of Δτ (measured 2.5e-4; 0.011 at
// γ_p = 1e-4, where contacts slip), and the probe leaves the packing as it
// found it: void ratio within 1e-6 and coordination within 0.01 (measured -1e-8 and 0).
TEST_F(ElasticProbe, IsReversible) {
  const ProbeResult& r = probed_->state().probe;
  EXPECT_LT(r.hysteresis, 0.01);
  EXPECT_LT(std::abs(r.void_ratio_change), 1e-6);
  EXPECT_LT(std::abs(r.coordination_change), 0.01);
  // The plates are back where they were, the load is p0 L again.
  EXPECT_NEAR(probed_->cell().state().totals.plate_offset, 0, 1e-12);
  EXPECT_EQ(probed_->cell().state().walls.load, prepared_->cell().state().walls.load);
}

// Linearity: half the strain from the same state changes G by less than 1 % (measured
// 1e-4): the probe is in the linear range (a slipping contact would soften the larger
// step first: from 1e-4 to 5e-5 G changes by 4.9 % on this packing).
TEST_F(ElasticProbe, HalfTheStrainGivesTheSameModulus) {
  SceneParameters half = probe_scene();
  half.protocol.probe_shear_strain *= 0.5;
  const Protocol run = probe_from(*prepared_, half);
  print("half strain", run.state().probe);
  const double G = probed_->state().probe.shear_modulus, G_half = run.state().probe.shear_modulus;
  EXPECT_NEAR(G_half / G, 1, 0.01);
}

// The probe of `prepared`'s state with kn and kt multiplied by `stiffness_factor` and
// the load by `pressure_factor`: the same network (the same disks, overlaps and spring
// histories), the same phase length.
Protocol probe_restiffened(const Protocol& prepared, double stiffness_factor, double pressure_factor) {
  SceneParameters scene = probe_scene(stiffness_factor);
  scene.loading.pressure *= pressure_factor;
  CellState cell = prepared.cell().state();
  cell.walls.load *= pressure_factor;
  ProtocolState ps = prepared.state();
  ps.probe_load *= pressure_factor;
  Protocol run(scene, std::move(cell), ps, prepared.series());
  const std::int64_t end = ps.probe_start_step + probe_phases * probe_samples_per_phase * ps.sample_interval;
  run.advance(end - run.cell().state().totals.steps);
  EXPECT_TRUE(run.state().probe.measured);
  return run;
}

// Doubling kn, kt and p0 together on the same network leaves it in equilibrium with the
// same overlaps, so the linear response doubles exactly: G and M double within 1 %
// (measured 1.9996 and 2.0000; the residual comes from the ramps' dynamics, faster
// relative to the same probe time with the stiffer springs).
TEST_F(ElasticProbe, DoublingStiffnessesAndPressureOnOneNetworkDoublesTheModuli) {
  const Protocol stiff = probe_restiffened(*prepared_, 2, 2);
  print("2 kn, 2 kt, 2 p0", stiff.state().probe);
  const ProbeResult &a = probed_->state().probe, &b = stiff.state().probe;
  std::printf("ratios: G %.4f, M %.4f\n", b.shear_modulus / a.shear_modulus,
              b.constrained_modulus / a.constrained_modulus);
  EXPECT_NEAR(b.shear_modulus / a.shear_modulus, 2, 0.02);
  EXPECT_NEAR(b.constrained_modulus / a.constrained_modulus, 2, 0.02);
}

// Doubling kn and kt at fixed p0 does not double G in these packings, and the test says
// by how much it falls short. By dimensional analysis G / kn is a function of p0 / kn
// (and kt / kn, μ, the network), so only kn, kt and p0 doubled together double G (the
// test above); at fixed p0 the contacts' Coulomb limits μ f_n stay where p0 puts them
// while the springs stiffen, and on the same start state the expansion to half the
// overlaps brings more contacts to the limit. Measured G(2 kn, 2 kt) / G(kn, kt) = 1.215
// (M: 1.86); tested: within [1.1, 2.05] (above 1: stiffer springs; at most 2 but for
// the prestress term f_n / ℓ of about 1 % of kt, which is the same in both).
// A packing prepared anew with the doubled stiffnesses is another network: on this
// 200-disk cell its G differs from the first by a factor 1.15 (seed 1) or 1.81 (seed 2),
// within the spread of realisations (seeds 1 and 2 at the same stiffness: G = 0.067 and
// 0.045), so that comparison has no honest tolerance and is not tested.
TEST_F(ElasticProbe, DoublingTheStiffnessesAtFixedPressureStiffensLessThanTwice) {
  const Protocol stiff = probe_restiffened(*prepared_, 2, 1);
  print("2 kn, 2 kt, p0", stiff.state().probe);
  const double ratio = stiff.state().probe.shear_modulus / probed_->state().probe.shear_modulus;
  std::printf("G(2 kn, 2 kt) / G(kn, kt) = %.3f at fixed p0\n", ratio);
  EXPECT_GT(ratio, 1.1);
  EXPECT_LT(ratio, 2.05);
}

}  // namespace
