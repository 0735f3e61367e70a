// Every bad-input path of `gouge dem` stops before any work with a message that
// names the parameter, its value and what is allowed; nothing already written is lost.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "cli_helpers.hpp"

namespace gouge::testing {
namespace {

std::filesystem::path scene_with(const std::string& name, const std::string& body) {
  const auto dir = fresh_directory("bad_" + name);
  const auto path = dir / "scene.prm";
  std::ofstream(path) << body;
  return path;
}

TEST(BadInput, UnknownParameterNamesItAndTheLine) {
  const auto scene = scene_with("unknown", "subsection Material\n  set Frictoin = 1\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("Frictoin"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Line <2>"), std::string::npos) << r.err;
  EXPECT_FALSE(std::filesystem::exists(scene.parent_path() / "out"));
}

TEST(BadInput, ValueOutOfRangeNamesParameterValueAndRange) {
  const auto scene = scene_with("range", "subsection Material\n  set Friction coefficient = -0.5\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("Friction coefficient"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-0.5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("[Double 0...1e+100 (inclusive)]"), std::string::npos) << r.err;  // dem::largest_scale
}

TEST(BadInput, DisksThatCannotFitTheCell) {
  const auto scene = scene_with("fit", "subsection Cell\n  set Cell length = 5\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'Cell length' = 5"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("at least"), std::string::npos) << r.err;
}

TEST(BadInput, TimeStepBeyondTheVerletLimit) {
  const auto scene = scene_with("dt", "subsection Integration\n  set Time step = 2\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'Time step' = 2"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("must be in (0, "), std::string::npos) << r.err;
}

TEST(BadInput, RadiusFactorsInconsistent) {
  const auto scene = scene_with(
      "radii", "subsection Cell\n  set Minimum radius factor = 1.2\n  set Maximum radius factor = 0.8\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'Maximum radius factor' = 0.8"), std::string::npos) << r.err;
}

TEST(BadInput, PackingTooDenseToPlace) {
  // Equal disks placed at random jam near a solid fraction of 0.547.
  const auto scene = scene_with("dense",
                                "subsection Cell\n  set Number of disks = 400\n  set Cell length = 40\n"
                                "  set Minimum radius factor = 1\n  set Maximum radius factor = 1\n"
                                "  set Initial solid fraction = 0.6\nend\n");
  const auto r = run_dem({scene.string(), "--output", (scene.parent_path() / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("'Initial solid fraction' = 0.6"), std::string::npos) << r.err;
}

TEST(BadInput, MalformedOverride) {
  const auto scene = scene_with("set", "subsection Protocol\nend\n");  // an empty scene is refused
  const auto r = run_dem({scene.string(), "--set", "Shear strain 0.5"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("expected 'Section/Entry name=value'"), std::string::npos) << r.err;
}

TEST(BadInput, OverrideOutOfRange) {
  const auto scene = scene_with("set_range", "subsection Protocol\nend\n");
  const auto r = run_dem({scene.string(), "--set", "Protocol/Shear strain=-1"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("Shear strain"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("-1"), std::string::npos) << r.err;
}

TEST(BadInput, ThreadCountOutOfRange) {
  for (const char* bad : {"0", "257", "two", ""}) {
    const auto r = run_dem({"scene.prm", "--threads", bad});
    EXPECT_EQ(r.code, 2) << bad;
    // The one message shape of every command's numbers (apps/command_line.hpp).
    EXPECT_NE(r.err.find("--threads "), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(std::string(bad)), std::string::npos) << r.err;
    EXPECT_NE(r.err.find("[1, 256]"), std::string::npos) << r.err;
  }
}

TEST(BadInput, MissingSceneFile) {
  const auto r = run_dem({"/nonexistent/scene.prm"});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("cannot read the scene file"), std::string::npos) << r.err;
}

TEST(BadInput, ExistingRunIsNotOverwritten) {
  const auto dir = fresh_directory("existing");
  const auto scene = write_scene(dir, "");
  std::filesystem::create_directories(dir / "out");
  std::ofstream(dir / "out" / "run.h5") << "earlier results";
  const auto r = run_dem({scene.string(), "--output", (dir / "out").string()});
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("already exists; use --resume"), std::string::npos) << r.err;
  std::ifstream in(dir / "out" / "run.h5");
  std::string content;
  std::getline(in, content);
  EXPECT_EQ(content, "earlier results");
}

TEST(BadInput, PrintParametersIsAValidCompleteScene) {
  const auto r = run_dem({"--print-parameters"});
  ASSERT_EQ(r.code, 0);
  for (const char* entry : {"Number of disks", "Friction coefficient", "Shear velocity", "Time step", "Verlet skin",
                            "Relaxation kinetic energy", "Maximum overlap fraction", "Allowed:"})
    EXPECT_NE(r.out.find(entry), std::string::npos) << entry;
}

}  // namespace
}  // namespace gouge::testing

namespace gouge::testing {
namespace {

TEST(Docs, ParameterReferenceIsCurrent) {
  const auto r = run_dem({"--print-parameters"});
  std::ifstream in(source_dir() / "docs" / "parameters-dem.prm");
  std::stringstream text;
  text << in.rdbuf();
  EXPECT_EQ(text.str(), r.out) << "regenerate: build/apps/gouge dem --print-parameters > docs/parameters-dem.prm";
}

}  // namespace
}  // namespace gouge::testing
