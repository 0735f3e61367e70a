// Parameter file front end: defaults, ranges, physical validation, warnings.
#include "continuum/shear_layer_parameters.hpp"
#include "io/input_error.hpp"

#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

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

// deal.II's message on one line (it wraps its text).
std::string one_line(const std::string& text) {
  std::string out;
  for (const char c : text) {
    const bool blank = c == ' ' || c == '\n' || c == '\t';
    if (!(blank && (out.empty() || out.back() == ' '))) out += blank ? ' ' : c;
  }
  return out;
}

// The refusal of a parameter text: by an entry's pattern (deal.II's message) or
// by validate(); empty when accepted.
std::string validation_message(const std::string& text) {
  try {
    parse(text).validate();
  } catch (const gouge::io::InputError& e) {
    return e.what();
  } catch (const dealii::ExceptionBase& e) {
    return one_line(e.what());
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
  // Each entry's own range is its pattern: refused while the file is read.
  auto m = validation_message("subsection Material\n set Poisson ratio = 0.5\nend\n");
  EXPECT_NE(m.find("value 0.5 for the entry named Poisson ratio"), std::string::npos) << m;
  EXPECT_NE(m.find("[Double -1...0.4999"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Poisson ratio = 0.7\nend\n");
  EXPECT_NE(m.find("Poisson ratio"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Shear modulus = 0\nend\n");
  EXPECT_NE(m.find("value 0 for the entry named Shear modulus"), std::string::npos) << m;
  m = validation_message("subsection Material\n set Internal length = -1\nend\n");
  EXPECT_NE(m.find("value -1 for the entry named Internal length"), std::string::npos) << m;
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

// The initial void-ratio profile (continuum/void_ratio_profile.hpp): read back as written,
// interpolated linearly and held beyond its ends; bad text and points outside the law's
// range refused naming the entry, the point and the range.
TEST(ShearLayerParameters, InitialVoidRatioProfileIsReadAndBadOnesAreRefusedByName) {
  const std::string entry = "Plasticity/Initial void ratio profile";
  const auto scene = [](const std::string& profile) {
    return "subsection Plasticity\n set Enabled = true\n set Dilatancy law = critical state\n"
           " set Critical void ratio = 0.25\n set State dilatancy = 2\n set Initial void ratio profile = " +
           profile + "\nend\n";
  };
  const ShearLayerParameters p = parse(scene("0.1:0.2, 0.5:0.3, 0.9:0.22"));
  ASSERT_EQ(p.initial_void_ratio_profile.size(), 3u);
  EXPECT_NO_THROW(p.validate());
  EXPECT_DOUBLE_EQ(p.initial_void_ratio(0.0), 0.2);              // held below the first point
  EXPECT_DOUBLE_EQ(p.initial_void_ratio(0.3 * p.height), 0.25);  // halfway between the first two
  EXPECT_DOUBLE_EQ(p.initial_void_ratio(p.height), 0.22);        // held above the last
  EXPECT_EQ(parse(scene(format_void_ratio_profile(p.initial_void_ratio_profile))).initial_void_ratio_profile,
            p.initial_void_ratio_profile);
  EXPECT_NEAR(mean_void_ratio({{0.0, 0.2}, {1.0, 0.3}}), 0.25, 1e-15);
  EXPECT_TRUE(parse(scene("")).initial_void_ratio_profile.empty());
  const auto refused = [&](const std::string& profile, const std::string& allowed) {
    try {
      const ShearLayerParameters q = parse(scene(profile));
      q.validate();
      ADD_FAILURE() << "accepted '" << profile << "'";
    } catch (const gouge::io::InputError& e) {
      EXPECT_EQ(e.name(), entry) << profile;
      EXPECT_NE(e.allowed().find(allowed), std::string::npos) << profile << ": " << e.allowed();
    } catch (const std::exception& e) {
      // deal.II wraps what an action throws: the message still names the entry.
      const std::string what = e.what();
      EXPECT_NE(what.find(entry), std::string::npos) << profile << ": " << what;
      EXPECT_NE(what.find(allowed), std::string::npos) << profile << ": " << what;
    }
  };
  refused("0.5:0.2, 0.1:0.3", "strictly ascending");
  refused("0:0.2, 1.5:0.3", "[0, 1]");
  refused("0:0.2, 1:-0.3", "(0, 10]");
  refused("0:0.2", "at least 2 points");
  refused("0:0.2; 1:0.3", "two finite numbers");
  refused("0:0.2,,1:0.3", "an empty item");
  // k_d |e - e_c| = 2 |0.9 - 0.25| > 1 at the second point: outside the law's range there.
  refused("0:0.2, 1:0.9", "State dilatancy");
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

// Issue 27: every entry's range is what the run can compute, and a refusal names
// the entry whose value is at fault.
TEST(ShearLayerParameters, OverflowingPressureIsRefusedNamingNormalPressure) {
  // Before: accepted; an elastic layer then "completed" with zero normal stress
  // and a friction of 1.7e16.
  for (const bool plastic : {false, true}) {
    ShearLayerParameters p;
    p.plasticity_enabled = plastic;
    p.normal_pressure = 1e308;
    try {
      p.validate();
      FAIL() << "p0 = 1e308 accepted";
    } catch (const gouge::io::InputError& e) {
      EXPECT_EQ(e.name(), "Loading/Normal pressure") << e.what();
      EXPECT_EQ(e.value(), "1e308") << e.what();
      EXPECT_NE(e.allowed().find("[0, 1e50]"), std::string::npos) << e.what();
    }
  }
  // In the file the pattern refuses it, with its range.
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  EXPECT_THROW(prm.parse_input_from_string("subsection Loading\n set Normal pressure = 1e308\nend\n"),
               dealii::ExceptionBase);
  // p0 within its own range but beyond 1e6 G: named, with the modulus it combines with.
  ShearLayerParameters p;
  p.normal_pressure = 1e10;  // G = 1
  const std::string m = [&] {
    try {
      p.validate();
    } catch (const gouge::io::InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  }();
  EXPECT_NE(m.find("'Loading/Normal pressure' = 1e10: outside the allowed range [0, 1e6] with "
                   "'Material/Shear modulus' = 1"),
            std::string::npos)
      << m;
}

TEST(ShearLayerParameters, ZeroTopVelocityIsRefused) {
  // Before: accepted, and fe.h5's load_steps/time was Inf (t = u_top / v0).
  ShearLayerParameters p;
  p.top_velocity = 0.0;
  try {
    p.validate();
    FAIL() << "v0 = 0 accepted";
  } catch (const gouge::io::InputError& e) {
    EXPECT_EQ(e.name(), "Loading/Top velocity");
    EXPECT_NE(e.allowed().find("[1e-50, 1e50]"), std::string::npos) << e.what();
  }
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  EXPECT_THROW(prm.parse_input_from_string("subsection Loading\n set Top velocity = 0\nend\n"), dealii::ExceptionBase);
}

TEST(ShearLayerParameters, HugeShearModulusNamesShearModulus) {
  // Before: "'Loading/Normal pressure' = 0.001: outside the allowed range [2e+300, inf)".
  ShearLayerParameters p;
  p.plasticity_enabled = true;
  for (const double G : {1e308, 1e300, 1e20}) {
    p.elasticity.shear_modulus = G;
    try {
      p.validate();
      FAIL() << "G = " << G << " accepted";
    } catch (const gouge::io::InputError& e) {
      EXPECT_EQ(e.name(), "Material/Shear modulus") << e.what();
      const std::string m = e.what();
      EXPECT_EQ(m.find("nan"), std::string::npos) << m;
      EXPECT_EQ(m.find("inf"), std::string::npos) << m;
      // In its own range, it is refused for the strength it leaves the layer:
      // the message says with which entry it combines.
      if (G == 1e20) {
        EXPECT_NE(m.find("with 'Loading/Normal pressure' = 0.001"), std::string::npos) << m;
      }
    }
  }
}

TEST(ShearLayerParameters, SubnormalEntriesAreRefusedByName) {
  // Every real entry at 1e-320 (a subnormal double): exit 2 naming it, by its
  // pattern or by the conversion (before: Cohesion and the other entries whose
  // range starts at 0 were silently read; angles said "stod").
  const std::vector<std::pair<std::string, std::string>> entries = {{"Geometry", "Length"},
                                                                    {"Geometry", "Height"},
                                                                    {"Material", "Shear modulus"},
                                                                    {"Material", "Poisson ratio"},
                                                                    {"Material", "Coupling modulus"},
                                                                    {"Material", "Internal length"},
                                                                    {"Plasticity", "Friction angle"},
                                                                    {"Plasticity", "Residual friction angle"},
                                                                    {"Plasticity", "Dilatancy angle"},
                                                                    {"Plasticity", "Friction hardening modulus"},
                                                                    {"Plasticity", "Cohesion"},
                                                                    {"Plasticity", "Residual cohesion"},
                                                                    {"Plasticity", "Cohesion hardening modulus"},
                                                                    {"Plasticity", "Invariant weight a1"},
                                                                    {"Plasticity", "Invariant weight a2"},
                                                                    {"Plasticity", "Invariant weight a3"},
                                                                    {"Imperfection", "Amplitude"},
                                                                    {"Imperfection", "Position"},
                                                                    {"Imperfection", "Width"},
                                                                    {"Loading", "Normal pressure"},
                                                                    {"Loading", "Final top displacement"},
                                                                    {"Loading", "Top velocity"},
                                                                    {"Nonlinear solver", "Relative tolerance"},
                                                                    {"Nonlinear solver", "Absolute tolerance"},
                                                                    {"Linear solver", "Tolerance"}};
  for (const auto& [section, entry] : entries) {
    dealii::ParameterHandler prm;
    ShearLayerParameters::declare(prm);
    std::string message;
    try {
      prm.parse_input_from_string("subsection " + section + "\n set " + entry + " = 1e-320\nend\n");
    } catch (const gouge::io::InputError& e) {
      message = e.what();
      EXPECT_EQ(e.name(), section + "/" + entry) << message;
      EXPECT_NE(e.allowed().find("allowed range "), std::string::npos) << message;
    } catch (const dealii::ExceptionBase& e) {
      message = one_line(e.what());  // the pattern: "The entry value 1e-320 for the entry named <entry> ... [Double"
      EXPECT_NE(message.find("named " + entry + " does not match the given pattern: [Double"), std::string::npos)
          << message;
    }
    EXPECT_NE(message.find("1e-320"), std::string::npos) << section << "/" << entry << " = 1e-320 accepted";
  }
}

TEST(ShearLayerParameters, PrintedFileShowsEveryEntrysRange) {
  // `gouge fe --print-parameters` promises defaults, ranges and documentation
  // (before: no range at all).
  dealii::ParameterHandler prm;
  ShearLayerParameters::declare(prm);
  std::ostringstream printed;
  prm.print_parameters(printed, dealii::ParameterHandler::PRM);
  std::istringstream lines(printed.str());
  std::string line, comment, comments;  // comments: every entry's, joined
  unsigned int entries = 0;
  while (std::getline(lines, line)) {
    const auto first = line.find_first_not_of(' ');
    if (first == std::string::npos) {
      comment.clear();
      continue;
    }
    if (line[first] == '#') {
      comment += line.substr(first + 1);
    } else if (line.compare(first, 4, "set ") == 0) {
      ++entries;
      EXPECT_NE(comment.find("Allowed: "), std::string::npos) << line;
      comments += comment + "\n";
      comment.clear();
    }
  }
  EXPECT_GE(entries, 40u);
  EXPECT_NE(comments.find("Allowed: [0, 1e50] (and p0 / G <= 1e6;"), std::string::npos) << comments;
  EXPECT_NE(comments.find("Allowed: [1e-50, 1e50]"), std::string::npos) << comments;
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
