// The FE model's material as one object (the ConstitutiveLaw of deal.II
// step-42/44): linear Cosserat elasticity (docs/continuum.md, section 2) and,
// when the material is plastic, the Cosserat Drucker-Prager law of section 4.
// The response wanted at a point is an argument of the evaluation, not a
// switch on the material: the pressure step of the shear layer asks for the
// elastic response first (from the stress-free state a cohesionless material
// sits on the apex of its cone, where the return map is not differentiable),
// then for the full one. The per-point history (PlasticState) stays with the
// caller's quadrature points, like the contact history of the DEM.
#pragma once

#include "continuum/cosserat_elasticity.hpp"
#include "continuum/cosserat_plasticity.hpp"

#include <optional>

namespace gouge::continuum {
enum class Response {
  elastic,        // S = D (E - E^p_old), D as tangent, state unchanged (Eq. (P5) without flow)
  elastoplastic,  // the material's own response: the return map (P6)-(P8) if plastic, else elastic
};

class ConstitutiveLaw {
 public:
  explicit ConstitutiveLaw(const CosseratElasticity& elasticity);
  ConstitutiveLaw(const CosseratElasticity& elasticity, const DruckerPragerCosserat& plasticity);

  bool is_plastic() const { return plasticity_.has_value(); }
  const CosseratElasticity& elasticity() const { return elasticity_; }
  const std::optional<DruckerPragerCosserat>& plasticity() const { return plasticity_; }
  // The state of every point before loading (its void ratio the law's initial one).
  PlasticState initial_state() const { return plasticity_ ? continuum::initial_state(*plasticity_) : PlasticState{}; }

  // Stress, consistent tangent dS/dE and new state for the total generalised
  // strain E, from the converged state `old_state`. `strength_factor` scales
  // mu0, mu_res, c0 and c_res (the imperfection); it has no effect on an
  // elastic response.
  ReturnMappingResult evaluate(const GeneralisedVector& strain, const PlasticState& old_state, double strength_factor,
                               Response response) const;

 private:
  CosseratElasticity elasticity_;
  std::optional<DruckerPragerCosserat> plasticity_;
};
}  // namespace gouge::continuum
