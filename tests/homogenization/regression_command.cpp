// `gouge cg` on the shared DEM run: every output exists with the documented layout
// (docs/data-format-cg.md), is finite where material is, and is consistent.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cg_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/fields.hpp"
#include "homogenization/fields_hdf5.hpp"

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

// --fields end to end: the file, the CSV and the .vti hold the selection only, and
// its values are those of the run with every field, bit for bit; with contacts read
// (stress) and without (kinematics and spin: the run file's disks only).
TEST(CgCommand, FieldsWritesOnlyTheSelectionWithTheFullRunsValues) {
  const auto all_dir = fresh_directory("command_all");
  const std::vector<std::string> common = {shared_run().file.string(), "--grid", "80x40", "--bootstrap", "50"};
  std::vector<std::string> all = common;
  all.insert(all.end(), {"--output", all_dir.string()});
  const CommandResult a = run_cg(all);
  ASSERT_EQ(a.code, 0) << a.err;
  const homogenization::FieldsFile fa = homogenization::read_fields_file(all_dir / "fields.h5", true);
  EXPECT_EQ(fa.fields, homogenization::all_fields());
  const auto same = [](const std::vector<double>& x, const std::vector<double>& y, const std::string& where) {
    ASSERT_EQ(x.size(), y.size()) << where;
    for (std::size_t k = 0; k < x.size(); ++k)
      EXPECT_TRUE(x[k] == y[k] || (std::isnan(x[k]) && std::isnan(y[k]))) << where << " " << k;
  };
  for (const std::string list : {"velocity_x,strain_rate_xy,stress", "kinematics,spin"}) {
    SCOPED_TRACE(list);
    EXPECT_EQ(homogenization::needs_contacts(homogenization::parse_field_list(list)), list.find("stress") != list.npos);
    const auto part_dir = fresh_directory("command_part");
    std::vector<std::string> part = common;
    part.insert(part.end(), {"--fields", list, "--output", part_dir.string()});
    const CommandResult p = run_cg(part);
    ASSERT_EQ(p.code, 0) << p.err;
    const homogenization::FieldsFile fp = homogenization::read_fields_file(part_dir / "fields.h5", true);
    const homogenization::FieldSet selected = homogenization::parse_field_list(list);
    EXPECT_EQ(fp.fields, selected);
    ASSERT_TRUE(fp.has_profile_noise);
    ASSERT_EQ(fp.grid_snapshots.size(), fa.grid_snapshots.size());
    for (std::size_t f = 0; f < homogenization::field_count; ++f) {
      const std::string name(field_table[f].name);
      if (!selected[f]) {
        EXPECT_TRUE(fp.profile_mean[f].empty()) << name;
        continue;
      }
      same(fa.grid_mean[f], fp.grid_mean[f], "mean " + name);
      same(fa.profile_mean[f], fp.profile_mean[f], "profile " + name);
      same(fa.profile_noise.standard_error[f], fp.profile_noise.standard_error[f], "profile_error " + name);
      same(fa.grid_snapshots.back()[f], fp.grid_snapshots.back()[f], "last snapshot " + name);
    }

    std::ifstream csv(part_dir / "profiles.csv");
    std::string header;
    std::getline(csv, header);
    EXPECT_EQ(header, "y," + homogenization::field_list(selected));
#ifdef GOUGE_WITH_VTK
    std::ifstream vti(part_dir / "fields_mean.vti");
    std::stringstream text;
    text << vti.rdbuf();
    EXPECT_NE(text.str().find("Name=\"velocity_x\""), std::string::npos);
    EXPECT_EQ(text.str().find("Name=\"cosserat_rotation\""), std::string::npos);
#endif
  }
}

TEST(CgCommand, PrintParametersAndHelp) {
  CommandResult r = run_cg({"--print-parameters"});
  EXPECT_EQ(r.code, 0);
  for (const char* o :
       {"--kernel", "--width", "--cutoff", "--grid", "--profile-bins", "--window", "--strain-window", "--fields"})
    EXPECT_NE(r.out.find(o), std::string::npos) << o;
  r = run_cg({"--help"});
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("usage: gouge cg"), std::string::npos);
}

}  // namespace
}  // namespace gouge::testing
