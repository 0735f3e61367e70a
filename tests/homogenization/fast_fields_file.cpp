// fields.h5 read back (homogenization/fields_hdf5.hpp): every field of the time
// average, the profile and each snapshot comes back bit for bit, with the grid, the
// window and the kernel; a file that is not a fields file, or lacks a field, is refused
// with a message naming the file and what is missing.
#include <gtest/gtest.h>

#include <hdf5.h>

#include <cmath>

#include "cg_helpers.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::testing {
namespace {

using namespace homogenization;

// Equal bit for bit, NaN where NaN.
void expect_same(const Fields& a, const Fields& b, const std::string& where) {
  for (std::size_t f = 0; f < field_count; ++f) {
    ASSERT_EQ(a[f].size(), b[f].size()) << where << " " << field_table[f].name;
    for (std::size_t k = 0; k < a[f].size(); ++k) {
      if (std::isnan(a[f][k]))
        EXPECT_TRUE(std::isnan(b[f][k])) << where << " " << field_table[f].name << " " << k;
      else
        EXPECT_EQ(a[f][k], b[f][k]) << where << " " << field_table[f].name << " " << k;
    }
  }
}

CoarseGrainResult two_snapshots() {
  dem::Snapshot a = random_packing(20, 10, 60, 3);
  add_neighbour_contacts(a, 20, 1.2, 1e-3, 2e-4);
  dem::Snapshot b = a;
  for (double& v : b.vx) v += 1e-3;
  b.step = 7;
  b.time = 3.5;
  b.shear_strain = 0.25;
  CoarseGrainOptions o;
  o.kernel = KernelType::lucy;
  o.width = 1.5;
  return coarse_grain({a, b}, {0, 1}, 20, 2.0, o);
}

TEST(FieldsFile, RoundTripsEveryFieldBitForBit) {
  const auto dir = fresh_directory("fields_file");
  const CoarseGrainResult r = two_snapshots();
  write_fields_file(dir / "fields.h5", r, "run.h5", "test-run", "gouge cg run.h5");
  const FieldsFile f = read_fields_file(dir / "fields.h5", true);
  EXPECT_EQ(f.source, "run.h5");
  EXPECT_EQ(f.options, "gouge cg run.h5");
  EXPECT_EQ(f.run_id, "test-run");
  EXPECT_EQ(f.kernel, "lucy");
  EXPECT_EQ(f.width, 1.5);
  EXPECT_EQ(f.density, 2.0);
  EXPECT_EQ(f.mean_radius, r.mean_radius);
  EXPECT_EQ(f.grid.nx, r.grid.nx);
  EXPECT_EQ(f.grid.ny, r.grid.ny);
  EXPECT_EQ(f.grid.y_lo, r.grid.y_lo);
  EXPECT_EQ(f.profile.n, r.profile.n);
  ASSERT_EQ(f.window.size(), 2u);
  EXPECT_EQ(f.window[1].step, 7);
  EXPECT_EQ(f.window[1].shear_strain, 0.25);
  expect_same(r.grid_mean, f.grid_mean, "mean");
  expect_same(r.profile_mean, f.profile_mean, "profile");
  ASSERT_EQ(f.grid_snapshots.size(), 2u);
  expect_same(r.grid_snapshots[1], f.grid_snapshots[1], "snapshot 1");
  expect_same(r.profile_snapshots[0], f.profile_snapshots[0], "snapshot 0 profile");
  EXPECT_TRUE(read_fields_file(dir / "fields.h5").grid_snapshots.empty()) << "snapshots only when asked for";
}

TEST(FieldsFile, RefusesAFileThatIsNotOneOrLacksAField) {
  const auto dir = fresh_directory("fields_file_bad");
  { io::create_file(dir / "other.h5").create_group("something"); }
  try {
    read_fields_file(dir / "other.h5");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("not a Gouge fields file"), std::string::npos) << e.what();
  }
  const CoarseGrainResult r = two_snapshots();
  write_fields_file(dir / "fields.h5", r, "run.h5", "test-run", "");
  {  // as written by a version without the spin profile
    const hid_t file = H5Fopen((dir / "fields.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(file, 0);
    EXPECT_GE(H5Ldelete(file, "profile/spin", H5P_DEFAULT), 0);
    H5Fclose(file);
  }
  try {
    read_fields_file(dir / "fields.h5");
    FAIL() << "no error";
  } catch (const io::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no field 'spin'"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("fields.h5"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gouge::testing
