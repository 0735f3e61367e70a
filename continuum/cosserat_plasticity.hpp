// Cosserat Drucker-Prager elastoplasticity of the Muehlhaus-Vardoulakis /
// de Borst family, integrated with an implicit (backward Euler) return map and
// its consistent (algorithmic) tangent. Pure functions on small arrays: no
// mesh, no I/O; tested alone (tests/continuum/fast_cosserat_plasticity.cpp).
//
// Yield and plastic potential (docs/continuum.md, Eqs. (P1)-(P4)):
//   F = tau - mu(gp) p - c(gp),  Q = tau - beta p,
//   tau^2 = a1 s_ij s_ij + a2 s_ij s_ji + a3 m_i m_i / l^2,   p = -sigma_kk / 3,
// with s the deviator of sigma (zz included), mu = sin(phi), beta = sin(psi),
// gp the accumulated plastic multiplier (generalised plastic shear strain),
//   mu(gp) = mu0 + h_mu gp   (bounded below by mu_res when h_mu < 0),
//   c(gp)  = c0  + h_c  gp   (bounded below by c_res  when h_c  < 0).
// a1 + a2 = 1/2 recovers the classical J2 for symmetric stress without couple
// stress. Written with the projectors of cosserat_elasticity.hpp:
//   tau^2 = (a1+a2)|P_dev S|^2 + (a1-a2)|P_skew S|^2 + a3 |P_couple S|^2.
//
// The critical-state dilatancy (docs/continuum.md, section 4b) makes the void ratio e a
// state variable of each point, with the state parameter psi_s = e - e_c of Been &
// Jefferies (1985):
//   beta = -k_d psi_s,   mu = mu(gp) (1 - k_mu psi_s),   de = (1 + e) beta d(gp),
// so that a loose packing (psi_s > 0) compacts and a dense one (psi_s < 0) dilates and
// is stronger, both toward e_c, where the flow is isochoric at mu(gp). This is the
// linear form of Li & Dafalias' (2000) d = d0 (exp(m psi_s) M - eta) at eta = M. The
// update is backward Euler in e as in gp: beta = beta_old / (1 + k_d (1 + e_old) dgp).
#pragma once

#include "continuum/cosserat_elasticity.hpp"

namespace gouge::continuum {
// Off by default: the dilatancy is then the constant beta = sin(psi).
struct CriticalStateDilatancy {
  bool enabled = false;
  double critical_void_ratio = 0.25;  // e_c
  double initial_void_ratio = 0.25;   // e of the layer before shear (the imperfection-free start)
  double dilatancy_rate = 0.0;        // k_d: beta = -k_d (e - e_c)
  double strength_rate = 0.0;         // k_mu: mu = mu(gp) (1 - k_mu (e - e_c))
};

struct DruckerPragerCosserat {
  double friction_coefficient = 0.5;           // mu0 = sin(phi)
  double dilatancy_coefficient = 0.0;          // beta = sin(psi)
  double cohesion = 0.0;                       // c0
  double friction_hardening = 0.0;             // h_mu (< 0: softening)
  double residual_friction_coefficient = 0.0;  // mu_res (floor when softening)
  double cohesion_hardening = 0.0;             // h_c
  double residual_cohesion = 0.0;              // c_res
  // Weights of the generalised second invariant. Defaults: a1 = 3/8,
  // a2 = 1/8, a3 = 1/4, the set attributed to the grain model of Muehlhaus &
  // Vardoulakis (1987, Geotechnique 37:271) -- skew-symmetric stress
  // (a1 - a2 = 1/4) and couple stress both yield. The attribution is NOT
  // checked against the paper (docs/continuum.md, section 4, "Sources").
  // a1 = a2 (skew-symmetric stress elastic) and a3 = 0 (couple stress
  // elastic) are the other documented cases. With a1 != a2 a softening band
  // stays regularised only while the layer-parallel slip stiffness C_yxyx of
  // the tangent stays positive: see slip_mode_stiffness() below.
  double a1 = 0.375;
  double a2 = 0.125;
  double a3 = 0.25;
  CriticalStateDilatancy critical_state;
};

// As validate(CosseratElasticity): io::InputError naming the entry.
void validate(const DruckerPragerCosserat& plasticity);

struct PlasticState {
  GeneralisedVector plastic_strain{};      // E^p (includes eps^p_zz)
  double equivalent_plastic_strain = 0.0;  // gp
  // e: follows the plastic volume change, de = (1 + e) tr(dE^p), under either dilatancy
  // law; the critical-state law reads it. initial_state() starts it.
  double void_ratio = 0.0;
};

// The state before any loading: no plastic strain, e = the law's initial void ratio.
PlasticState initial_state(const DruckerPragerCosserat& plasticity);

struct ReturnMappingResult {
  GeneralisedVector stress{};
  GeneralisedMatrix tangent{};  // dS/dE, consistent with the discrete update
  PlasticState state{};
  double plastic_multiplier = 0.0;  // Delta gp
  bool plastic = false;
  bool apex = false;            // returned to the cone apex (tangent is not exact)
  double yield_function = 0.0;  // F at the returned state (0 if plastic)
};

// Generalised invariant tau(S) and mean pressure p(S), exposed for tests and output.
double generalised_shear_stress(const DruckerPragerCosserat& plasticity, const GeneralisedVector& stress);
double mean_pressure(const GeneralisedVector& stress);

// Return map from the converged state `old_state` for the total strain
// `strain`. `strength_factor` scales mu0, mu_res, c0, c_res (imperfection).
ReturnMappingResult return_mapping(const CosseratElasticity& elasticity, const DruckerPragerCosserat& plasticity,
                                   const GeneralisedVector& strain, const PlasticState& old_state,
                                   double strength_factor = 1.0);

// Stiffness of the layer-parallel slip mode of a tangent C = dS/dE: the
// jump of the generalised strain across a band y = const in which u_x' jumps
// while omega and its gradient stay continuous is a multiple of e_yx
// (eps_yx = d_y u_x + omega jumps, eps_xy = d_x u_y - omega does not), and
// the traction sigma_yx must stay continuous, so such a discontinuity (a band
// that collapses onto the mesh, not regularised by the Cosserat rotation) is
// possible when C_yxyx <= 0 (docs/continuum.md, Eq. (P10)).
double slip_mode_stiffness(const GeneralisedMatrix& tangent);

// Elastic evaluation with the same interface (plasticity switched off).
ReturnMappingResult elastic_response(const CosseratElasticity& elasticity, const GeneralisedVector& strain,
                                     const PlasticState& old_state);
}  // namespace gouge::continuum
