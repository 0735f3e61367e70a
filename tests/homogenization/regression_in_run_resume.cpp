// The in-run fields survive a checkpoint bit for bit: a run stopped inside their window,
// written to checkpoint.h5 (its own group, homogenization/in_run_fields_hdf5.hpp) and
// resumed from the file, ends with every kernel sum, count and batch equal to those of
// the run without the stop. The quick scene reduced: 400 disks, L = 40, strain 0.3.
#include <gtest/gtest.h>

#include <filesystem>

#include "dem/io/run_file.hpp"
#include "homogenization/in_run_fields.hpp"
#include "homogenization/in_run_fields_hdf5.hpp"

namespace gouge {
namespace {

dem::SceneParameters scene() {
  dem::SceneParameters s;
  s.cell.disk_count = 400;
  s.cell.length = 40;
  s.loading.shear_velocity = 5e-4;
  s.protocol.preparation_viscosity = 0.01;
  s.protocol.relaxation_kinetic_energy = 1e-10;
  s.protocol.relaxation_max_time = 50000;
  s.protocol.shear_strain = 0.3;
  s.output.samples_per_strain = 1000;
  s.output.in_run.enabled = true;
  s.output.in_run.interval = 1000;
  s.output.in_run.start_fraction = 0.2;
  s.output.in_run.batches = 8;
  return s;
}

void expect_same(const homogenization::FieldSums& a, const homogenization::FieldSums& b, const char* what) {
  ASSERT_EQ(a.value.size(), b.value.size()) << what;
  for (std::size_t k = 0; k < a.value.size(); ++k) ASSERT_EQ(a.value[k], b.value[k]) << what << " slot " << k;
}

TEST(InRunFieldsResume, CheckpointContinuesBitForBit) {
  const dem::SceneParameters sc = scene();
  const auto options = homogenization::in_run_field_options(sc);
  const auto until = [](dem::Protocol& p, double strain) {
    while (!p.finished() && !(p.stage() == dem::Stage::shear && p.cell().state().totals.shear_strain >= strain))
      p.advance(1000);
  };
  homogenization::InRunFields whole(options, sc.cell.length, sc.material.density);
  dem::Protocol a(sc);
  a.set_shear_observer(sc.output.in_run.interval, [&](const dem::Snapshot& s) { whole.add(s); });

  homogenization::InRunFields first(options, sc.cell.length, sc.material.density);
  dem::Protocol b(sc);
  b.set_shear_observer(sc.output.in_run.interval, [&](const dem::Snapshot& s) { first.add(s); });
  until(b, 0.17);  // inside the window's third batch
  ASSERT_GT(first.samples(), 0);
  const auto dir = std::filesystem::temp_directory_path() / "gouge_in_run_resume";
  std::filesystem::create_directories(dir);
  const auto file = dir / "checkpoint.h5";
  io::write_checkpoint(file, "", b, "test", [&](const io::Hdf5Object& f) {
    homogenization::write_in_run_state(f.create_group(homogenization::in_run_state_group), first.state());
  });
  io::Checkpoint c = io::read_checkpoint(file);
  const io::Hdf5Object f = io::open_file_read(file);
  homogenization::InRunFields resumed(options, sc.cell.length, sc.material.density,
                                      homogenization::read_in_run_state(f.open_group(homogenization::in_run_state_group)));
  dem::Protocol r(sc, std::move(c.cell), std::move(c.protocol), std::move(c.series));
  r.set_shear_observer(sc.output.in_run.interval, [&](const dem::Snapshot& s) { resumed.add(s); });
  until(a, 1e9);
  until(r, 1e9);

  const auto &x = whole.state(), &y = resumed.state();
  EXPECT_EQ(x.samples, y.samples);
  EXPECT_EQ(x.grid_samples, y.grid_samples);
  EXPECT_EQ(x.batch_counts, y.batch_counts);
  EXPECT_EQ(x.batch_samples, y.batch_samples);
  EXPECT_EQ(x.batch_strain, y.batch_strain);
  expect_same(x.grid_total, y.grid_total, "grid");
  expect_same(x.profile_total, y.profile_total, "profile");
  ASSERT_EQ(x.batch_profiles.size(), y.batch_profiles.size());
  for (std::size_t k = 0; k < x.batch_profiles.size(); ++k) expect_same(x.batch_profiles[k], y.batch_profiles[k], "batch");
  EXPECT_GE(x.batch_profiles.size(), 6u);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace gouge
