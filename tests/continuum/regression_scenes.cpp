// Regression: examples/shear_layer_fe_small.prm (the DEM-cell scene at reduced
// size) through the parameter file front end, against stored reference
// values (reference/shear_layer_fe_small.txt, written by this code on
// 2026-12-13; relative tolerance 1e-6, the Newton tolerance being 1e-9), plus
// the equilibrium check F_y = -p0 L that needs no reference.
#include "continuum/shear_layer.hpp"
#include "example_scene.hpp"

#include <deal.II/base/mpi.h>
#include <deal.II/base/parameter_handler.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>

using namespace gouge::continuum;

TEST(Regression, ShearLayerFeSmall) {
  ShearLayerParameters p = example_parameters("shear_layer_fe_small.prm");
  ShearLayer layer(p, MPI_COMM_WORLD);
  RunOptions options;
  options.progress = [](const std::string& line) {
    std::printf("%s\n", line.c_str());
  };  // steps and phases in the test log
  const auto s = layer.run(options);
  ASSERT_TRUE(s.completed) << s.message;

  const auto& h = layer.history();
  double peak = 0.0;
  for (const auto& r : h) peak = std::max(peak, -r.force_x / r.force_y);
  const auto& last = h.back();
  const auto prof = layer.profiles();
  const std::size_t mid = prof.y.size() / 2;
  std::map<std::string, double> value = {{"final_force_x", last.force_x},
                                         {"peak_friction", peak},
                                         {"final_band_width", last.band_width},
                                         {"final_top_displacement_y", last.top_displacement_y},
                                         {"mid_displacement_x", prof.get("displacement_x")[mid]},
                                         {"mid_cosserat_rotation", prof.get("cosserat_rotation")[mid]},
                                         {"mid_plastic_strain", prof.get("plastic_strain")[mid]}};
  for (const auto& r : h) EXPECT_NEAR(r.force_y, -p.normal_pressure * p.length, 1e-12);

  std::ifstream ref(std::string(GOUGE_SOURCE_DIR) + "/tests/continuum/reference/shear_layer_fe_small.txt");
  ASSERT_TRUE(ref.good());
  std::string name;
  double expected;
  unsigned n = 0;
  while (ref >> name >> expected) {
    ASSERT_TRUE(value.count(name)) << name;
    EXPECT_NEAR(value[name], expected, 1e-6 * std::abs(expected)) << name;
    ++n;
  }
  EXPECT_EQ(n, value.size());
  if (dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0)
    for (const auto& [k, v] : value) std::printf("%s %.12e\n", k.c_str(), v);
}

TEST(Regression, PhaseTimesCountWhatTheRunDid) {
  ShearLayerParameters p = example_parameters("shear_layer_fe_small.prm");
  p.load_steps = 4;  // a short run: only the counts matter here
  p.final_top_displacement = 0.06;
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;
  std::map<std::string, PhaseTime> phase;
  for (const auto& t : s.phases) phase[t.phase] = t;
  for (const char* name :
       {"setup", "assembly: residual", "assembly: Jacobian", "linear solve", "state update", "profiles"}) {
    ASSERT_TRUE(phase.count(name)) << name;
    EXPECT_GT(phase[name].calls, 0u) << name;
    EXPECT_GE(phase[name].seconds, 0.0) << name;
  }
  EXPECT_EQ(phase["setup"].calls, 1u);
  // One state update (taking over the accepting evaluation) per converged solve: the pressure step twice
  // (elastic, then elastoplastic), then each shear step.
  EXPECT_EQ(phase["state update"].calls, layer.history().size() + 1);
  EXPECT_EQ(phase["profiles"].calls, layer.history().size());  // one record per converged step
  EXPECT_FALSE(phase.count("output: HDF5"));                   // nothing written
  double inside_run = 0.0;
  for (const auto& t : s.phases)
    if (t.phase != "setup") inside_run += t.seconds;
  EXPECT_LE(inside_run, s.wall_time * 1.01 + 1e-3);
}
