// `gouge cg` on the shared DEM run: every output exists with the documented layout
// (docs/data-format-cg.md), is finite where material is, and is consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cg_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "homogenization/fields.hpp"

namespace gouge::testing {
namespace {

using homogenization::field_table;

TEST(CgCommand, WritesFieldsProfilesAndVtk) {
  const auto dir = fresh_directory("command");
  const CommandResult r =
      run_cg({shared_run().file.string(), "--kernel", "lucy", "--grid", "80x40", "--output", dir.string()});
  ASSERT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("kernel lucy"), std::string::npos) << r.out;

  const auto f = io::open_file_read(dir / "fields.h5");
  EXPECT_EQ(f.attribute_string("format"), "gouge-cg-fields 1");
  EXPECT_EQ(f.attribute_string("kernel"), "lucy");
  EXPECT_EQ(f.attribute_int("nx"), 80);
  EXPECT_EQ(f.attribute_int("ny"), 40);
  EXPECT_DOUBLE_EQ(f.attribute_double("cell_length"), 40);
  EXPECT_GT(f.attribute_double("width"), 0.4);
  const auto window = f.open_group("window").read<std::int64_t>("source_index");
  ASSERT_GE(window.size(), 5u);
  EXPECT_EQ(f.open_group("grid").read<double>("x").size(), 80u);
  for (const auto& info : field_table) {
    const std::string name(info.name);
    for (std::string group : {"mean/", "profile/", "snapshots/000000/", "snapshots/000000/profile/"}) {
      group.append(name);
      ASSERT_TRUE(f.exists(group)) << group;
    }
    EXPECT_EQ(f.open_group("mean").read<double>(name).size(), 80u * 40u) << name;
  }
  // Finite inside the material: the middle row of the grid.
  for (const char* name : {"density", "velocity_x", "spin", "cosserat_rotation", "stress_yy", "stress_yx",
                           "cosserat_rotation_homothetic", "cosserat_rotation_antithetic", "rolling_intensity",
                           "sliding_intensity", "sliding_fraction", "couple_stress_x", "temperature_translational"}) {
    const auto v = f.open_group("mean").read<double>(name);
    for (int ix = 0; ix < 80; ++ix) EXPECT_TRUE(std::isfinite(v[20 * 80 + ix])) << name;
  }
  // W = ω - Ω, and W_c = W^h + W^a, everywhere.
  const auto g = f.open_group("mean");
  const auto w = g.read<double>("cosserat_rotation"), spin = g.read<double>("spin"),
             rot = g.read<double>("continuum_rotation");
  const auto wc = g.read<double>("cosserat_rotation_contacts"), wh = g.read<double>("cosserat_rotation_homothetic"),
             wa = g.read<double>("cosserat_rotation_antithetic");
  for (std::size_t k = 0; k < w.size(); ++k) {
    if (std::isfinite(w[k])) {
      EXPECT_NEAR(w[k], spin[k] - rot[k], 1e-15);
    }
    if (std::isfinite(wc[k])) {
      EXPECT_NEAR(wc[k], wh[k] + wa[k], 1e-12 * (std::abs(wh[k]) + std::abs(wa[k])) + 1e-18);
    }
  }

  // CSV: header = y + every field, one row per profile bin.
  std::ifstream csv(dir / "profiles.csv");
  std::string header, line;
  std::getline(csv, header);
  std::string expected = "y";
  for (const auto& info : field_table) {
    expected += ',';
    expected += info.name;
  }
  EXPECT_EQ(header, expected);
  std::size_t rows = 0;
  while (std::getline(csv, line)) ++rows;
  EXPECT_EQ(rows, static_cast<std::size_t>(f.attribute_int("profile_bins")));

#ifdef GOUGE_WITH_VTK
  EXPECT_TRUE(std::filesystem::exists(dir / "fields_mean.vti"));
  std::ifstream pvd(dir / "fields.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  EXPECT_NE(text.str().find("vtk/fields_000000.vti"), std::string::npos);
  EXPECT_TRUE(std::filesystem::exists(dir / "vtk" / "fields_000000.vti"));
#endif
}

TEST(CgCommand, PrintParametersAndHelp) {
  CommandResult r = run_cg({"--print-parameters"});
  EXPECT_EQ(r.code, 0);
  for (const char* o : {"--kernel", "--width", "--cutoff", "--grid", "--profile-bins", "--window", "--strain-window"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  r = run_cg({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: gouge cg"), std::string::npos);
}

}  // namespace
}  // namespace gouge::testing
