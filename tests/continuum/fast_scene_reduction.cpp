// The model pays only for what a scene needs (docs/continuum.md, section 5):
// an x-uniform scene is solved on 2 cells along x with the results of the full
// mesh, 'Geometry/Reduce uniform x = false' keeps the full mesh, and an
// elastic scene, which skips the work a linear problem does not need, writes
// exactly what the previous, general path wrote.
#include "continuum/shear_layer.hpp"
#include "example_scene.hpp"

#include <deal.II/base/mpi.h>

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>
#include <string>

using namespace gouge::continuum;

namespace {
bool root() { return dealii::Utilities::MPI::this_mpi_process(MPI_COMM_WORLD) == 0; }

// The small example past its peak: 9 shear steps to 0.45, where the layer yields.
ShearLayerParameters yielding_small_scene(unsigned int cells_x, bool reduce) {
  ShearLayerParameters p = example_parameters("shear_layer_fe_small.prm");
  p.cells_x = cells_x;
  p.reduce_uniform_x = reduce;
  p.load_steps = 9;
  p.final_top_displacement = 0.45;
  return p;
}

double max_abs(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, std::abs(x));
  return m;
}
}  // namespace

TEST(SceneReduction, SwitchDecidesTheMeshSolved) {
  auto p = yielding_small_scene(8, true);
  ASSERT_TRUE(p.uniform_along_x());
  EXPECT_EQ(p.solved_cells_x(), 2u);
  ASSERT_EQ(p.reductions().size(), 1u);
  EXPECT_NE(p.reductions()[0].find("'Geometry/Reduce uniform x = false'"), std::string::npos);
  {
    const ShearLayer reduced(p, MPI_COMM_WORLD);
    EXPECT_EQ(reduced.n_active_cells(), 2u * p.cells_y);
    EXPECT_EQ(reduced.n_dofs(), p.n_dofs(2));
  }
  p.reduce_uniform_x = false;
  EXPECT_EQ(p.solved_cells_x(), 8u);
  EXPECT_TRUE(p.reductions().empty());
  const ShearLayer full(p, MPI_COMM_WORLD);
  EXPECT_EQ(full.n_active_cells(), 8u * p.cells_y);
  EXPECT_EQ(full.n_dofs(), p.n_dofs(8));
  // Nothing to reduce on the fewest cells that periodic faces allow.
  p.cells_x = 2;
  p.reduce_uniform_x = true;
  EXPECT_TRUE(p.reductions().empty());
}

// Measured: the records agree to 1.1e-12 of each one's largest value over
// the run, the profiles to 4.9e-11 (velocity_y; 1.8e-12 for the others),
// Newton iterations and cuts exactly; the Newton tolerance is 1e-9.
TEST(SceneReduction, ReducedMeshGivesTheFullMeshResults) {
  ShearLayer full(yielding_small_scene(8, false), MPI_COMM_WORLD);
  ShearLayer reduced(yielding_small_scene(8, true), MPI_COMM_WORLD);
  ASSERT_LT(reduced.n_dofs(), full.n_dofs());
  const auto a = full.run(false), b = reduced.run(false);
  ASSERT_TRUE(a.completed) << a.message;
  ASSERT_TRUE(b.completed) << b.message;
  const auto &ha = full.history(), &hb = reduced.history();
  ASSERT_EQ(ha.size(), hb.size());
  // Relative to the field's largest value over the run (a field that starts at
  // zero, like force_x at the pressure step, has only round-off there).
  auto worst_difference = [](const std::vector<double>& x, const std::vector<double>& y) {
    EXPECT_EQ(x.size(), y.size());
    double d = 0.0;
    for (std::size_t j = 0; j < std::min(x.size(), y.size()); ++j) d = std::max(d, std::abs(x[j] - y[j]));
    return d / std::max(max_abs(x), 1e-300);
  };
  double worst_record = 0.0, worst_profile = 0.0;
  for (const auto field : {&LoadStepRecord::force_x, &LoadStepRecord::force_y, &LoadStepRecord::top_displacement_y,
                           &LoadStepRecord::band_width}) {
    std::vector<double> x, y;
    for (const auto& r : ha) x.push_back(r.*field);
    for (const auto& r : hb) y.push_back(r.*field);
    worst_record = std::max(worst_record, worst_difference(x, y));
  }
  for (std::size_t s = 0; s < ha.size(); ++s) {
    EXPECT_EQ(ha[s].newton_iterations, hb[s].newton_iterations) << s;
    EXPECT_EQ(ha[s].cuts, hb[s].cuts) << s;
  }
  const auto &pa = full.profile_history(), &pb = reduced.profile_history();
  ASSERT_EQ(pa.size(), pb.size());
  EXPECT_GT(max_abs(pa.back().get("plastic_strain")), 0.0) << "the scene must reach the plastic path";
  for (const auto& info : profile_table) {
    std::vector<double> x, y;
    for (const auto& step : pa) x.insert(x.end(), step[info.id].begin(), step[info.id].end());
    for (const auto& step : pb) y.insert(y.end(), step[info.id].begin(), step[info.id].end());
    const double d = worst_difference(x, y);
    if (root() && d > 1e-12) std::printf("  %s: %.3e\n", std::string(info.name).c_str(), d);
    worst_profile = std::max(worst_profile, d);
  }
  if (root()) std::printf("max relative difference: records %.3e, profiles %.3e\n", worst_record, worst_profile);
  EXPECT_LT(worst_record, 1e-10);
  EXPECT_LT(worst_profile, 1e-9);  // the Newton tolerance: velocity_y, an increment of u_y, differs most
}

// Identical to the general path (bit for bit here, to 1e-12 elsewhere): the reference was written
// by gouge fe before the elastic path was trimmed. A deliberate change of the
// round-off (another summation order) has to regenerate it.
TEST(ElasticScene, WritesWhatTheGeneralPathWrote) {
  ShearLayerParameters p = example_parameters("shear_layer_fe_small.prm");
  p.plasticity_enabled = false;
  p.cells_x = 2;
  p.load_steps = 6;
  p.final_top_displacement = 0.09;
  ShearLayer layer(p, MPI_COMM_WORLD);
  const auto s = layer.run(false);
  ASSERT_TRUE(s.completed) << s.message;

  std::map<std::string, double> value;
  const auto& h = layer.history();
  for (std::size_t i = 0; i < h.size(); ++i) {
    const std::string n = std::to_string(i);
    value["force_x_" + n] = h[i].force_x;
    value["force_y_" + n] = h[i].force_y;
    value["top_displacement_y_" + n] = h[i].top_displacement_y;
    value["band_width_" + n] = h[i].band_width;
    value["newton_iterations_" + n] = h[i].newton_iterations;
  }
  const auto& prof = layer.profile_history();
  value["profile_sum_y"] = 0.0;
  for (double y : prof.front().y) value["profile_sum_y"] += y;
  for (const auto& info : profile_table) {
    double sum = 0.0;
    for (const auto& step : prof)
      for (double v : step[info.id]) sum += v;
    value["profile_sum_" + std::string(info.name)] = sum;
  }

  std::ifstream ref(std::string(GOUGE_SOURCE_DIR) + "/tests/continuum/reference/elastic_shear_layer_fe_small.txt");
  ASSERT_TRUE(ref.good());
  std::string line;
  unsigned int n = 0;
  while (std::getline(ref, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream in(line);
    std::string name, text;
    in >> name >> text;
    ASSERT_TRUE(value.count(name)) << name;
    // Bit for bit on the machine that wrote the reference; the bound leaves room for
    // another CPU's BLAS kernels in MUMPS (round-off of the order 1e-16), no more.
    const double expected = std::stod(text);
    EXPECT_NEAR(value[name], expected, 1e-12 * std::abs(expected) + 1e-14) << name;
    ++n;
  }
  EXPECT_EQ(n, value.size());

  // What a linear problem needs: the tangent assembled once; one residual
  // per shear step once the extrapolated guess is exact (from step 2 on);
  // the state update takes over that evaluation (no further assembly).
  std::map<std::string, PhaseTime> phase;
  for (const auto& t : s.phases) phase[t.phase] = t;
  EXPECT_EQ(phase["assembly: Jacobian"].calls, 1u);
  EXPECT_EQ(phase["linear solve"].calls, 2u);  // the pressure step and shear step 1
  // 1 (load scale) + 5 (pressure step: the guess, KINSOL's three, which
  // evaluate its initial guess twice, and the check) + 6 (step 1: also the
  // step load) + 1 per further step; the general path evaluated 22 here.
  EXPECT_EQ(phase["assembly: residual"].calls, 12u + (p.load_steps - 1));
}
