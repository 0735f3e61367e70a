// The cost of the in-run fields (docs/homogenization.md, "In-run fields"): time per step
// of the shear stage with the accumulation every K steps, as a ratio against the same run
// without it, in the same invocation (blocks of steps alternate, so that both see the
// same packing and machine load).
//
//   gouge_bench_in_run [DISKS [LENGTH [K...]]]     default: 400 40 (the reduced quick scene), K = 100 200 500 1000
//
// The scene is the quick scene's (mu = 0.5, v0 = 5e-4), prepared fast (not timed).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <vector>

#include "dem/protocol.hpp"
#include "homogenization/in_run_fields.hpp"
#include "shear_benchmark_scene.hpp"

using namespace gouge;

namespace {

double seconds_per_step(dem::Protocol& run, std::int64_t steps) {
  const auto start = std::chrono::steady_clock::now();
  std::int64_t done = 0;
  while (done < steps) done += run.advance(steps - done);
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() / static_cast<double>(steps);
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  dem::SceneParameters scene = dem::shear_benchmark_scene(0.5, 5e-4);
  scene.cell.disk_count = argc > 1 ? std::atoi(argv[1]) : 400;
  scene.cell.length = argc > 2 ? std::atof(argv[2]) : 40;
  std::vector<std::int64_t> intervals;
  for (int a = 3; a < argc; ++a) intervals.push_back(std::atoll(argv[a]));
  if (intervals.empty()) intervals = {100, 200, 500, 1000};
  scene.output.snapshots_per_strain = 1e-3;  // no regular snapshot inside the timed blocks
  dem::Protocol run(scene);
  dem::prepare_for_shear(run);
  std::printf("disks %d, L %g\n", scene.cell.disk_count, scene.cell.length);
  std::printf("%8s %14s %14s %8s %12s\n", "K", "s/step plain", "s/step in-run", "ratio", "s/sample");
  for (const std::int64_t k : intervals) {
    homogenization::InRunFieldOptions options = homogenization::in_run_field_options(scene);
    options.strain_from = 0;
    options.strain_to = 1e9;
    options.interval = k;
    homogenization::InRunFields fields(options, scene.cell.length, scene.material.density);
    const std::int64_t block = std::max<std::int64_t>(20 * k, 20000);
    std::vector<double> plain, observed;
    for (int repeat = 0; repeat < 3; ++repeat) {
      run.set_shear_observer(0, {});
      plain.push_back(seconds_per_step(run, block));
      run.set_shear_observer(k, [&fields](const dem::Snapshot& s) { fields.add(s); });
      observed.push_back(seconds_per_step(run, block));
    }
    const double p = median(plain), o = median(observed);
    std::printf("%8lld %14.4g %14.4g %8.3f %12.4g\n", static_cast<long long>(k), p, o, o / p,
                (o - p) * static_cast<double>(k));
    std::fflush(stdout);
  }
  return 0;
}
