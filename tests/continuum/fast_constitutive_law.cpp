// The material object: the response is chosen by the argument, the material
// never changes, and each response is exactly the kernel it stands for.
#include "continuum/constitutive_law.hpp"

#include <gtest/gtest.h>

using namespace gouge::continuum;

namespace {
const CosseratElasticity elasticity{1.0, 0.25, 1.0, 1.0};
// Compressed (p > 0) and sheared well beyond mu p: plastic for the default law.
const GeneralisedVector strain = {-1e-3, -1e-3, 0.0, 5e-3, 4e-3, 1e-3, -2e-3};

void expect_same(const ReturnMappingResult& a, const ReturnMappingResult& b) {
  EXPECT_EQ(a.stress, b.stress);
  EXPECT_EQ(a.tangent, b.tangent);
  EXPECT_EQ(a.state.plastic_strain, b.state.plastic_strain);
  EXPECT_EQ(a.state.equivalent_plastic_strain, b.state.equivalent_plastic_strain);
  EXPECT_EQ(a.plastic, b.plastic);
}
}  // namespace

TEST(ConstitutiveLaw, ElastoplasticResponseIsTheReturnMap) {
  const DruckerPragerCosserat plasticity{};
  const ConstitutiveLaw law(elasticity, plasticity);
  ASSERT_TRUE(law.is_plastic());
  PlasticState old;
  old.plastic_strain[xy] = 1e-4;
  old.equivalent_plastic_strain = 2e-4;
  const auto r = law.evaluate(strain, old, 0.8, Response::elastoplastic);
  ASSERT_TRUE(r.plastic) << "the test strain must be beyond yield";
  expect_same(r, return_mapping(elasticity, plasticity, strain, old, 0.8));
}

TEST(ConstitutiveLaw, ElasticResponseOfAPlasticMaterialIgnoresTheYieldSurface) {
  const ConstitutiveLaw law(elasticity, DruckerPragerCosserat{});
  PlasticState old;
  old.plastic_strain[yx] = 1e-4;
  const auto r = law.evaluate(strain, old, 0.8, Response::elastic);
  EXPECT_FALSE(r.plastic);
  expect_same(r, elastic_response(elasticity, strain, old));
  EXPECT_EQ(r.state.plastic_strain, old.plastic_strain);  // history untouched
}

TEST(ConstitutiveLaw, ElasticMaterialIsElasticInEveryResponse) {
  const ConstitutiveLaw law(elasticity);
  EXPECT_FALSE(law.is_plastic());
  const PlasticState old{};
  for (const auto response : {Response::elastic, Response::elastoplastic})
    expect_same(law.evaluate(strain, old, 1.0, response), elastic_response(elasticity, strain, old));
}
