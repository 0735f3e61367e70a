// Parameter file front end: defaults, ranges, physical validation, warnings.
#include "continuum/shear_layer_parameters.hpp"
#include "io/input_error.hpp"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

using namespace gouge::continuum;

namespace {
ShearLayerParameters parse(const std::string& text) {
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  prm.parse_input_from_string(text);
  ShearLayerParameters p;
  p.parse(prm);
  return p;
}

std::string validation_message(const std::string& text) {
  try {
    parse(text).validate();
  } catch (const gouge::io::InputError& e) {
    return e.what();
  }
  return "";
}
}  // namespace

TEST(ShearLayerParameters, DefaultsMatchTheDemCell) {
  const auto p = parse("");
  EXPECT_EQ(p.length, 80.0);
  EXPECT_EQ(p.normal_pressure, 0.001);
  EXPECT_TRUE(p.rotation_fixed);
  EXPECT_EQ(p.displacement_degree, 2u);
  EXPECT_NEAR(p.plasticity.friction_coefficient, 0.5, 1e-15);  // sin 30 deg
  EXPECT_NO_THROW(p.validate());
}

TEST(ShearLayerParameters, BadMaterialIsRejectedWithNameValueAndRange) {
  auto m = validation_message("subsection Material\n set Poisson ratio = 0.5\nend\n");
  EXPECT_NE(m.find("'Material/Poisson ratio' = 0.5"), std::string::npos) << m;
  EXPECT_NE(m.find("(-1, 0.4999]"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Poisson ratio = 0.7\nend\n");
  EXPECT_NE(m.find("Poisson ratio"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Shear modulus = 0\nend\n");
  EXPECT_NE(m.find("'Material/Shear modulus' = 0"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Internal length = -1\nend\n");
  EXPECT_NE(m.find("'Material/Internal length' = -1"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Coupling modulus = -0.1\nend\n");
  EXPECT_NE(m.find("Coupling modulus"), std::string::npos) << m;
  m = validation_message(
      "subsection Loading\n set Rotation at plates = free\nend\n"
      "subsection Material\n set Coupling modulus = 0\nend\n");
  EXPECT_NE(m.find("undetermined"), std::string::npos) << m;
  m = validation_message("subsection Plasticity\n set Enabled = true\n set Dilatancy angle = 40\nend\n");
  EXPECT_NE(m.find("Dilatancy"), std::string::npos) << m;
}

TEST(ShearLayerParameters, PatternViolationCarriesTheEntry) {
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  EXPECT_THROW(prm.parse_input_from_string("subsection Plasticity\n set Friction angle = 95\nend\n"),
               dealii::ExceptionBase);
}

TEST(ShearLayerParameters, CoarseMeshWarns) {
  // h/p = 80/4/2 = 10 > l/2 = 0.5
  const auto coarse = parse("subsection Geometry\n set Cells y = 4\nend\n");
  ASSERT_EQ(coarse.warnings().size(), 1u);
  EXPECT_NE(coarse.warnings()[0].find("mesh too coarse"), std::string::npos);
  // l = 1 is also below the element size h = 20: a plastic layer is told first that
  // its band would be mesh dependent (an elastic one forms no band).
  const auto plastic =
      parse("subsection Geometry\n set Cells y = 4\nend\nsubsection Plasticity\n set Enabled = true\nend\n");
  ASSERT_EQ(plastic.warnings().size(), 2u);
  EXPECT_NE(plastic.warnings()[0].find("mesh dependent"), std::string::npos);
  EXPECT_NE(plastic.warnings()[1].find("mesh too coarse"), std::string::npos);
  // 160 Q2 cells over 80: h/p = 0.25 <= min(l, 1/k)/2 with l = 1, 1/k = l sqrt((G+Gc)/(2Gc)) > l
  const auto fine = parse("subsection Geometry\n set Cells y = 160\nend\n");
  EXPECT_TRUE(fine.warnings().empty());
}

TEST(ShearLayerParameters, SkewYieldWithSofteningWarnsBelowGcEqualG) {
  // Mesh fine enough (160 cells): only the regularisation warning can appear.
  const std::string softening =
      "subsection Geometry\n set Cells y = 160\nend\n"
      "subsection Plasticity\n set Enabled = true\n set Friction hardening modulus = -20\n"
      " set Residual friction angle = 17.5\nend\n";
  // Defaults: a1 - a2 = 1/4 > 0, G_c = 0.5 < G = 1.
  const auto weak = parse(softening);
  ASSERT_EQ(weak.warnings().size(), 1u);
  EXPECT_NE(weak.warnings()[0].find("collapse onto the mesh"), std::string::npos) << weak.warnings()[0];
  EXPECT_TRUE(parse(softening + "subsection Material\n set Coupling modulus = 1\nend\n").warnings().empty());
  // a1 = a2: the skew-symmetric stress stays elastic, no warning at G_c < G.
  EXPECT_TRUE(parse(softening +
                    "subsection Plasticity\n set Invariant weight a1 = 0.25\n set Invariant weight a2 = 0.25\nend\n")
                  .warnings()
                  .empty());
}

TEST(ShearLayerParameters, ErrorsNameTheEntryWithItsSection) {
  ShearLayerParameters p;
  p.elasticity.poisson_ratio = 0.5;
  try {
    p.validate();
    FAIL() << "nu = 0.5 accepted";
  } catch (const gouge::io::InputError& e) {
    EXPECT_EQ(e.kind(), "parameter");
    EXPECT_EQ(e.name(), "Material/Poisson ratio");
    EXPECT_EQ(e.value(), "0.5");
    EXPECT_NE(e.allowed().find("(-1, 0.4999]"), std::string::npos) << e.allowed();
  }
  p = ShearLayerParameters{};
  p.plasticity_enabled = true;
  p.plasticity.cohesion = -1.0;
  try {
    p.validate();
    FAIL() << "negative cohesion accepted";
  } catch (const gouge::io::InputError& e) {
    EXPECT_EQ(e.name(), "Plasticity/Cohesion");
  }
}

TEST(ShearLayerParameters, BoundAndTwoStepParsingAgree) {
  // Every kind of entry away from its default: double, integer, bool,
  // selection, string, the angles (stored as sines) and 'Rotation at plates'.
  const std::string text =
      "subsection Geometry\n set Length = 2.5\n set Cells x = 3\nend\n"
      "subsection Material\n set Internal length = 0.125\nend\n"
      "subsection Plasticity\n set Enabled = true\n set Friction angle = 45\n"
      " set Dilatancy angle = 10\n set Residual friction angle = 20\nend\n"
      "subsection Loading\n set Rotation at plates = free\n set Top velocity = 2e-6\n"
      " set Load steps = 7\nend\n"
      "subsection Linear solver\n set Type = direct\nend\n"
      "subsection Output\n set Directory = elsewhere\n set HDF5 = false\nend\n";
  ShearLayerParameters bound;
  dealii::ParameterHandler prm;
  bound.add_parameters(prm);
  prm.parse_input_from_string(text);
  const auto two_step = parse(text);
  for (const ShearLayerParameters* p : {static_cast<const ShearLayerParameters*>(&bound), &two_step}) {
    EXPECT_EQ(p->length, 2.5);
    EXPECT_EQ(p->cells_x, 3u);
    EXPECT_EQ(p->elasticity.internal_length, 0.125);
    EXPECT_TRUE(p->plasticity_enabled);
    EXPECT_NEAR(p->plasticity.friction_coefficient, std::sqrt(0.5), 1e-15);
    EXPECT_NEAR(p->plasticity.dilatancy_coefficient, std::sin(M_PI / 18.0), 1e-15);
    EXPECT_NEAR(p->plasticity.residual_friction_coefficient, std::sin(M_PI / 9.0), 1e-15);
    EXPECT_FALSE(p->rotation_fixed);
    EXPECT_EQ(p->top_velocity, 2e-6);
    EXPECT_EQ(p->load_steps, 7u);
    EXPECT_EQ(p->linear_solver, "direct");
    EXPECT_EQ(p->output_directory, "elsewhere");
    EXPECT_FALSE(p->write_hdf5);
  }
}

TEST(ShearLayerParameters, MaterialIsPlasticOnlyWhenEnabled) {
  auto p = parse("subsection Plasticity\n set Friction angle = 40\nend\n");
  EXPECT_FALSE(p.material().is_plastic());
  p = parse("subsection Plasticity\n set Enabled = true\n set Friction angle = 40\nend\n");
  ASSERT_TRUE(p.material().is_plastic());
  EXPECT_EQ(p.material().plasticity()->friction_coefficient, p.plasticity.friction_coefficient);
  EXPECT_EQ(p.material().elasticity().shear_modulus, p.elasticity.shear_modulus);
}

TEST(Docs, FeParameterReferenceIsCurrent) {
  std::ifstream in(std::string(GOUGE_SOURCE_DIR) + "/docs/parameters-fe.prm");
  ASSERT_TRUE(in.good()) << "docs/parameters-fe.prm is missing";
  std::stringstream committed;
  committed << in.rdbuf();
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  std::ostringstream printed;
  prm.print_parameters(printed, dealii::ParameterHandler::PRM);
  EXPECT_EQ(committed.str(), printed.str())
      << "regenerate: BUILD/apps/gouge fe --print-parameters > docs/parameters-fe.prm "
         "(or BUILD/tests/continuum/gouge_fe_driver --print-parameters; BUILD: the build folder)";
}
