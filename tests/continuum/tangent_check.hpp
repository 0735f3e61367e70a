#pragma once
// The return map's consistent tangent against central differences of its stress: the
// largest |(S(E + h e_j) - S(E - h e_j)) / 2h - C_ij| over the entries, relative to the
// largest |C_ij|. O(h^2) truncation and O(eps / h) round-off: about 1e-8 at h = 1e-7.
#include "continuum/cosserat_plasticity.hpp"

#include <algorithm>
#include <cmath>

namespace gouge::continuum::test_support {
inline double tangent_error(const CosseratElasticity& elastic, const DruckerPragerCosserat& law,
                            const GeneralisedVector& strain, const PlasticState& old, double h = 1e-7) {
  const ReturnMappingResult r = return_mapping(elastic, law, strain, old);
  double scale = 0.0, error = 0.0;
  for (unsigned int j = 0; j < n_generalised; ++j) {
    GeneralisedVector plus = strain, minus = strain;
    plus[j] += h;
    minus[j] -= h;
    const auto sp = return_mapping(elastic, law, plus, old).stress,
               sm = return_mapping(elastic, law, minus, old).stress;
    for (unsigned int i = 0; i < n_generalised; ++i) {
      error = std::max(error, std::abs((sp[i] - sm[i]) / (2 * h) - r.tangent[i][j]));
      scale = std::max(scale, std::abs(r.tangent[i][j]));
    }
  }
  return error / scale;
}
}  // namespace gouge::continuum::test_support
