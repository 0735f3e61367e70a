// A load step that cannot converge: cuts are exhausted, the run stops with a
// message and fe.h5 holds the last converged state.
#include "continuum/fe_hdf5.hpp"
#include "continuum/shear_layer.hpp"
#include "plastic_layer.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cstdio>
#include <filesystem>

using namespace gouge::continuum;

TEST(LoadStepFailure, StopsWithLastConvergedStateWritten) {
  auto p = plastic_layer();
  p.max_newton_iterations = 1;  // a plastic step needs more than one Newton iteration
  p.max_cuts = 2;
  p.output_directory = "load_step_failure_out";
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(true, "test");
  EXPECT_FALSE(s.completed);
  EXPECT_NE(s.message.find("did not converge after 2 step cuts"), std::string::npos) << s.message;
  EXPECT_EQ(s.total_cuts, 3u);            // the first try and two cuts
  ASSERT_EQ(layer.history().size(), 1u);  // the pressure step only
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0) {
    const std::string file = p.output_directory + "/fe.h5";
    ASSERT_TRUE(std::filesystem::exists(file));
    EXPECT_FALSE(std::filesystem::exists(file + ".partial"));  // renamed over fe.h5
    EXPECT_EQ(read_fe_status(file).rfind("stopped: load step from top displacement 0", 0), 0u) << read_fe_status(file);
    const auto ux = read_fe_load_steps(file, "top_displacement_x");
    ASSERT_EQ(ux.size(), 1u);
    EXPECT_EQ(ux[0], 0.0);
    // The written state is the converged pressure step: force_y = -p0 L.
    EXPECT_NEAR(read_fe_load_steps(file, "force_y")[0], -p.normal_pressure * p.length, 1e-12);
    // The whole file through the reader of gouge_continuum_core.
    const FeFileContent c = read_fe_file(file);
    EXPECT_EQ(c.parameters, "test");
    EXPECT_FALSE(c.completed);
    EXPECT_EQ(c.status, read_fe_status(file));
    EXPECT_EQ(c.length, p.length);
    EXPECT_EQ(c.normal_pressure, p.normal_pressure);
    ASSERT_EQ(c.steps.size(), 1u);
    ASSERT_EQ(c.profiles.size(), 1u);
    EXPECT_EQ(c.profiles[0].y.size(), 8u * 3u);  // 8 Q2 rows, 3 Gauss levels each
    for (const auto& info : profile_table)
      EXPECT_EQ(c.profiles[0][info.id].size(), c.profiles[0].y.size()) << info.name;
    // Under p0 alone the layer carries sigma_yy = -p0 at every level.
    for (const double s : c.profiles[0][Profile::stress_yy]) EXPECT_NEAR(s, -p.normal_pressure, 1e-9);
  }
}

TEST(LoadStepFailure, CutStepsRecoverWhenNewtonNeedsSmallerSteps) {
  // Few Newton iterations allowed and large steps into the plastic range: the
  // steps are cut and the run completes. Free rotation at the plates: the
  // layer shears homogeneously, and at the critical state (beta = 0, steady
  // simple shear: no plastic normal strain rates, so s_xx = s_yy = s_zz = 0
  // and p = p0) the plate friction is exactly mu = sin(30 deg) (docs, Eq. (P9)).
  auto p = plastic_layer();
  p.rotation_fixed = false;
  p.max_newton_iterations = 4;
  p.final_top_displacement = 0.2;
  p.load_steps = 4;
  p.max_cuts = 10;
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  EXPECT_TRUE(s.completed) << s.message;
  EXPECT_GT(s.total_cuts, 0u);
  EXPECT_NEAR(-layer.history().back().force_x / layer.history().back().force_y, 0.5, 1e-6);
}

TEST(GlobalJacobian, EqualsFiniteDifferenceOfTheResidual) {
  // J v against central differences of the assembled residual (the KINSOL
  // Newton step relies on it): elastic, then at a converged hardening plastic state.
  auto p = plastic_layer();
  p.elasticity.poisson_ratio = 0.4;  // the K0 pressure step stays elastic
  p.plasticity_enabled = false;
  {
    ShearLayer layer(p, MPI_COMM_WORLD);
    EXPECT_LT(layer.jacobian_check(0.001, 1e-6), 1e-8);
  }
  p.plasticity_enabled = true;
  p.plasticity.friction_hardening = 5.0;
  p.plasticity.dilatancy_coefficient = 0.1;
  p.final_top_displacement = 0.01;
  p.load_steps = 4;
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  EXPECT_GT(layer.profiles().get("plastic_strain")[layer.profiles().y.size() / 2], 0.0);
  // At the predictor of the next step (the state Newton starts from).
  EXPECT_LT(layer.jacobian_check(0.0125, 1e-8), 1e-5);
}
