// The same elastoplastic problem on one rank (MPI_COMM_SELF) and on all ranks
// (run under mpirun -np 2): profiles, plate forces and Newton iterations agree.
#include "continuum/shear_layer.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <cmath>

using namespace gouge::continuum;

namespace {
ShearLayerParameters problem(const std::string& solver) {
  ShearLayerParameters p;
  p.length = 0.25;
  p.height = 1.0;
  p.cells_x = 4;
  p.cells_y = 24;
  p.elasticity = {100.0, 0.4, 50.0, 0.1};
  p.plasticity_enabled = true;
  p.plasticity.friction_hardening = -10.0;
  p.plasticity.residual_friction_coefficient = 0.3;
  p.plasticity.dilatancy_coefficient = 0.1;
  // Skew-symmetric and couple stress elastic: with the default weights and
  // G_c = G/2 the band is near the slip-mode instability of docs/continuum.md
  // (P10), where GMRES round-off changed one Newton count between 1 and 2 ranks.
  p.plasticity.a1 = 0.25;
  p.plasticity.a2 = 0.25;
  p.plasticity.a3 = 0.0;
  p.imperfection_amplitude = 0.05;
  p.normal_pressure = 1.0;
  p.final_top_displacement = 0.006;
  p.load_steps = 20;
  p.linear_solver = solver;
  p.linear_tolerance = 1e-12;
  return p;
}

void compare(const std::string& solver) {
  ASSERT_EQ(dealii::Utilities::MPI::n_mpi_processes(MPI_COMM_WORLD), 2u) << "run with mpirun -np 2";
  ShearLayer serial(problem(solver), MPI_COMM_SELF);
  ShearLayer parallel(problem(solver), MPI_COMM_WORLD);
  ASSERT_EQ(parallel.n_ranks(), 2u);
  const auto s1 = serial.run(false), s2 = parallel.run(false);
  ASSERT_TRUE(s1.completed && s2.completed) << s1.message << " / " << s2.message;
  const auto &h1 = serial.history(), &h2 = parallel.history();
  ASSERT_EQ(h1.size(), h2.size());
  double fmax = 0.0;
  for (const auto& r : h1) fmax = std::max(fmax, std::abs(r.force_x));
  for (std::size_t k = 0; k < h1.size(); ++k) {
    EXPECT_NEAR(h1[k].force_x, h2[k].force_x, 1e-8 * fmax) << "step " << k;
    EXPECT_NEAR(h1[k].force_y, h2[k].force_y, 1e-10);
    EXPECT_EQ(h1[k].newton_iterations, h2[k].newton_iterations) << "step " << k;
  }
  const auto p1 = serial.profiles(), p2 = parallel.profiles();
  for (const char* name : {"displacement_x", "rotation", "stress_xy", "plastic_strain"}) {
    const auto &a = p1.get(name), &b = p2.get(name);
    double scale = 0.0;
    for (double x : a) scale = std::max(scale, std::abs(x));
    ASSERT_GT(scale, 0.0) << name;
    for (std::size_t j = 0; j < a.size(); ++j) EXPECT_NEAR(a[j], b[j], 1e-8 * scale) << name << " at y = " << p1.y[j];
  }
}
}  // namespace

TEST(Parallel, SerialAndTwoRanksAgreeDirectSolver) { compare("direct"); }

TEST(Parallel, SerialAndTwoRanksAgreeIterativeSolver) { compare("iterative"); }
