#include "continuum/constitutive_law.hpp"

namespace gouge::continuum {
ConstitutiveLaw::ConstitutiveLaw(const CosseratElasticity& elasticity) : elasticity_(elasticity) {}

ConstitutiveLaw::ConstitutiveLaw(const CosseratElasticity& elasticity, const DruckerPragerCosserat& plasticity)
    : elasticity_(elasticity), plasticity_(plasticity) {}

ReturnMappingResult ConstitutiveLaw::evaluate(const GeneralisedVector& strain, const PlasticState& old_state,
                                              const double strength_factor, const Response response) const {
  if (response == Response::elastoplastic && plasticity_)
    return return_mapping(elasticity_, *plasticity_, strain, old_state, strength_factor);
  return elastic_response(elasticity_, strain, old_state);
}
}  // namespace gouge::continuum
