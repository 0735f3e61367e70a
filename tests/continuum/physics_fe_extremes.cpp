// The FE shear layer at the extremes of its parameters (docs/continuum.md,
// "Stability at the extremes"): each case finishes with finite fields, is
// refused by validate() naming the entry, its value and the range, warns, or
// stops with the last converged state written and a message naming the step,
// the cut level and the residual. Never a hang, never NaN in fe.h5.
#include "continuum/fe_hdf5.hpp"
#include "continuum/shear_layer.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "plastic_layer.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

using namespace gouge::continuum;

namespace {
bool root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

// Every profile of every record is finite.
void expect_finite(const ShearLayer& layer) {
  for (const auto& prof : layer.profile_history())
    for (const auto& info : profile_table)
      for (const double v : prof[info.id]) ASSERT_TRUE(std::isfinite(v)) << info.name;
  for (const auto& r : layer.history()) ASSERT_TRUE(std::isfinite(r.force_x) && std::isfinite(r.force_y));
}

// The message of the InputError validate() throws, empty when it accepts.
std::string refusal(const ShearLayerParameters& p) {
  try {
    p.validate();
  } catch (const gouge::io::InputError& e) {
    return e.what();
  }
  return "";
}

double friction(const ShearLayer& layer) { return -layer.history().back().force_x / layer.history().back().force_y; }
}  // namespace

TEST(FeExtremes, SingularTangentIsCutNotAHang) {
  // The scene of the measured hang (p0/G = 0.33, perfectly plastic, psi = 0)
  // at the size that still hung: 2 x 16 Q2 cells, its first shear step of
  // 181.68/51. MUMPS returns an infinite Newton step from the K0 state;
  // KINSOL's line search, whose smallest step is step tolerance / |step| = 0,
  // then never ended. Before the fix: killed after 20 s here (the full
  // 51-step scene after more than 1 h); after: about 0.1 s, the step is cut.
  ShearLayerParameters p;
  p.length = 80.0;
  p.height = 90.81;
  p.cells_x = 2;
  p.cells_y = 16;
  p.elasticity = {0.002993, 0.25, 0.002993, 2.954};
  p.plasticity_enabled = true;
  p.plasticity.friction_coefficient = p.plasticity.residual_friction_coefficient = std::sin(22.59 * M_PI / 180.0);
  p.normal_pressure = 0.001;
  p.top_velocity = 0.001;
  p.final_top_displacement = 181.68 / 51.0;
  p.load_steps = 1;
  p.vtu_interval = 0;
  ASSERT_EQ(refusal(p), "");
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  EXPECT_GT(s.total_cuts, 0u);  // the singular step was cut, not iterated on
  expect_finite(layer);
  EXPECT_GT(friction(layer), 0.0);
  EXPECT_LT(friction(layer), 1.0);
}

TEST(FeExtremes, NearlyIncompressibleIsHandledUpToTheLimitAndRefusedBeyond) {
  auto p = plastic_layer();
  p.elasticity.poisson_ratio = 0.499;
  ShearLayer reference(p, MPI_COMM_WORLD);
  ASSERT_TRUE(reference.run(false).completed);
  p.elasticity.poisson_ratio = max_poisson_ratio;  // K/G = 5000
  ASSERT_EQ(refusal(p), "");
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  expect_finite(layer);
  // No locking: nu = 0.4999 gives the friction of nu = 0.499 (measured 1e-5 apart).
  EXPECT_NEAR(friction(layer), friction(reference), 1e-4 * friction(reference));
  p.elasticity.poisson_ratio = 0.49995;
  const std::string m = refusal(p);
  EXPECT_NE(m.find("'Material/Poisson ratio' = 0.49995"), std::string::npos) << m;
  EXPECT_NE(m.find("(-1, 0.4999]"), std::string::npos) << m;
}

TEST(FeExtremes, VanishingCouplingModulusGivesTheClassicalLayer) {
  // G_c = 1e-8 G: tau = G delta / H (docs, section 3, limit G_c -> 0).
  auto p = plastic_layer();
  p.plasticity_enabled = false;
  p.elasticity.coupling_modulus = 1e-8 * p.elasticity.shear_modulus;
  ShearLayer elastic(p, MPI_COMM_WORLD);
  ASSERT_TRUE(elastic.run(false).completed);
  expect_finite(elastic);
  const double tau = p.elasticity.shear_modulus * p.final_top_displacement / p.height;
  EXPECT_NEAR(elastic.history().back().force_x, tau * p.length, 1e-6 * tau * p.length);
  // Plastic: accepted (G_c > 0) and completes at the friction sin(30 deg)
  // of the free-rotation closed form: with G_c -> 0 the fixed plate rotation
  // no longer constrains the layer.
  p.plasticity_enabled = true;
  ShearLayer plastic(p, MPI_COMM_WORLD);
  const auto s = plastic.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  expect_finite(plastic);
  EXPECT_NEAR(friction(plastic), 0.5, 0.01);
}

TEST(FeExtremes, InternalLengthBelowTheElementWarnsOfMeshDependence) {
  auto p = plastic_layer();
  p.elasticity.internal_length = 1e-3 * p.cell_height();
  const auto w = p.warnings();
  ASSERT_EQ(w.size(), 2u);  // and the resolution warning
  EXPECT_NE(w[0].find("is below the element size h = 0.125: a shear band will be mesh dependent"), std::string::npos)
      << w[0];
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  expect_finite(layer);
  // At l = h no such warning (the resolution warning remains).
  p.elasticity.internal_length = p.cell_height();
  for (const auto& x : p.warnings()) EXPECT_EQ(x.find("mesh dependent"), std::string::npos) << x;
}

TEST(FeExtremes, StrongSofteningStopsWithStepCutLevelAndResidual) {
  auto p = plastic_layer();
  p.plasticity.friction_hardening = -1e4;
  p.imperfection_amplitude = 0.1;
  p.load_steps = 10;
  p.max_cuts = 3;
  p.output_directory = "fe_extremes_softening_out";
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(true, "test");
  ASSERT_FALSE(s.completed);
  EXPECT_NE(s.message.find("did not converge after 3 step cuts"), std::string::npos) << s.message;
  EXPECT_NE(s.message.find("shear step 1, cut level 3, "), std::string::npos) << s.message;
  EXPECT_NE(s.message.find(", residual "), std::string::npos) << s.message;
  EXPECT_EQ(s.total_cuts, 4u);
  if (root()) {
    const FeFileContent c = read_fe_file(p.output_directory + "/fe.h5");
    EXPECT_FALSE(c.completed);
    EXPECT_EQ(c.status.rfind("stopped: load step from top displacement 0 ", 0), 0u) << c.status;
    ASSERT_EQ(c.steps.size(), layer.history().size());
    for (const auto& prof : c.profiles)
      for (const auto& info : profile_table)
        for (const double v : prof[info.id]) ASSERT_TRUE(std::isfinite(v)) << info.name;
  }
}

TEST(FeExtremes, VanishingPressureIsValidElasticAndRefusedPlastic) {
  auto p = plastic_layer();
  for (const double p0 : {0.0, 1e-12}) {
    p.normal_pressure = p0;
    p.plasticity_enabled = true;
    const std::string m = refusal(p);
    EXPECT_NE(m.find("'Loading/Normal pressure'"), std::string::npos) << m;
    EXPECT_NE(m.find("[2e-6, 1e8] with 'Material/Shear modulus' = 100: for a plastic layer"), std::string::npos) << m;
    // Elastic: valid, and the shear force does not depend on p0 (linear
    // superposition). The tolerance is scaled by the step's load, so the
    // exact linear predictor does not force cuts (it did at p0 = 0).
    p.plasticity_enabled = false;
    p.load_steps = 4;
    ASSERT_EQ(refusal(p), "");
    ShearLayer layer(p, MPI_COMM_WORLD);
    const auto s = layer.run(false);
    ASSERT_TRUE(s.completed) << s.message;
    EXPECT_EQ(s.total_cuts, 0u);
    expect_finite(layer);
    auto q = p;
    q.normal_pressure = 1.0;
    ShearLayer loaded(q, MPI_COMM_WORLD);
    ASSERT_TRUE(loaded.run(false).completed);
    EXPECT_NEAR(layer.history().back().force_x, loaded.history().back().force_x,
                1e-8 * std::abs(loaded.history().back().force_x));
  }
  p.normal_pressure = 1e-6;  // strength / G = 5e-9 < 1e-8
  p.plasticity_enabled = true;
  EXPECT_NE(refusal(p), "");
  p.normal_pressure = 1e-5;
  EXPECT_EQ(refusal(p), "");
}

TEST(FeExtremes, NonFiniteRecordIsNeverWrittenAndTheLastGoodFileIsKept) {
  // Issue 27: fe.h5 never holds NaN or Inf (no NaN marks anything in it,
  // docs/data-format-fe.md). write_fe_file refuses such a file with
  // io::NonFiniteOutputError before it reaches the disk; gouge fe then stops
  // with exit 3. Before: the NaN was written over the last good file.
  if (!root()) return;
  const std::string dir = "fe_extremes_non_finite_out", path = dir + "/fe.h5";
  std::filesystem::create_directories(dir);
  FeFileContent good;
  good.status = "running";
  good.length = 1.0;
  good.height = 2.0;
  good.normal_pressure = 0.5;
  LoadStepRecord r;
  r.force_x = 0.25;
  r.force_y = -0.5;
  good.steps = {r};
  Profiles prof;
  prof.y = {0.5, 1.5};
  for (const auto& info : profile_table) prof[info.id] = {1.0, 2.0};
  good.profiles = {prof};
  write_fe_file(path, good);

  for (const int where : {0, 1, 2}) {
    FeFileContent bad = good;
    bad.status = "completed";
    bad.steps.push_back(r);
    bad.profiles.push_back(prof);
    if (where == 0) bad.steps.back().time = std::numeric_limits<double>::infinity();  // v0 = 0 before
    if (where == 1) bad.profiles.back()[Profile::stress_yy][1] = std::nan("");
    if (where == 2) bad.normal_pressure = std::numeric_limits<double>::infinity();
    EXPECT_THROW(write_fe_file(path, bad), gouge::io::NonFiniteOutputError) << where;
    const FeFileContent kept = read_fe_file(path);
    EXPECT_EQ(kept.status, "running");
    EXPECT_EQ(kept.steps.size(), 1u);
  }
  // A friction whose quotient overflows (force_y subnormal) is 0, not Inf.
  FeFileContent tiny = good;
  tiny.steps[0].force_y = -1e-310;
  tiny.steps[0].force_x = 1.0;
  EXPECT_NO_THROW(write_fe_file(path, tiny));
  EXPECT_EQ(read_fe_load_steps(path, "friction")[0], 0.0);
}
