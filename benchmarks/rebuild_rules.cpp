// How many list builds would exact rebuild rules other than the paper's need in the
// shear stage of the paper cell? Replays the shear of the drivers' scene
// (shear_benchmark_scene.hpp) one step at a time and, for each rule, keeps its own reference
// positions and counts the builds it would ask for (the engine's own list is not
// touched). Prints one line per rule, `builds_<rule> N`, and the engine's builds.
//   max_half: some disk moved δ/2 (the paper's rule, the engine's);
//   top_two: the two largest displacements add up to δ;
//   ideal: some pair of disks within R_i + R_j + 2δ at the reference has moved apart or
//          together by δ (or some disk by δ): the least any rule on displacements can ask;
//   max_speed: the largest one-step displacement, summed over the steps since the build,
//          exceeds δ/2 (a bound on every displacement that needs no reference positions,
//          so the drift would not read them).
//
// usage: gouge_bench_rebuild_rules [--friction MU] [--steps S] [--skin D] [--shear-velocity V]
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <utility>
#include <vector>

#include "dem/protocol.hpp"
#include "shear_benchmark_scene.hpp"

using namespace gouge::dem;

namespace {

struct Replayed {
  const char* name;
  std::vector<double> x, y;                                   // positions at the rule's last build
  std::vector<std::pair<std::uint32_t, std::uint32_t>> near;  // for `ideal`: pairs within reach + 2δ
  long builds = 0;
};

}  // namespace

int main(int argc, char** argv) {
  double friction = 0.5, skin = 0.1, shear_velocity = 5e-4;
  long steps = 20000;
  const char* usage = "usage: gouge_bench_rebuild_rules [--friction MU] [--steps S] [--skin D] [--shear-velocity V]\n";
  if (argc == 2 && std::string(argv[1]) == "--help") {
    std::fputs(usage, stdout);
    return 0;
  }
  for (int i = 1; i < argc; i += 2) {
    const std::string a = argv[i];
    if (i + 1 >= argc) {
      std::fprintf(stderr, "%s needs a value\n%s", a.c_str(), usage);
      return 2;
    }
    const double v = std::atof(argv[i + 1]);
    if (a == "--friction")
      friction = v;
    else if (a == "--steps")
      steps = static_cast<long>(v);
    else if (a == "--skin")
      skin = v;
    else if (a == "--shear-velocity")
      shear_velocity = v;
    else {
      std::fprintf(stderr, "unknown argument %s\n%s", a.c_str(), usage);
      return 2;
    }
  }
  SceneParameters scene = shear_benchmark_scene(friction, shear_velocity);  // at a fixed skin
  scene.integration.verlet_skin = skin;
  scene.integration.adaptive_skin = false;
  Protocol run(scene);
  prepare_for_shear(run);
  run.advance(4000);  // as the driver's warm-up block
  run.pending_snapshots.clear();

  const Particles& p = run.cell().state().particles;
  const PeriodicCell& cell = run.cell().cell();
  const std::size_t n = p.size();
  Replayed rules[4] = {
      {"max_half", {}, {}, {}, 0}, {"top_two", {}, {}, {}, 0}, {"ideal", {}, {}, {}, 0}, {"max_speed", {}, {}, {}, 0}};
  double swept = 0;  // max_speed: Σ over steps of the largest one-step displacement
  auto rebuild = [&](Replayed& r) {
    r.x = p.x;
    r.y = p.y;
    ++r.builds;
    if (&r == &rules[3]) swept = 0;
    if (&r != &rules[2]) return;
    r.near.clear();
    for (std::uint32_t i = 0; i < n; ++i)
      for (std::uint32_t j = i + 1; j < n; ++j) {
        const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
        const double reach = p.radius[i] + p.radius[j] + 2 * skin;
        if (dx * dx + dy * dy < reach * reach) r.near.emplace_back(i, j);
      }
  };
  for (Replayed& r : rules) rebuild(r);
  for (Replayed& r : rules) r.builds = 0;
  const std::uint64_t engine_builds = run.cell().state().list.builds;
  std::vector<double> dx(n), dy(n), x_before, y_before;
  for (long s = 0; s < steps; ++s) {
    x_before = p.x;
    y_before = p.y;
    run.advance(1);
    run.pending_snapshots.clear();
    double fastest = 0;
    for (std::size_t i = 0; i < n; ++i)
      fastest = std::max(fastest, std::hypot(cell.minimum_image(p.x[i] - x_before[i]), p.y[i] - y_before[i]));
    swept += fastest;
    for (Replayed& r : rules) {
      double first = 0, second = 0;
      for (std::size_t i = 0; i < n; ++i) {
        dx[i] = cell.minimum_image(p.x[i] - r.x[i]);
        dy[i] = p.y[i] - r.y[i];
        const double d = std::hypot(dx[i], dy[i]);
        second = std::max(second, std::min(first, d));
        first = std::max(first, d);
      }
      bool due = false;
      if (&r == &rules[0])
        due = first > 0.5 * skin;
      else if (&r == &rules[1])
        due = first + second > skin;
      else if (&r == &rules[3])
        due = swept > 0.5 * skin;
      else {
        due = first > skin;  // beyond, a pair from outside `near` could meet
        for (const auto& [i, j] : r.near) due = due || std::hypot(dx[i] - dx[j], dy[i] - dy[j]) > skin;
      }
      if (due) rebuild(r);
    }
  }
  std::printf("steps %ld\n", steps);
  std::printf("builds_engine %llu\n", static_cast<unsigned long long>(run.cell().state().list.builds - engine_builds));
  for (const Replayed& r : rules) std::printf("builds_%s %ld\n", r.name, r.builds);
  return 0;
}
