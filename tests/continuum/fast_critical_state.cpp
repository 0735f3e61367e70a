// The critical-state dilatancy (continuum/cosserat_plasticity.hpp, docs/continuum.md
// section 4b): the return map keeps the void ratio, the dilatancy and the strength
// consistent with each other, its tangent is the derivative of its stress, and a layer
// sheared from a loose and from a dense state reaches the same critical void ratio and
// the same stress, along the closed-form path of the state parameter.
#include "continuum/cosserat_column.hpp"
#include "continuum/cosserat_plasticity.hpp"
#include "io/input_error.hpp"
#include "tangent_check.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

using namespace gouge::continuum;

namespace {
const CosseratElasticity elastic{1.0, 0.3, 0.4, 0.5};

DruckerPragerCosserat critical_state_law(double strength_rate) {
  DruckerPragerCosserat p;
  p.friction_coefficient = 0.4;
  p.dilatancy_coefficient = 0.0;
  p.a1 = 0.6;  // every projector of the return map active
  p.a2 = -0.1;
  p.a3 = 0.5;
  p.critical_state.enabled = true;
  p.critical_state.critical_void_ratio = 0.25;
  p.critical_state.initial_void_ratio = 0.25;
  p.critical_state.dilatancy_rate = 4.0;
  p.critical_state.strength_rate = strength_rate;
  return p;
}

struct Point {
  GeneralisedVector strain;
  PlasticState old;
};

// A compressed, sheared strain from a state of void ratio e_c + psi.
Point random_point(std::mt19937& rng, double psi) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Point s;
  for (unsigned int i = 0; i < n_generalised; ++i) s.strain[i] = 0.02 * u(rng);
  s.strain[zz] = 0.0;
  s.strain[xx] -= 0.02;
  s.strain[yy] -= 0.02;
  for (unsigned int i = 0; i < n_generalised; ++i) s.old.plastic_strain[i] = 0.002 * u(rng);
  s.old.equivalent_plastic_strain = 0.05 * std::abs(u(rng));
  s.old.void_ratio = 0.25 + psi * (0.5 + 0.5 * std::abs(u(rng)));
  return s;
}

double trace3(const GeneralisedVector& v) { return v[xx] + v[yy] + v[zz]; }
}  // namespace

TEST(CriticalState, ReturnMapKeepsVoidRatioDilatancyAndStrengthConsistent) {
  const DruckerPragerCosserat p = critical_state_law(3.0);
  const auto& cs = p.critical_state;
  std::mt19937 rng(3);
  unsigned int loose = 0, dense = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const double psi = trial % 2 ? 0.08 : -0.08;
    const Point s = random_point(rng, psi);
    const ReturnMappingResult r = return_mapping(elastic, p, s.strain, s.old);
    if (!r.plastic || r.apex) continue;
    (psi > 0 ? loose : dense) += 1;
    const double dv = trace3(r.state.plastic_strain) - trace3(s.old.plastic_strain);
    const double e = r.state.void_ratio, psi_new = e - cs.critical_void_ratio;
    // de = (1 + e_old) tr(dE^p), with tr(dE^p) = beta dgp and beta = -k_d psi_s at the new state.
    EXPECT_NEAR(e - s.old.void_ratio, (1 + s.old.void_ratio) * dv, 1e-15);
    EXPECT_NEAR(dv, -cs.dilatancy_rate * psi_new * r.plastic_multiplier, 1e-14);
    // A loose point compacts, a dense one dilates, and neither overshoots e_c.
    EXPECT_LT(std::abs(psi_new), std::abs(s.old.void_ratio - cs.critical_void_ratio));
    EXPECT_GT(psi_new * psi, 0.0);
    // On the yield surface of the new state: tau = mu0 (1 - k_mu psi_s) p.
    const double mu = p.friction_coefficient * (1 - cs.strength_rate * psi_new);
    EXPECT_NEAR(generalised_shear_stress(p, r.stress), mu * mean_pressure(r.stress), 1e-13);
  }
  EXPECT_GT(loose, 50u);
  EXPECT_GT(dense, 50u);
}

// Central differences of the return map against its consistent tangent.
TEST(CriticalState, ConsistentTangentEqualsFiniteDifferences) {
  for (const double strength_rate : {0.0, 3.0}) {
    const DruckerPragerCosserat p = critical_state_law(strength_rate);
    std::mt19937 rng(11);
    unsigned int checked = 0;
    for (int trial = 0; trial < 200 && checked < 40; ++trial) {
      const Point s = random_point(rng, trial % 2 ? 0.08 : -0.08);
      const ReturnMappingResult r = return_mapping(elastic, p, s.strain, s.old);
      if (!r.plastic || r.apex) continue;
      ++checked;
      EXPECT_LT(test_support::tangent_error(elastic, p, s.strain, s.old), 1e-6)
          << "k_mu " << strength_rate << ", trial " << trial;
    }
    EXPECT_GE(checked, 30u);
  }
}

TEST(CriticalState, BadParametersAreRefusedByName) {
  const auto refused = [](DruckerPragerCosserat p, const std::string& name) {
    try {
      validate(p);
    } catch (const gouge::io::InputError& e) {
      EXPECT_EQ(e.name(), name);
      return;
    }
    ADD_FAILURE() << name << " was accepted";
  };
  DruckerPragerCosserat p = critical_state_law(0.0);
  EXPECT_NO_THROW(validate(p));
  auto q = p;
  q.critical_state.critical_void_ratio = 0;
  refused(q, "Critical void ratio");
  q = p;
  q.critical_state.initial_void_ratio = std::nan("");
  refused(q, "Initial void ratio");
  q = p;
  q.critical_state.dilatancy_rate = -1;
  refused(q, "State dilatancy");
  q = p;
  q.critical_state.initial_void_ratio = 0.75;  // k_d |e0 - e_c| = 2: no sine
  refused(q, "State dilatancy");
  q = p;
  q.critical_state.initial_void_ratio = 0.15;
  q.critical_state.strength_rate = 20;  // mu0 (1 + 20 * 0.1) = 1.2
  refused(q, "State strength");
  q = p;
  q.dilatancy_coefficient = 0.1;
  refused(q, "Dilatancy angle");
}

namespace {
// One point in drained simple shear at constant mean stress: the shear strain
// eps_xy = eps_yx = gamma / 2 is prescribed, the three normal stresses are held at -p0
// by Newton on the normal strains with the consistent tangent. No rotation, no couple.
struct PointPath {
  std::vector<double> gamma, e, gp, tau;
};

constexpr double e_c = 0.25, k_d = 2.0, p0 = 1e-3;

DruckerPragerCosserat sand(double initial_void_ratio, double strength_rate) {
  DruckerPragerCosserat p;
  p.friction_coefficient = std::sin(20 * M_PI / 180);
  p.critical_state.enabled = true;
  p.critical_state.critical_void_ratio = e_c;
  p.critical_state.initial_void_ratio = initial_void_ratio;
  p.critical_state.dilatancy_rate = k_d;
  p.critical_state.strength_rate = strength_rate;
  return p;
}

PointPath shear_point(const DruckerPragerCosserat& law, double strain, unsigned int steps) {
  const CosseratElasticity el{0.05, 0.25, 0.05, 1.0};
  PlasticState state = initial_state(law);
  GeneralisedVector E{};
  const double isotropic = -p0 / (3 * el.bulk_modulus());  // elastic strain of the start under p0
  E[xx] = E[yy] = E[zz] = isotropic;
  PointPath out;
  for (unsigned int k = 1; k <= steps; ++k) {
    E[xy] = E[yx] = 0.5 * strain * k / steps;
    ReturnMappingResult r;
    for (int it = 0; it < 50; ++it) {
      r = return_mapping(el, law, E, state);
      double res[3], J[3][3];
      const unsigned int n[3] = {xx, yy, zz};
      for (int i = 0; i < 3; ++i) {
        res[i] = r.stress[n[i]] + p0;
        for (int j = 0; j < 3; ++j) J[i][j] = r.tangent[n[i]][n[j]];
      }
      if (std::max({std::abs(res[0]), std::abs(res[1]), std::abs(res[2])}) < 1e-14) break;
      // Cramer's rule on the 3x3 normal block.
      const auto det = [](const double(&m)[3][3]) {
        return m[0][0] * (m[1][1] * m[2][2] - m[1][2] * m[2][1]) - m[0][1] * (m[1][0] * m[2][2] - m[1][2] * m[2][0]) +
               m[0][2] * (m[1][0] * m[2][1] - m[1][1] * m[2][0]);
      };
      const double d = det(J);
      for (int c = 0; c < 3; ++c) {
        double m[3][3];
        for (int i = 0; i < 3; ++i)
          for (int j = 0; j < 3; ++j) m[i][j] = j == c ? res[i] : J[i][j];
        E[n[c]] -= det(m) / d;
      }
    }
    state = r.state;
    out.gamma.push_back(strain * k / steps);
    out.e.push_back(state.void_ratio);
    out.gp.push_back(state.equivalent_plastic_strain);
    out.tau.push_back(r.stress[xy]);
  }
  return out;
}

// e from the closed form (e - e_c)/(1 + e) = (e0 - e_c)/(1 + e0) exp(-k_d (1 + e_c) gp) of
// de/dgp = -k_d (1 + e) (e - e_c).
double exact_void_ratio(double e0, double gp) {
  const double r = (e0 - e_c) / (1 + e0) * std::exp(-k_d * (1 + e_c) * gp);
  return (e_c + r) / (1 - r);
}

// The largest |ln(psi / psi_exact)| along the path.
double path_error(const PointPath& s, double e0) {
  double worst = 0;
  for (std::size_t k = 0; k < s.e.size(); ++k)
    worst = std::max(worst, std::abs(std::log((s.e[k] - e_c) / (exact_void_ratio(e0, s.gp[k]) - e_c))));
  return worst;
}
}  // namespace

TEST(CriticalState, LooseAndDenseReachTheSameVoidRatioAndStress) {
  const double mu0 = std::sin(20 * M_PI / 180);
  const PointPath loose = shear_point(sand(0.30, 2.0), 3.0, 300), dense = shear_point(sand(0.20, 2.0), 3.0, 300);
  // Each from its own side, the loose one compacting, the dense one dilating ...
  for (std::size_t k = 0; k < loose.e.size(); ++k) {
    ASSERT_GT(loose.e[k], e_c) << k;
    ASSERT_LT(dense.e[k], e_c) << k;
  }
  // ... the dense one through a peak of mu0 (1 + k_mu |e0 - e_c|) p0 at most.
  const double peak = *std::max_element(dense.tau.begin(), dense.tau.end());
  std::printf(
      "strain 3: e loose %.6f, dense %.6f (e_c %.2f); tau/p0 loose %.6f, dense %.6f, dense peak %.4f, "
      "mu0 %.6f\n",
      loose.e.back(), dense.e.back(), e_c, loose.tau.back() / p0, dense.tau.back() / p0, peak / p0, mu0);
  EXPECT_GT(peak, 1.05 * mu0 * p0);
  EXPECT_LE(peak, mu0 * (1 + 2.0 * 0.05) * p0 * (1 + 1e-12));
  // ... to e_c and the critical stress tau = mu0 p0 (a1 + a2 = 1/2: tau is the shear stress).
  EXPECT_NEAR(loose.e.back(), e_c, 1e-3 * 0.05);
  EXPECT_NEAR(dense.e.back(), e_c, 1e-3 * 0.05);
  EXPECT_NEAR(loose.tau.back(), mu0 * p0, 1e-3 * mu0 * p0);
  EXPECT_NEAR(dense.tau.back(), mu0 * p0, 1e-3 * mu0 * p0);
}

// Backward Euler in e is first order: the path's error falls as the step.
TEST(CriticalState, VoidRatioFollowsTheClosedFormPathToFirstOrder) {
  const double coarse = path_error(shear_point(sand(0.30, 0.0), 1.0, 50), 0.30);
  const double fine = path_error(shear_point(sand(0.30, 0.0), 1.0, 200), 0.30);
  const double dense = path_error(shear_point(sand(0.20, 2.0), 1.0, 200), 0.20);
  std::printf("|ln(psi / psi_exact)| to strain 1: 50 steps %.2e, 200 steps %.2e (dense, k_mu 2: %.2e)\n", coarse, fine,
              dense);
  EXPECT_LT(fine, 0.35 * coarse);  // first order: 0.25
  EXPECT_GT(fine, 0.15 * coarse);
  EXPECT_LT(fine, 0.02);
  EXPECT_LT(dense, 0.02);
}

// In the column the lateral strains are held (eps_xx = eps_zz = 0): plastic compaction
// unloads sigma_xx and sigma_zz elastically, p falls, tau = mu p with it, and a loose
// layer softens in every point at once: the zero-stiffness mode, which the column
// reports instead of following. A dense layer dilates and p rises, and the column
// follows it: the plates' fixed rotation leaves a boundary layer of less plastic flow,
// but every level lies on the closed-form path of its own gp, and the middle reaches e_c.
TEST(CriticalState, TheColumnFollowsADenseLayerAndRefusesTheLooseOnesSoftening) {
  const auto column_of = [](double e0, double strength_rate) {
    ColumnSettings c;
    c.height = 20;
    c.cells = 8;
    c.normal_pressure = p0;
    return CosseratColumn(ConstitutiveLaw({0.05, 0.25, 0.05, 1.0}, sand(e0, strength_rate)), c);
  };
  for (const double strength_rate : {0.0, 2.0}) {
    CosseratColumn dense = column_of(0.20, strength_rate);
    unsigned int its = 0;
    ASSERT_TRUE(dense.solve_step(0.0, Response::elastic, its));
    for (unsigned int k = 1; k <= 300; ++k)
      ASSERT_TRUE(dense.solve_step(3.0 * 20 * k / 300, Response::elastoplastic, its)) << k;
    const Profiles f = dense.profiles();
    const PointPath levels{{}, f[Profile::void_ratio], f[Profile::plastic_strain], {}};
    const auto [least, most] = std::minmax_element(levels.e.begin(), levels.e.end());
    std::printf("dense column, k_mu %g, strain 3: e in [%.6f, %.6f], |ln(psi / psi_exact)| <= %.2e\n", strength_rate,
                *least, *most, path_error(levels, 0.20));
    // Backward Euler's error in ln psi: (k dgp)^2 / 2 a step, k = k_d (1 + e_c): at the most
    // plastic level, k^2 gp dgp / 2 with dgp = gp / 300.
    const double gp = *std::max_element(levels.gp.begin(), levels.gp.end()), k = k_d * (1 + e_c);
    EXPECT_LT(path_error(levels, 0.20), 1.3 * k * k * gp * (gp / 300) / 2);
    EXPECT_NEAR(*most, e_c, 1e-3 * 0.05);
  }
  CosseratColumn loose = column_of(0.30, 2.0);
  unsigned int its = 0;
  ASSERT_TRUE(loose.solve_step(0.0, Response::elastic, its));
  EXPECT_FALSE(loose.solve_step(3.0 * 20 / 300, Response::elastoplastic, its));
  EXPECT_EQ(loose.last_failure(), StepFailure::singular_tangent);
}
