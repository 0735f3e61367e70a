// fe.h5 read back through gouge_continuum_core alone: read_fe_file returns
// what write_fe_file stored, and the single-item readers agree with it.
#include "continuum/fe_hdf5.hpp"
#include "io/hdf5_file.hpp"

#include <gtest/gtest.h>

#include <filesystem>
#include <stdexcept>

using namespace gouge::continuum;

namespace {
FeFileContent example() {
  FeFileContent c;
  c.parameters = "subsection Geometry\n  set Length = 2\nend\n";
  c.status = "stopped: test";
  c.completed = false;
  c.length = 2.0;
  c.height = 3.0;
  c.normal_pressure = 0.25;
  for (unsigned int k = 0; k < 3; ++k) {
    LoadStepRecord r;
    r.step = k;
    r.time = 10.0 * k;
    r.top_displacement = 0.1 * k;
    r.top_displacement_y = -0.01 * k;
    r.force_x = 0.3 * k;
    r.force_y = -0.5;
    r.newton_iterations = 2 + k;
    r.cuts = k % 2;
    r.band_width = 0.7 * k;
    c.steps.push_back(r);
    Profiles p;
    p.y = {0.5, 1.5, 2.5};
    for (const auto& info : profile_table)  // distinct per step, profile and level
      p[info.id] = {100.0 * k + profile_index(info.id), 100.0 * k + profile_index(info.id) + 0.5, -1.0 * k};
    c.profiles.push_back(p);
  }
  return c;
}

std::string temporary(const std::string& name) { return (std::filesystem::path(::testing::TempDir()) / name).string(); }
}  // namespace

TEST(FeFile, ReadGivesBackWhatWasWritten) {
  const auto written = example();
  const std::string path = temporary("gouge_fe_roundtrip.h5");
  write_fe_file(path, written);
  const auto read = read_fe_file(path);
  EXPECT_EQ(read.parameters, written.parameters);
  EXPECT_EQ(read.status, written.status);
  EXPECT_EQ(read.completed, written.completed);
  EXPECT_EQ(read.length, written.length);
  EXPECT_EQ(read.height, written.height);
  EXPECT_EQ(read.normal_pressure, written.normal_pressure);
  ASSERT_EQ(read.steps.size(), written.steps.size());
  for (std::size_t k = 0; k < read.steps.size(); ++k) {
    const auto &a = read.steps[k], &b = written.steps[k];
    EXPECT_EQ(a.step, b.step);
    EXPECT_EQ(a.time, b.time);
    EXPECT_EQ(a.top_displacement, b.top_displacement);
    EXPECT_EQ(a.top_displacement_y, b.top_displacement_y);
    EXPECT_EQ(a.force_x, b.force_x);
    EXPECT_EQ(a.force_y, b.force_y);
    EXPECT_EQ(a.newton_iterations, b.newton_iterations);
    EXPECT_EQ(a.cuts, b.cuts);
    EXPECT_EQ(a.band_width, b.band_width);
  }
  ASSERT_EQ(read.profiles.size(), written.profiles.size());
  for (std::size_t k = 0; k < read.profiles.size(); ++k) {
    EXPECT_EQ(read.profiles[k].y, written.profiles[k].y);
    for (const auto& info : profile_table)
      EXPECT_EQ(read.profiles[k][info.id], written.profiles[k][info.id]) << info.name << " step " << k;
  }

  // The single-item readers see the same file.
  EXPECT_EQ(read_fe_status(path), written.status);
  EXPECT_EQ(read_fe_load_steps(path, "force_x"), (std::vector<double>{0.0, 0.3, 0.6}));
  EXPECT_EQ(read_fe_load_steps(path, "friction"), (std::vector<double>{0.0, 0.6, 1.2}));  // -force_x / force_y
  const auto spin = read_fe_profile(path, "spin");
  ASSERT_EQ(spin.size(), 3u);
  EXPECT_EQ(spin[2], written.profiles[2][Profile::spin]);
}

// A file written before an optional profile (ProfileInfo::optional) existed is read with
// that profile empty and the others intact; a required one missing is refused by name.
TEST(FeFile, AnOptionalProfileMayBeMissingARequiredOneMayNot) {
  const auto written = example();
  const std::string path = temporary("gouge_fe_old.h5");
  for (const auto& info : profile_table) {
    write_fe_file(path, written);
    {
      const gouge::io::Hdf5Object file(H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path);
      ASSERT_GE(H5Ldelete(file.id(), ("profiles/" + std::string(info.name)).c_str(), H5P_DEFAULT), 0);
    }
    if (!info.optional) {
      try {
        read_fe_file(path);
        ADD_FAILURE() << info.name << ": a file without it was read";
      } catch (const std::exception& e) {
        EXPECT_NE(std::string(e.what()).find(std::string(info.name)), std::string::npos) << e.what();
      }
      continue;
    }
    const auto read = read_fe_file(path);
    ASSERT_EQ(read.profiles.size(), written.profiles.size());
    for (std::size_t k = 0; k < read.profiles.size(); ++k)
      for (const auto& other : profile_table)
        if (other.id == info.id)
          EXPECT_TRUE(read.profiles[k][other.id].empty()) << other.name;
        else
          EXPECT_EQ(read.profiles[k][other.id], written.profiles[k][other.id]) << other.name << " step " << k;
  }
}

TEST(FeFile, ARunWithoutConvergedStepsHasNoProfiles) {
  auto c = example();
  c.steps.clear();
  c.profiles.clear();
  const std::string path = temporary("gouge_fe_empty.h5");
  write_fe_file(path, c);
  const auto read = read_fe_file(path);
  EXPECT_TRUE(read.steps.empty());
  EXPECT_TRUE(read.profiles.empty());
  EXPECT_EQ(read.status, c.status);
}

TEST(FeFile, OtherFilesAreRefusedWithTheirName) {
  const std::string path = temporary("gouge_not_fe.h5");
  {
    const auto file = gouge::io::create_file(path);
    file.set_attribute("format", std::string("gouge-run"));
  }
  try {
    read_fe_file(path);
    FAIL() << "a gouge-run file was read as fe.h5";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("not a gouge-fe file"), std::string::npos) << e.what();
  }
}
