// Return map and consistent tangent of the Cosserat Drucker-Prager law.
#include "continuum/cosserat_plasticity.hpp"
#include "tangent_check.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

using namespace gouge::continuum;

namespace {
// G_c != G so that the return is not radial (the general branch of Eq. (P6)).
const CosseratElasticity elastic{1.0, 0.3, 0.4, 0.5};

DruckerPragerCosserat softening_law() {
  DruckerPragerCosserat p;
  p.friction_coefficient = 0.5;
  p.dilatancy_coefficient = 0.2;
  p.cohesion = 1e-3;
  p.friction_hardening = -0.5;
  p.residual_friction_coefficient = 0.1;
  p.cohesion_hardening = 0.01;
  // General weights (a1 != a2): every projector of Eq. (P6) is active.
  p.a1 = 0.6;
  p.a2 = -0.1;
  p.a3 = 0.5;
  return p;
}

struct RandomPlasticState {
  GeneralisedVector strain;
  PlasticState old;
};

RandomPlasticState random_state(std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  RandomPlasticState s;
  for (unsigned int i = 0; i < n_generalised; ++i) s.strain[i] = 0.02 * u(rng);
  s.strain[zz] = 0.0;
  s.strain[xx] -= 0.02;  // compression: away from the apex
  s.strain[yy] -= 0.02;
  for (unsigned int i = 0; i < n_generalised; ++i) s.old.plastic_strain[i] = 0.002 * u(rng);
  s.old.equivalent_plastic_strain = 0.05 + 0.05 * std::abs(u(rng));
  return s;
}

double yield(const DruckerPragerCosserat& p, const GeneralisedVector& S, double gp) {
  const double mu = std::max(p.residual_friction_coefficient, p.friction_coefficient + p.friction_hardening * gp);
  const double c = p.cohesion + p.cohesion_hardening * gp;
  return generalised_shear_stress(p, S) - mu * mean_pressure(S) - c;
}
}  // namespace

TEST(CosseratPlasticity, InvariantWeights) {
  // tau^2 = a1 s_ij s_ij + a2 s_ij s_ji + a3 m_i m_i / l^2 written out by hand.
  DruckerPragerCosserat p;
  p.a1 = 0.6;
  p.a2 = -0.1;
  GeneralisedVector S = {{0.3, -0.1, 0.2, 0.15, -0.05, 0.07, -0.02}};
  const double pm = (0.3 - 0.1 + 0.2) / 3.0, s11 = 0.3 - pm, s22 = -0.1 - pm, s33 = 0.2 - pm;
  const double sn = s11 * s11 + s22 * s22 + s33 * s33;
  const double tau2 =
      p.a1 * (sn + 0.15 * 0.15 + 0.05 * 0.05) + p.a2 * (sn + 2 * 0.15 * -0.05) + p.a3 * (0.07 * 0.07 + 0.02 * 0.02);
  EXPECT_NEAR(generalised_shear_stress(p, S), std::sqrt(tau2), 1e-15);
  EXPECT_NEAR(mean_pressure(S), -pm, 1e-15);
}

TEST(CosseratPlasticity, ElasticInsideTheCone) {
  const auto p = softening_law();
  PlasticState old;
  GeneralisedVector E{};
  E[xx] = E[yy] = -0.01;
  E[yx] = 1e-4;
  const auto r = return_mapping(elastic, p, E, old);
  EXPECT_FALSE(r.plastic);
  const auto S = elastic.stress(E);
  for (unsigned int i = 0; i < n_generalised; ++i) EXPECT_DOUBLE_EQ(r.stress[i], S[i]);
}

TEST(CosseratPlasticity, ReturnedStateIsOnTheYieldSurfaceAndConsistent) {
  std::mt19937 rng(42);
  const auto p = softening_law();
  unsigned int plastic = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto s = random_state(rng);
    const auto r = return_mapping(elastic, p, s.strain, s.old);
    if (!r.plastic || r.apex) continue;
    ++plastic;
    // F = 0 at the new state (Eq. (P1)) ...
    EXPECT_NEAR(yield(p, r.stress, r.state.equivalent_plastic_strain), 0.0, 1e-12);
    // ... S = D (E - E^p_new): the stored plastic strain matches the stress (Eq. (P5)).
    GeneralisedVector Ee;
    for (unsigned int i = 0; i < n_generalised; ++i) Ee[i] = s.strain[i] - r.state.plastic_strain[i];
    const auto S = elastic.stress(Ee);
    for (unsigned int i = 0; i < n_generalised; ++i) EXPECT_NEAR(r.stress[i], S[i], 1e-12);
    // plastic volumetric strain = beta * Delta gp (dilatancy, Eq. (P4)).
    double dev = 0.0;
    for (unsigned int i = 0; i < 3; ++i) dev += r.state.plastic_strain[i] - s.old.plastic_strain[i];
    EXPECT_NEAR(dev, p.dilatancy_coefficient * r.plastic_multiplier, 1e-14);
    EXPECT_GT(r.plastic_multiplier, 0.0);
  }
  EXPECT_GT(plastic, 50u) << "too few random states were plastic: the test would not test";
}

// Central differences of the return map against the consistent tangent.
void check_tangent_against_finite_differences(const DruckerPragerCosserat& p, unsigned int seed) {
  std::mt19937 rng(seed);
  unsigned int checked = 0, with_skew_and_couple = 0;
  for (int trial = 0; trial < 200 && checked < 50; ++trial) {
    const auto s = random_state(rng);
    const auto r = return_mapping(elastic, p, s.strain, s.old);
    if (!r.plastic || r.apex) continue;
    // The random plastic states carry skew-symmetric and couple stresses,
    // so the skew and couple blocks of the tangent are checked too.
    const auto skew = multiply(projector_skew(), r.stress);
    const auto couple = multiply(projector_couple(), r.stress);
    const auto dev = multiply(projector_deviatoric(), r.stress);
    if (dot(skew, skew) > 1e-4 * dot(dev, dev) && dot(couple, couple) > 1e-4 * dot(dev, dev))
      ++with_skew_and_couple;  // both above 1 % of the symmetric deviator
    ++checked;
    EXPECT_LT(test_support::tangent_error(elastic, p, s.strain, s.old), 1e-6) << "trial " << trial;
  }
  EXPECT_GE(checked, 30u);
  EXPECT_GE(with_skew_and_couple, 25u);
}

TEST(CosseratPlasticity, ConsistentTangentEqualsFiniteDifferencesSoftening) {
  check_tangent_against_finite_differences(softening_law(), 7);
}

TEST(CosseratPlasticity, ConsistentTangentEqualsFiniteDifferencesAssociatedIsSymmetric) {
  // Associated flow (beta = mu at all gp: no friction hardening), cohesion
  // hardening only: the algorithmic tangent of a closest-point projection is symmetric.
  auto p = softening_law();
  p.friction_hardening = 0.0;
  p.cohesion_hardening = 0.02;
  p.dilatancy_coefficient = p.friction_coefficient;
  check_tangent_against_finite_differences(p, 11);
  std::mt19937 rng(3);
  ReturnMappingResult r;
  for (int trial = 0; trial < 100 && !r.plastic; ++trial) {
    const auto s = random_state(rng);
    r = return_mapping(elastic, p, s.strain, s.old);
  }
  ASSERT_TRUE(r.plastic);
  for (unsigned int i = 0; i < n_generalised; ++i)
    for (unsigned int j = 0; j < n_generalised; ++j) EXPECT_NEAR(r.tangent[i][j], r.tangent[j][i], 1e-10);
}

TEST(CosseratPlasticity, ConsistentTangentEqualsFiniteDifferencesDefaultWeights) {
  auto p = softening_law();
  const DruckerPragerCosserat defaults;
  p.a1 = defaults.a1;
  p.a2 = defaults.a2;
  p.a3 = defaults.a3;
  check_tangent_against_finite_differences(p, 5);
}

TEST(CosseratPlasticity, PerfectlyPlasticSimpleShearReachesMuP) {
  // Classical limit: no rotation gradient, symmetric shear, beta = 0, h = 0:
  // tau = mu p + c with tau = |sigma_xy| (a1 + a2 = 1/2), p unchanged.
  DruckerPragerCosserat p;
  p.friction_coefficient = 0.4;
  PlasticState old;
  old.plastic_strain[zz] = 0.01;  // elastic eps_zz = -0.01: isotropic compression, no normal deviator
  GeneralisedVector E{};
  E[xx] = E[yy] = -0.01;
  E[xy] = E[yx] = 0.05;
  const auto r = return_mapping(elastic, p, E, old);
  ASSERT_TRUE(r.plastic);
  GeneralisedVector Ee = E;
  Ee[zz] -= 0.01;
  const double pressure = mean_pressure(elastic.stress(Ee));
  EXPECT_NEAR(r.stress[xy], 0.4 * pressure, 1e-13);
  EXPECT_NEAR(r.stress[yx], 0.4 * pressure, 1e-13);
  EXPECT_NEAR(mean_pressure(r.stress), pressure, 1e-15);
}

TEST(CosseratPlasticity, EquivalentPlasticStrainIsWorkConjugateToTheInvariant) {
  // gamma_p is the plastic multiplier. Written with the plastic strain, it is
  // the norm with the inverse weights of tau (de Borst's hypothesis of a
  // generalised plastic strain that includes l * plastic curvature):
  //   dgp^2 = |P_dev dE^p|^2 / (a1+a2) + |P_skew dE^p|^2 / (a1-a2) + |P_couple dE^p|^2 / a3,
  // and the plastic work is S . dE^p = (tau - beta p) dgp.
  std::mt19937 rng(17);
  const auto p = softening_law();
  const double pi[3] = {p.a1 + p.a2, p.a1 - p.a2, p.a3};
  const GeneralisedMatrix proj[3] = {projector_deviatoric(), projector_skew(), projector_couple()};
  unsigned int checked = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const auto s = random_state(rng);
    const auto r = return_mapping(elastic, p, s.strain, s.old);
    if (!r.plastic || r.apex) continue;
    ++checked;
    GeneralisedVector dEp;
    for (unsigned int i = 0; i < n_generalised; ++i) dEp[i] = r.state.plastic_strain[i] - s.old.plastic_strain[i];
    double norm2 = 0.0;
    for (unsigned int k = 0; k < 3; ++k) {
      const auto q = multiply(proj[k], dEp);
      norm2 += dot(q, q) / pi[k];
    }
    const double dgp = r.state.equivalent_plastic_strain - s.old.equivalent_plastic_strain;
    EXPECT_NEAR(std::sqrt(norm2), dgp, 1e-12 * (1.0 + dgp));
    const double work = dot(r.stress, dEp);
    const double tau = generalised_shear_stress(p, r.stress);
    EXPECT_NEAR(work, (tau - p.dilatancy_coefficient * mean_pressure(r.stress)) * dgp, 1e-12 * (1.0 + std::abs(work)));
  }
  EXPECT_GT(checked, 50u);
}

namespace {
// Tangent after a tiny plastic increment of eps_yx from a state on the yield
// surface at gp = 0 with pressure 1 (no normal deviator) and the given
// symmetric / skew-symmetric shear stresses: the algorithmic tangent of a
// vanishing step equals the continuum elastoplastic tangent.
GeneralisedMatrix tangent_at_onset(const DruckerPragerCosserat& p, double sigma_sym, double sigma_skew) {
  const double K = elastic.bulk_modulus(), G = elastic.shear_modulus, Gc = elastic.coupling_modulus;
  const double e_sym = sigma_sym / (2.0 * G), e_skew = sigma_skew / (2.0 * Gc);
  GeneralisedVector E{};
  PlasticState old;
  E[xx] = E[yy] = -1.0 / (3.0 * K);
  old.plastic_strain[zz] = 1.0 / (3.0 * K);  // elastic eps_zz = -1/(3K): isotropic pressure 1
  E[xy] = e_sym - e_skew;
  E[yx] = e_sym + e_skew + 1e-10;
  const auto r = return_mapping(elastic, p, E, old);
  EXPECT_TRUE(r.plastic);
  EXPECT_NEAR(mean_pressure(r.stress), 1.0, 1e-8);
  return r.tangent;
}
}  // namespace

TEST(CosseratPlasticity, SlipModeStiffnessWithElasticSkewStressIsRegularisedByGc) {
  // a1 = a2, a3 = 0, beta = 0, pure symmetric shear at yield: the flow is
  // symmetric and (Eq. (P10)) C_yxyx = G_c + G H / (G + H), H = h_mu p < 0:
  // positive as long as -H < G G_c / (G + G_c). Here 0.4 - 0.2/0.8 = 0.15.
  DruckerPragerCosserat p;
  p.friction_coefficient = 0.5;
  p.friction_hardening = -0.2;
  p.a1 = p.a2 = 0.25;
  p.a3 = 0.0;
  const double G = elastic.shear_modulus, Gc = elastic.coupling_modulus, H = p.friction_hardening * 1.0;
  const auto C = tangent_at_onset(p, 0.5 * 1.0, 0.0);
  EXPECT_NEAR(slip_mode_stiffness(C), Gc + G * H / (G + H), 1e-7);
  EXPECT_GT(slip_mode_stiffness(C), 0.0);
}

TEST(CosseratPlasticity, SlipModeStiffnessVanishesWhenTheFlowIsPureSlip) {
  // Skew-symmetric stress in the invariant (default weights a1 - a2 = 1/4):
  // with sigma_skew = (a1+a2)/(a1-a2) sigma_sym the flow direction has no
  // eps_xy part (pure layer-parallel slip, omega does not follow), and
  // C_yxyx = (G+G_c) H / ((G+G_c) n_yx^2 + H), n_yx^2 = 1/3: negative for any
  // softening H < 0, whatever G_c. This is how the band collapses (docs).
  DruckerPragerCosserat p;
  p.friction_coefficient = 0.5;
  p.friction_hardening = -0.2;
  const double ratio = (p.a1 + p.a2) / (p.a1 - p.a2);  // 2
  // tau^2 = (a1+a2) 2 s^2 + (a1-a2) 2 (ratio s)^2 = 3 s^2 = (mu p)^2
  const double s = 0.5 / std::sqrt(3.0);
  const double G = elastic.shear_modulus, Gc = elastic.coupling_modulus, H = p.friction_hardening * 1.0;
  const auto C = tangent_at_onset(p, s, ratio * s);
  const double expected = (G + Gc) * H / ((G + Gc) / 3.0 + H);
  EXPECT_NEAR(slip_mode_stiffness(C), expected, 1e-6);
  EXPECT_LT(slip_mode_stiffness(C), 0.0);
  // Perfect plasticity: exactly at the edge of loss of ellipticity.
  p.friction_hardening = 0.0;
  EXPECT_NEAR(slip_mode_stiffness(tangent_at_onset(p, s, ratio * s)), 0.0, 1e-6);
}
