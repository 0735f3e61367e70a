// examples/shear_cell_quick.prm at reduced size (400 disks, L = 40, shear strain 0.4):
// every output exists, is finite and consistent, and the critical-state figures agree
// with the reference of this reduced scene within their statistical tolerance.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <sstream>

#include "cli_helpers.hpp"
#include "io/hdf5_file.hpp"
#include "dem/io/run_file.hpp"
#include "dem/io/scene_prm.hpp"

namespace gouge::testing {
namespace {

// Reference of this reduced scene (measured with this engine; regenerate with the
// command in docs/testing.md when the dynamics change on purpose). The tolerance is
// statistical: the run is short, so three error bars or 0.05, whichever is larger.
constexpr double reference_mu_s = 0.304;  // ± 0.011 when measured
constexpr double reference_mu_h = 0.301;  // ± 0.025 when measured

class QuickScene : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fresh_directory("quick_scene");
    const auto scene = source_dir() / "examples" / "shear_cell_quick.prm";
    result_ =
        run_dem({scene.string(), "--output", (dir_ / "out").string(), "--set", "Cell/Number of disks=400", "--set",
                 "Cell/Cell length=40", "--set", "Protocol/Shear strain=0.4", "--set", "Output/Progress interval=0"});
  }
  static std::filesystem::path out() { return dir_ / "out"; }
  static inline std::filesystem::path dir_;
  static inline CommandResult result_;
};

TEST_F(QuickScene, Finishes) {
  ASSERT_EQ(result_.code, 0) << result_.err;
  EXPECT_NE(result_.out.find("mu_s = "), std::string::npos) << result_.out;
}

TEST_F(QuickScene, TimeSeriesHasEveryObservableFiniteAndAligned) {
  const auto f = io::open_file_read(out() / "run.h5");
  const auto ts = f.open_group("timeseries");
  std::size_t length = 0;
  for (const char* name : {"time", "shear_strain", "mu_eff", "force_tangential", "force_normal", "void_ratio", "power",
                           "heat", "kinetic_energy", "elastic_energy", "viscous_dissipation", "acoustic_emission",
                           "coordination", "sliding_fraction", "plate_top_y", "plate_bottom_y", "plate_offset_x"}) {
    ASSERT_TRUE(ts.exists(name)) << name;
    const auto v = ts.read<double>(name);
    if (length == 0) length = v.size();
    EXPECT_EQ(v.size(), length) << name;
    for (double x : v) ASSERT_TRUE(std::isfinite(x)) << name;
  }
  EXPECT_GT(length, 100u);
  for (const char* a : {"t_c", "h0", "a0"}) EXPECT_GT(ts.attribute_double(a), 0) << a;
  EXPECT_DOUBLE_EQ(ts.attribute_double("t_c"), 40 / 5e-4);
  const auto heat = ts.read<double>("heat");
  for (std::size_t i = 1; i < heat.size(); ++i) ASSERT_GE(heat[i], heat[i - 1]);
}

TEST_F(QuickScene, SummaryMatchesTheReferenceAndTheAuditCloses) {
  const auto s = io::open_file_read(out() / "run.h5").open_group("summary");
  EXPECT_EQ(s.attribute_string("status"), "finished");
  EXPECT_EQ(s.attribute_int("relaxed"), 1);
  const double mu_s = s.attribute_double("mu_s"), mu_s_err = s.attribute_double("mu_s_err");
  const double mu_h = s.attribute_double("mu_h"), mu_h_err = s.attribute_double("mu_h_err");
  EXPECT_GT(mu_s_err, 0);
  EXPECT_GT(mu_h_err, 0);
  EXPECT_NEAR(mu_s, reference_mu_s, std::max(3 * mu_s_err, 0.05));
  EXPECT_NEAR(mu_h, reference_mu_h, std::max(3 * mu_h_err, 0.05));
  EXPECT_LT(std::abs(s.attribute_double("energy_residual")), 0.01);
  EXPECT_GT(s.attribute_int("critical_state_samples"), 50);
}

TEST_F(QuickScene, SnapshotsInHdf5AndVtk) {
  const auto snaps = io::read_snapshots(out() / "run.h5", 1LL << 62);
  ASSERT_GE(snaps.size(), 4u);  // end of compression, end of relaxation, during shear, end
  for (const auto& s : snaps) {
    EXPECT_EQ(s.x.size(), s.radius.size());
    EXPECT_FALSE(s.contact_i.empty());
    EXPECT_EQ(s.contact_i.size(), s.normal_force.size());
  }
  EXPECT_EQ(snaps.back().stage, 2);
  EXPECT_GE(snaps.back().shear_strain, 0.4);
#ifdef GOUGE_WITH_VTK
  std::ifstream pvd(out() / "snapshots.pvd");
  std::stringstream text;
  text << pvd.rdbuf();
  std::size_t listed = 0;
  for (std::size_t at = text.str().find("<DataSet"); at != std::string::npos; at = text.str().find("<DataSet", at + 1))
    ++listed;
  EXPECT_EQ(listed, snaps.size());
  EXPECT_TRUE(std::filesystem::exists(out() / "vtk" / "snapshot_000000.vtp"));
#endif
}

TEST_F(QuickScene, UsedParametersReproduceTheScene) {
  const auto used = io::read_scene(out() / "used_parameters.prm");
  EXPECT_EQ(used.scene.cell.disk_count, 400);
  EXPECT_EQ(used.scene.loading.shear_velocity, 5e-4);
  EXPECT_EQ(used.scene.protocol.shear_strain, 0.4);
}

}  // namespace
}  // namespace gouge::testing
