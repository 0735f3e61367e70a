// Checkpoint/restart and the unstable-run path of `gouge dem`.
#include <gtest/gtest.h>

#include <sstream>
#include <hdf5.h>

#include "cli_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "dem/io/run_file.hpp"

namespace gouge::testing {
namespace {

const std::vector<std::string> small_cell = small_cell_arguments("40");

std::vector<std::string> with(std::vector<std::string> a, const std::vector<std::string>& b) {
  a.insert(a.end(), b.begin(), b.end());
  return a;
}

// Interrupted twice (in the preparation and in the shear, the middle part on two
// threads), the resumed run is the uninterrupted one bit for bit; with the dissipation
// budget on, its columns too (its totals and the sampled estimator's memory are in the
// checkpoint).
void expect_resume_bit_identical(const std::string& name, const std::vector<std::string>& extra,
                                 std::filesystem::path* split_run = nullptr) {
  const auto dir = fresh_directory(name);
  const std::vector<std::string> small_cell = with(gouge::testing::small_cell, extra);
  const auto scene = write_scene(dir, "");
  const auto whole = dir / "whole", split = dir / "split";
  if (split_run) *split_run = split / "run.h5";
  const auto a = run_dem(with({scene.string(), "--output", whole.string()}, small_cell));
  ASSERT_EQ(a.code, 0) << a.err;
  const io::Checkpoint end_a = io::read_checkpoint(whole / "checkpoint.h5");
  ASSERT_EQ(end_a.protocol.stage, dem::Stage::finished);

  // Interrupt in the preparation and again in the shear stage.
  const std::int64_t total = end_a.cell.totals.steps;
  const auto b1 = run_dem(
      with({scene.string(), "--output", split.string(), "--stop-after-steps", std::to_string(total / 3)}, small_cell));
  ASSERT_EQ(b1.code, 0) << b1.err;
  // The middle part on two threads: the result does not depend on the count.
  const auto b2 = run_dem(with({scene.string(), "--output", split.string(), "--resume", "--threads", "2",
                                "--stop-after-steps", std::to_string(total / 2)},
                               small_cell));
  ASSERT_EQ(b2.code, 0) << b2.err;
  EXPECT_NE(b2.out.find("resuming"), std::string::npos);
  const auto b3 = run_dem(with({scene.string(), "--output", split.string(), "--resume"}, small_cell));
  ASSERT_EQ(b3.code, 0) << b3.err;
  const io::Checkpoint end_b = io::read_checkpoint(split / "checkpoint.h5");

  EXPECT_EQ(end_b.cell.totals.steps, total);
  EXPECT_EQ(end_b.cell.particles.x, end_a.cell.particles.x);
  EXPECT_EQ(end_b.cell.particles.y, end_a.cell.particles.y);
  EXPECT_EQ(end_b.cell.particles.vx, end_a.cell.particles.vx);
  EXPECT_EQ(end_b.cell.particles.spin, end_a.cell.particles.spin);
  EXPECT_EQ(end_b.cell.list.history, end_a.cell.list.history);
  EXPECT_EQ(end_b.cell.list.skin, end_a.cell.list.skin);  // the adaptive skin goes on as it was
  EXPECT_EQ(end_b.cell.list.builds, end_a.cell.list.builds);
  EXPECT_EQ(end_b.cell.totals.frictional_dissipation, end_a.cell.totals.frictional_dissipation);
  const auto sa = io::read_time_series(whole / "run.h5"), sb = io::read_time_series(split / "run.h5");
  ASSERT_EQ(sa.size(), sb.size());
  for (std::size_t i = 0; i < sa.size(); ++i)
    for (const auto& f : dem::series_fields) ASSERT_EQ(sa[i].*(f.member), sb[i].*(f.member)) << f.name << " row " << i;
  EXPECT_EQ(io::read_snapshots(whole / "run.h5", total).size(), io::read_snapshots(split / "run.h5", total).size());
}

TEST(Resume, ResumedRunIsBitIdenticalToTheUninterruptedOne) { expect_resume_bit_identical("resume", {}); }

TEST(Resume, ResumedRunWithTheDissipationBudgetIsBitIdentical) {
  std::filesystem::path run;
  expect_resume_bit_identical("resume_budget", {"--set", "Output/Dissipation budget=true"}, &run);
  const auto sa = io::read_time_series(run);
  ASSERT_FALSE(sa.empty());
  EXPECT_GT(sa.back().budget_friction_free_free, 0.0);  // the columns are there and measured
}

// Across the elastic probe: interrupted in its first ramp and again in its pressure
// hold, the resumed run is the uninterrupted one bit for bit, /probe included.
TEST(Resume, ResumedAcrossTheElasticProbeIsBitIdentical) {
  const auto dir = fresh_directory("resume_probe");
  const auto scene = write_scene(dir, "");
  const auto whole = dir / "whole", split = dir / "split";
  const auto probe = with(small_cell, {"--set", "Protocol/Elastic probe=true", "--set", "Protocol/Probe time=100",
                                       "--set", "Protocol/Shear strain=0.01"});
  const auto a = run_dem(with({scene.string(), "--output", whole.string()}, probe));
  ASSERT_EQ(a.code, 0) << a.err;
  EXPECT_NE(a.out.find("elastic probe"), std::string::npos) << a.out;
  const io::Checkpoint end_a = io::read_checkpoint(whole / "checkpoint.h5");
  ASSERT_EQ(end_a.protocol.stage, dem::Stage::finished);
  ASSERT_TRUE(end_a.protocol.probe.measured);
  const std::int64_t start = end_a.protocol.probe_start_step, total = end_a.cell.totals.steps;
  const std::int64_t phase = 2000;  // Probe time / Time step (the phase: 128 samples of 16 steps)
  ASSERT_GT(start, 0);

  const auto b1 = run_dem(with(
      {scene.string(), "--output", split.string(), "--stop-after-steps", std::to_string(start + phase + phase / 3)},
      probe));
  ASSERT_EQ(b1.code, 0) << b1.err;
  EXPECT_EQ(io::read_checkpoint(split / "checkpoint.h5").protocol.stage, dem::Stage::probe);
  const auto b2 = run_dem(
      with({scene.string(), "--output", split.string(), "--resume", "--stop-after-steps", std::to_string(5 * phase)},
           probe));
  ASSERT_EQ(b2.code, 0) << b2.err;
  EXPECT_EQ(io::read_checkpoint(split / "checkpoint.h5").protocol.stage, dem::Stage::probe);
  const auto b3 = run_dem(with({scene.string(), "--output", split.string(), "--resume"}, probe));
  ASSERT_EQ(b3.code, 0) << b3.err;
  const io::Checkpoint end_b = io::read_checkpoint(split / "checkpoint.h5");
  EXPECT_EQ(end_b.cell.totals.steps, total);
  EXPECT_EQ(end_b.cell.particles.x, end_a.cell.particles.x);
  EXPECT_EQ(end_b.cell.particles.vx, end_a.cell.particles.vx);
  EXPECT_EQ(end_b.cell.list.history, end_a.cell.list.history);
  EXPECT_EQ(end_b.cell.totals.drive_work, end_a.cell.totals.drive_work);
  const auto sa = io::read_time_series(whole / "run.h5"), sb = io::read_time_series(split / "run.h5");
  ASSERT_EQ(sa.size(), sb.size());
  std::size_t probe_rows = 0;
  for (std::size_t i = 0; i < sa.size(); ++i) {
    probe_rows += sa[i].stage == 4 ? 1 : 0;
    for (const auto& f : dem::series_fields) ASSERT_EQ(sa[i].*(f.member), sb[i].*(f.member)) << f.name << " row " << i;
  }
  EXPECT_EQ(probe_rows, 9u * 128u);
  const auto fa = io::open_file_read(whole / "run.h5"), fb = io::open_file_read(split / "run.h5");
  const auto pa = fa.open_group("probe"), pb = fb.open_group("probe");
  for (const char* name : {"shear_modulus", "shear_modulus_err", "constrained_modulus", "constrained_modulus_err",
                           "poisson_ratio", "poisson_ratio_err", "shear_strain", "pressure_step", "gap", "pressure",
                           "hysteresis", "void_ratio_change", "coordination_change"})
    EXPECT_EQ(pa.attribute_double(name), pb.attribute_double(name)) << name;
  EXPECT_EQ(pa.attribute_double("shear_strain"), 3e-5);  // the default
  EXPECT_EQ(pa.attribute_double("pressure_step"), 0.02);
}

// Without the probe run.h5 has no /probe group.
TEST(Resume, NoProbeGroupWithoutTheProbe) {
  const auto dir = fresh_directory("no_probe");
  const auto scene = write_scene(dir, "");
  const auto out = dir / "out";
  ASSERT_EQ(run_dem(with({scene.string(), "--output", out.string(), "--stop-after-steps", "100"}, small_cell)).code, 0);
  EXPECT_FALSE(io::open_file_read(out / "run.h5").exists("probe"));
}

TEST(Resume, RefusesAChangedScene) {
  const auto dir = fresh_directory("resume_changed");
  const auto scene = write_scene(dir, "");
  const auto out = dir / "out";
  ASSERT_EQ(run_dem(with({scene.string(), "--output", out.string(), "--stop-after-steps", "100"}, small_cell)).code, 0);
  const auto r =
      run_dem(with({scene.string(), "--output", out.string(), "--resume", "--set", "Material/Friction coefficient=0.3"},
                   small_cell));
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find("Friction coefficient"), std::string::npos) << r.err;
}

// A checkpoint written before an entry existed (here the rolling-resistance entries:
// its parameter text lacks them, and its history is the old 'tangential_displacement'
// dataset) resumes: the missing entries take their defaults, which are the old
// behaviour. A changed value is still refused.
TEST(Resume, ResumesACheckpointFromBeforeNewParametersExisted) {
  const auto dir = fresh_directory("resume_old");
  const auto scene = write_scene(dir, "");
  const auto out = dir / "out";
  ASSERT_EQ(run_dem(with({scene.string(), "--output", out.string(), "--stop-after-steps", "300"}, small_cell)).code, 0);
  {
    const hid_t id = H5Fopen((out / "checkpoint.h5").c_str(), H5F_ACC_RDWR, H5P_DEFAULT);
    ASSERT_GE(id, 0);
    const io::Hdf5Object file(id, H5Fclose, "checkpoint.h5");
    std::istringstream in(file.attribute_string("parameters"));
    std::string line, old_text;
    while (std::getline(in, line))
      if (line.find("Rolling") == std::string::npos) old_text += line + "\n";
    ASSERT_NE(old_text, file.attribute_string("parameters")) << "the test must remove entries";
    file.set_attribute("parameters", old_text);
    ASSERT_GE(H5Lmove(id, "cell/list/history", id, "cell/list/tangential_displacement", H5P_DEFAULT, H5P_DEFAULT), 0);
    H5Adelete_by_name(id, "cell/list", "history_size", H5P_DEFAULT);
  }
  const auto r =
      run_dem(with({scene.string(), "--output", out.string(), "--resume", "--stop-after-steps", "100"}, small_cell));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_NE(r.out.find("resuming"), std::string::npos) << r.out;
  const auto changed = run_dem(with(
      {scene.string(), "--output", out.string(), "--resume", "--set", "Material/Rolling friction=0.1"}, small_cell));
  EXPECT_EQ(changed.code, 2);
  EXPECT_NE(changed.err.find("Rolling friction"), std::string::npos) << changed.err;
}

TEST(Resume, InterruptedCheckpointWriteLeavesThePreviousOneUsable) {
  const auto dir = fresh_directory("resume_interrupted");
  const auto scene = write_scene(dir, "");
  const auto out = dir / "out";
  ASSERT_EQ(run_dem(with({scene.string(), "--output", out.string(), "--stop-after-steps", "2000"}, small_cell)).code,
            0);
  const std::int64_t step = io::read_checkpoint(out / "checkpoint.h5").cell.totals.steps;
  // A later checkpoint dies half way through its write.
  EXPECT_THROW(io::write_atomically(out / "checkpoint.h5",
                                    [](const std::filesystem::path& tmp) {
                                      io::create_file(tmp).create_group("cell/particles");
                                      throw std::runtime_error("killed");
                                    }),
               std::runtime_error);
  EXPECT_EQ(io::read_checkpoint(out / "checkpoint.h5").cell.totals.steps, step);
  const auto r =
      run_dem(with({scene.string(), "--output", out.string(), "--resume", "--stop-after-steps", "10"}, small_cell));
  EXPECT_EQ(r.code, 0) << r.err;
  EXPECT_EQ(io::read_checkpoint(out / "checkpoint.h5").cell.totals.steps, step + 10);
}

TEST(Unstable, OverloadedCellStopsWithADiagnosisAndKeepsItsData) {
  const auto dir = fresh_directory("unstable");
  const auto scene = write_scene(dir, "");
  const auto out = dir / "out";
  // A pressure 300 times the paper's squeezes the soft contacts beyond the overlap limit.
  const auto r = run_dem(with({scene.string(), "--output", out.string(), "--set", "Loading/Pressure=0.3"}, small_cell));
  EXPECT_EQ(r.code, 3);
  EXPECT_NE(r.err.find("unstable"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("Maximum overlap fraction"), std::string::npos) << r.err;
  const auto f = io::open_file_read(out / "run.h5");
  EXPECT_EQ(f.open_group("summary").attribute_string("status").rfind("unstable: ", 0), 0u);
  const auto series = io::read_time_series(out / "run.h5");
  ASSERT_FALSE(series.empty());
  for (const auto& s : series) EXPECT_TRUE(std::isfinite(s.kinetic_energy));
  EXPECT_TRUE(std::filesystem::exists(out / "checkpoint_unstable.h5"));
  EXPECT_NO_THROW(io::read_checkpoint(out / "checkpoint_unstable.h5"));
}

// A time step of 1/4 of a contact duration runs (validation allows up to 1/3.1 here) but
// creates 8 % of the plate work (measured: docs/accuracy.md); the audit must not let
// that pass as finished. At 1/10 the same cell closes the audit to 1e-3.
TEST(Unreliable, OpenEnergyAuditEndsUnreliableWithExit3) {
  const auto dir = fresh_directory("unreliable");
  const auto scene = write_scene(dir, "");
  const std::vector<std::string> cell = {"--set", "Cell/Number of disks=400",
                                         "--set", "Cell/Cell length=40",
                                         "--set", "Protocol/Shear strain=0.5",
                                         "--set", "Output/Progress interval=0",
                                         "--set", "Output/Snapshots per unit strain=0.001"};
  const auto coarse = dir / "coarse", fine = dir / "fine";
  const auto r =
      run_dem(with({scene.string(), "--output", coarse.string(), "--set", "Integration/Time step=0.98"}, cell));
  EXPECT_EQ(r.code, 3) << r.out << r.err;
  EXPECT_NE(r.out.find("warning: 'Time step' = 0.98 is 1/4.0"), std::string::npos) << r.out;
  EXPECT_NE(r.err.find("the energy audit does not close"), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("created energy"), std::string::npos) << r.err;
  const auto s = io::open_file_read(coarse / "run.h5").open_group("summary");
  EXPECT_EQ(s.attribute_string("status").rfind("unreliable: ", 0), 0u);
  EXPECT_LT(s.attribute_double("energy_residual"), -0.01);
  EXPECT_TRUE(std::isfinite(s.attribute_double("mu_s")));  // kept, for the user to see
  EXPECT_NO_THROW(io::read_checkpoint(coarse / "checkpoint.h5"));

  const auto ok =
      run_dem(with({scene.string(), "--output", fine.string(), "--set", "Integration/Time step=0.39"}, cell));
  EXPECT_EQ(ok.code, 0) << ok.err;
  EXPECT_EQ(ok.out.find("warning: 'Time step'"), std::string::npos) << ok.out;
  EXPECT_EQ(io::open_file_read(fine / "run.h5").open_group("summary").attribute_string("status"), "finished");
}

}  // namespace
}  // namespace gouge::testing
