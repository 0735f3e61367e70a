// Rolling resistance between the two limits the paper compares (issue: "μ_r → large
// approaches the non-rotating μ_s"): on the reduced quick scene (400 disks, L = 40,
// shear strain 0.4), disks whose rolling is locked by a large μ_r and a stiff rolling
// spring shear like non-rotating disks, within the runs' statistical errors, and far
// from free rotating disks. Measured: rotating 0.283 ± 0.013, μ_r = 10 with β = 300
// 0.775 ± 0.031, non-rotating 0.798 ± 0.032. With the default β = 1 the rolling spring
// is soft and μ_s stays near 0.46 even at μ_r = 10: locking needs stiffness, not only a
// high limit (docs/physics.md, "Rolling resistance").
#include <gtest/gtest.h>

#include <cmath>

#include "cli_helpers.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::testing {
namespace {

struct CriticalState {
  double mu_s = 0, error = 0, residual = 0;
};

CriticalState run(const std::string& name, const std::vector<std::string>& overrides) {
  const auto dir = fresh_directory("rolling_" + name);
  std::vector<std::string> args{(source_dir() / "examples" / "shear_cell_quick.prm").string(),
                                "--output",
                                (dir / "out").string(),
                                "--set",
                                "Cell/Number of disks=400",
                                "--set",
                                "Cell/Cell length=40",
                                "--set",
                                "Protocol/Shear strain=0.4",
                                "--set",
                                "Output/VTK=false",
                                "--set",
                                "Output/Progress interval=0"};
  for (const std::string& o : overrides) {
    args.push_back("--set");
    args.push_back(o);
  }
  const CommandResult r = run_dem(args);
  EXPECT_EQ(r.code, 0) << r.err;
  const auto s = io::open_file_read(dir / "out" / "run.h5").open_group("summary");
  return {s.attribute_double("mu_s"), s.attribute_double("mu_s_err"), s.attribute_double("energy_residual")};
}

TEST(RollingResistance, LockedRollingShearsLikeNonRotatingDisks) {
  const CriticalState rotating = run("rotating", {});
  const CriticalState locked = run("locked", {"Material/Rolling friction=10", "Material/Rolling stiffness=300"});
  const CriticalState fixed = run("non_rotating", {"Material/Rotation=false"});
  const double combined = std::hypot(locked.error, fixed.error);
  EXPECT_NEAR(locked.mu_s, fixed.mu_s, 3 * combined) << "locked " << locked.mu_s << ", non-rotating " << fixed.mu_s;
  EXPECT_GT(locked.mu_s - rotating.mu_s, 10 * std::hypot(locked.error, rotating.error))
      << "locked " << locked.mu_s << ", rotating " << rotating.mu_s;
  EXPECT_LT(std::abs(locked.residual), 1e-3) << "the energy audit of the locked run";
}

}  // namespace
}  // namespace gouge::testing
