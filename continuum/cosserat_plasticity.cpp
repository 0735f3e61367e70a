#include "continuum/cosserat_plasticity.hpp"

#include "io/input_error.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace gouge::continuum {
namespace {
// Named by the parameter-file entry; the caller adds the section.
[[noreturn]] void out_of_range(const std::string& name, double value, const std::string& range,
                               const std::string& as = "") {
  std::ostringstream os;
  os << value << as;
  throw io::InputError("parameter", name, os.str(), "outside the allowed range " + range);
}

// Linear hardening/softening with a floor for softening (Eq. (P3)).
struct Hardening {
  double value, slope;
};

Hardening linear_with_floor(double initial, double modulus, double floor, double gp) {
  const double v = initial + modulus * gp;
  if (modulus < 0.0 && v < floor) return {floor, 0.0};
  return {v, modulus};
}

const GeneralisedVector unit_normal_vector = {{1.0, 1.0, 1.0, 0.0, 0.0, 0.0, 0.0}};

// The dilatancy over a step of plastic multiplier dl from the state `old`: beta, and the
// derivative g' = dg/d(dl) of the plastic volume change g = beta dl (header: backward
// Euler in e). The constant law: beta and beta.
struct Dilatancy {
  double beta, dg;
  double void_ratio;  // e at the end of the step
};

Dilatancy dilatancy(const DruckerPragerCosserat& pl, const PlasticState& old, double dl) {
  const CriticalStateDilatancy& cs = pl.critical_state;
  const double swell = 1.0 + old.void_ratio;
  if (!cs.enabled) {
    const double b = pl.dilatancy_coefficient;
    return {b, b, old.void_ratio + swell * b * dl};
  }
  const double b0 = -cs.dilatancy_rate * (old.void_ratio - cs.critical_void_ratio);
  const double d = 1.0 + cs.dilatancy_rate * swell * dl;
  const double beta = b0 / d;
  const double e = old.void_ratio + swell * beta * dl;
  return {beta, b0 / (d * d), e};
}

// mu(gp) (1 - k_mu psi_s) over the step, and its derivative in dl.
Hardening state_friction(const DruckerPragerCosserat& pl, const Hardening& mu, const Dilatancy& dil,
                         const PlasticState& old) {
  const CriticalStateDilatancy& cs = pl.critical_state;
  if (!cs.enabled || cs.strength_rate == 0.0) return mu;
  const double factor = 1.0 - cs.strength_rate * (dil.void_ratio - cs.critical_void_ratio);
  const double dfactor = -cs.strength_rate * (1.0 + old.void_ratio) * dil.dg;
  return {mu.value * factor, mu.slope * factor + mu.value * dfactor};
}
}  // namespace

PlasticState initial_state(const DruckerPragerCosserat& plasticity) {
  PlasticState s;
  s.void_ratio = plasticity.critical_state.initial_void_ratio;
  return s;
}

void validate(const DruckerPragerCosserat& p) {
  if (!(p.friction_coefficient >= 0.0 && p.friction_coefficient < 1.0))
    out_of_range("Friction angle", p.friction_coefficient, "[0, 1)", " (as sin phi)");
  if (!(p.dilatancy_coefficient >= 0.0 && p.dilatancy_coefficient <= p.friction_coefficient + 1e-15))
    out_of_range("Dilatancy angle", p.dilatancy_coefficient, "[0, sin(friction angle)]", " (as sin psi)");
  if (!(p.cohesion >= 0.0)) out_of_range("Cohesion", p.cohesion, "[0, inf)");
  if (!(p.a1 + p.a2 > 0.0)) out_of_range("Invariant weight a1 + a2", p.a1 + p.a2, "(0, inf)");
  if (!(p.a1 - p.a2 >= 0.0)) out_of_range("Invariant weight a1 - a2", p.a1 - p.a2, "[0, inf)");
  if (!(p.a3 >= 0.0)) out_of_range("Invariant weight a3", p.a3, "[0, inf)");
  if (!(p.residual_friction_coefficient >= 0.0 && p.residual_friction_coefficient <= p.friction_coefficient))
    out_of_range("Residual friction angle", p.residual_friction_coefficient, "[0, sin(friction angle)]", " (as sin)");
  if (!(p.residual_cohesion >= 0.0 && p.residual_cohesion <= p.cohesion))
    out_of_range("Residual cohesion", p.residual_cohesion, "[0, cohesion]");
  const CriticalStateDilatancy& cs = p.critical_state;
  if (!cs.enabled) return;
  if (!(cs.critical_void_ratio > 0.0 && cs.critical_void_ratio <= 10.0))
    out_of_range("Critical void ratio", cs.critical_void_ratio, "(0, 10]");
  if (!(cs.initial_void_ratio > 0.0 && cs.initial_void_ratio <= 10.0))
    out_of_range("Initial void ratio", cs.initial_void_ratio, "(0, 10]");
  if (!(cs.dilatancy_rate >= 0.0 && cs.dilatancy_rate <= 1e6))
    out_of_range("State dilatancy", cs.dilatancy_rate, "[0, 1e6]");
  if (!(cs.strength_rate >= 0.0 && cs.strength_rate <= 1e6))
    out_of_range("State strength", cs.strength_rate, "[0, 1e6]");
  // The constant dilatancy has no meaning beside the state's.
  if (p.dilatancy_coefficient != 0.0)
    out_of_range("Dilatancy angle", p.dilatancy_coefficient, "0 with the critical-state dilatancy",
                 " (as sin psi; the dilatancy is then -k_d (e - e_c))");
  // Both stay sines at the start (e only moves toward e_c): |beta| <= 1, mu < 1.
  const double psi0 = cs.initial_void_ratio - cs.critical_void_ratio;
  if (!(cs.dilatancy_rate * std::abs(psi0) <= 1.0))
    out_of_range("State dilatancy", cs.dilatancy_rate,
                 "[0, 1 / |e0 - e_c|] = [0, " + std::to_string(1.0 / std::abs(psi0)) + "]",
                 " (k_d |e0 - e_c| is the initial sin psi)");
  const double factor = 1.0 - cs.strength_rate * psi0;
  if (!(factor > 0.0 && p.friction_coefficient * factor < 1.0))
    out_of_range("State strength", cs.strength_rate, "values with 0 < sin(phi) (1 - k_mu (e0 - e_c)) < 1",
                 " (sin(phi) (1 - k_mu (e0 - e_c)) = " + std::to_string(p.friction_coefficient * factor) + ")");
}

double mean_pressure(const GeneralisedVector& s) { return -(s[xx] + s[yy] + s[zz]) / 3.0; }

double generalised_shear_stress(const DruckerPragerCosserat& pl, const GeneralisedVector& stress) {
  // Built once: the return map runs at every quadrature point of every Newton iteration.
  static const GeneralisedMatrix proj[3] = {projector_deviatoric(), projector_skew(), projector_couple()};
  const double weight[3] = {pl.a1 + pl.a2, pl.a1 - pl.a2, pl.a3};
  double t2 = 0.0;
  for (unsigned int k = 0; k < 3; ++k) {
    const auto q = multiply(proj[k], stress);
    t2 += weight[k] * dot(q, q);
  }
  return std::sqrt(t2);
}

double slip_mode_stiffness(const GeneralisedMatrix& tangent) { return tangent[yx][yx]; }

ReturnMappingResult elastic_response(const CosseratElasticity& el, const GeneralisedVector& strain,
                                     const PlasticState& old) {
  ReturnMappingResult res;
  GeneralisedVector elastic_strain;
  for (unsigned int i = 0; i < n_generalised; ++i) elastic_strain[i] = strain[i] - old.plastic_strain[i];
  res.tangent = el.stiffness();
  res.stress = multiply(res.tangent, elastic_strain);
  res.state = old;
  return res;
}

ReturnMappingResult return_mapping(const CosseratElasticity& el, const DruckerPragerCosserat& pl,
                                   const GeneralisedVector& strain, const PlasticState& old,
                                   const double strength_factor) {
  ReturnMappingResult res = elastic_response(el, strain, old);
  const auto& D = res.tangent;
  const auto trial = res.stress;

  const double K = el.bulk_modulus();
  const double mu0 = strength_factor * pl.friction_coefficient,
               mur = strength_factor * pl.residual_friction_coefficient;
  const double c0 = strength_factor * pl.cohesion, cr = strength_factor * pl.residual_cohesion;

  // The trial stress split on the three projectors; on each, the elastic
  // modulus g2_k and the invariant weight pi_k are scalars, so the backward
  // Euler update is s_k = q_k / (1 + g2_k pi_k r) with r = Delta gp / tau
  // (docs/continuum.md, Eq. (P6)). This is exact also for G_c != G, where the
  // return is not radial.
  // Built once: the return map runs at every quadrature point of every Newton iteration.
  static const GeneralisedMatrix proj[3] = {projector_deviatoric(), projector_skew(), projector_couple()};
  const double pi[3] = {pl.a1 + pl.a2, pl.a1 - pl.a2, pl.a3};
  const double g2[3] = {2.0 * el.shear_modulus, 2.0 * el.coupling_modulus, 2.0 * el.shear_modulus};
  GeneralisedVector q[3];
  double n2[3];
  for (unsigned int k = 0; k < 3; ++k) {
    q[k] = multiply(proj[k], trial);
    n2[k] = dot(q[k], q[k]);
  }
  const double p_trial = mean_pressure(trial);
  const double gp_old = old.equivalent_plastic_strain;

  struct Eval {
    double f, df, tau, dtau, dl, ddl, p, dp;
    Hardening mu, c;
    Dilatancy dil;
  };
  auto evaluate = [&](const double r) {
    Eval e{};
    double t2 = 0.0, dt2 = 0.0;
    for (unsigned int k = 0; k < 3; ++k) {
      const double d = 1.0 + g2[k] * pi[k] * r;
      t2 += pi[k] * n2[k] / (d * d);
      dt2 += -2.0 * g2[k] * pi[k] * pi[k] * n2[k] / (d * d * d);
    }
    e.tau = std::sqrt(t2);
    e.dtau = (e.tau > 0.0) ? 0.5 * dt2 / e.tau : 0.0;
    e.dl = r * e.tau;
    e.ddl = e.tau + r * e.dtau;
    e.dil = dilatancy(pl, old, e.dl);
    e.p = p_trial + K * e.dil.beta * e.dl;  // K beta dl, rounded as the constant law always was
    e.dp = K * e.dil.dg * e.ddl;
    e.mu = state_friction(pl, linear_with_floor(mu0, pl.friction_hardening, mur, gp_old + e.dl), e.dil, old);
    e.c = linear_with_floor(c0, pl.cohesion_hardening, cr, gp_old + e.dl);
    e.f = e.tau - e.mu.value * e.p - e.c.value;
    e.df = e.dtau - e.mu.slope * e.ddl * e.p - e.mu.value * e.dp - e.c.slope * e.ddl;
    return e;
  };

  const Eval e0 = evaluate(0.0);
  res.yield_function = e0.f;
  if (e0.f <= 0.0) return res;  // elastic step

  const double scale = e0.tau + std::abs(e0.mu.value * e0.p) + std::abs(e0.c.value);
  // Bracket the root: f(0) > 0, find r_hi with f(r_hi) < 0.
  double r_lo = 0.0, r_hi = 1.0 / (g2[0] * pi[0]);
  bool bracketed = false;
  for (int i = 0; i < 200; ++i, r_hi *= 2.0)
    if (evaluate(r_hi).f < 0.0) {
      bracketed = true;
      break;
    } else
      r_lo = r_hi;

  if (!bracketed) {
    // Apex of the cone (tension or extreme dilatancy): deviator to zero,
    // pressure on the apex. The tangent is set to the volumetric part only;
    // a state that ends here is flagged (it does not occur in the shear
    // layer under compression, and the tests exclude it).
    res.apex = true;
    res.plastic = true;
    const auto mu =
        state_friction(pl, linear_with_floor(mu0, pl.friction_hardening, mur, gp_old), dilatancy(pl, old, 0.0), old);
    const auto c = linear_with_floor(c0, pl.cohesion_hardening, cr, gp_old);
    const double p_apex = (mu.value > 0.0) ? -c.value / mu.value : p_trial;
    res.stress.fill(0.0);
    for (unsigned int i = 0; i < 3; ++i) res.stress[i] = -p_apex;
    for (auto& row : res.tangent) row.fill(0.0);
    res.state = old;
    res.yield_function = 0.0;
    return res;
  }

  // Safeguarded Newton on the scalar consistency condition f(r) = 0.
  double r = 0.5 * (r_lo + r_hi);
  Eval e = evaluate(r);
  for (int it = 0; it < 100; ++it) {
    if (std::abs(e.f) <= 1e-14 * scale) break;
    if (e.f > 0.0)
      r_lo = r;
    else
      r_hi = r;
    double r_new = (e.df != 0.0) ? r - e.f / e.df : 0.5 * (r_lo + r_hi);
    if (!(r_new > r_lo && r_new < r_hi)) r_new = 0.5 * (r_lo + r_hi);
    if (r_hi - r_lo <= 1e-16 * r_hi) break;
    r = r_new;
    e = evaluate(r);
  }

  // Final stress, plastic flow and state update (Eqs. (P5)-(P7)).
  res.plastic = true;
  res.plastic_multiplier = e.dl;
  res.yield_function = e.f;
  GeneralisedVector s{}, Ps{}, tS{}, dS_dr{};
  double d[3];
  for (unsigned int k = 0; k < 3; ++k) {
    d[k] = 1.0 + g2[k] * pi[k] * r;
    for (unsigned int i = 0; i < n_generalised; ++i) {
      s[i] += q[k][i] / d[k];
      Ps[i] += pi[k] * q[k][i] / d[k];
      tS[i] += pi[k] * q[k][i] / (d[k] * d[k]);  // tau * d tau/dS_trial at fixed r
      dS_dr[i] += -g2[k] * pi[k] * q[k][i] / (d[k] * d[k]);
    }
  }
  for (unsigned int i = 0; i < n_generalised; ++i) {
    res.stress[i] = s[i] - e.p * unit_normal_vector[i];
    tS[i] /= e.tau;
    dS_dr[i] -= e.dp * unit_normal_vector[i];
  }
  res.state.equivalent_plastic_strain = gp_old + e.dl;
  res.state.void_ratio = e.dil.void_ratio;
  for (unsigned int i = 0; i < n_generalised; ++i)
    res.state.plastic_strain[i] =
        old.plastic_strain[i] + e.dl * (Ps[i] / e.tau + e.dil.beta / 3.0 * unit_normal_vector[i]);

  // Consistent tangent by implicit differentiation of f(r(S_trial), S_trial) = 0:
  //   dS/dS_trial = dS/dS_trial|_r + dS/dr (x) dr/dS_trial,  C = (dS/dS_trial) D.
  GeneralisedVector dp_dS{}, f_S{}, dr_dS{};
  for (unsigned int i = 0; i < n_generalised; ++i) {
    dp_dS[i] = -unit_normal_vector[i] / 3.0 + K * e.dil.dg * r * tS[i];
    f_S[i] = tS[i] - (e.mu.slope * e.p + e.c.slope) * r * tS[i] - e.mu.value * dp_dS[i];
    dr_dS[i] = -f_S[i] / e.df;
  }
  GeneralisedMatrix A{};
  for (unsigned int i = 0; i < n_generalised; ++i)
    for (unsigned int j = 0; j < n_generalised; ++j) {
      double a = 0.0;
      for (unsigned int k = 0; k < 3; ++k) a += proj[k][i][j] / d[k];
      A[i][j] = a - unit_normal_vector[i] * dp_dS[j] + dS_dr[i] * dr_dS[j];
    }
  res.tangent = multiply(A, D);
  return res;
}
}  // namespace gouge::continuum
