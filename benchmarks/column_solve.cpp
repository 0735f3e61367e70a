// The calibration's forward model (coupling/forward_model.hpp): one load path of the
// Cosserat column through softening to γ = 0.6 on a layer 30 high, at the cells a fit
// uses (16), the resolution rule's 32, and the scene check's hundreds. Its cost per
// cell should stay flat: the Newton solves are banded (continuum/cosserat_column.cpp).
// Run: build/benchmarks/gouge_bench_column [--benchmark_filter=...]
#include <benchmark/benchmark.h>

#include "coupling/forward_model.hpp"

namespace {
void BM_ForwardLoadPath(benchmark::State& state) {
  gouge::coupling::MaterialParameters m;
  m.shear_modulus = m.coupling_modulus = 0.05;
  m.poisson_ratio = 0.25;
  m.internal_length = 1.5;
  m.friction_angle = 24;
  m.residual_friction_angle = 18;
  m.friction_hardening = -0.3;
  m.dilatancy_angle = 3;
  gouge::coupling::ForwardSettings s;
  s.height = 30;
  s.pressure = 1e-3;
  s.strain_max = 0.6;
  s.steps = 15;
  s.graded_start = false;  // 15 equal steps: the load path the dense solver's figures were taken on
  s.cells = static_cast<unsigned int>(state.range(0));
  s.windows = {{0.3, 0.6}};
  for (auto _ : state) {
    const gouge::coupling::ForwardResult r = gouge::coupling::simulate(m, s);
    if (!r.converged) state.SkipWithError(r.failure.c_str());
    benchmark::DoNotOptimize(r.mu.data());
  }
  state.counters["cells"] = static_cast<double>(s.cells);
  state.counters["s_per_cell"] = benchmark::Counter(
      static_cast<double>(s.cells), benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(BM_ForwardLoadPath)->Arg(8)->Arg(16)->Arg(32)->Arg(128)->Arg(512)->Unit(benchmark::kMillisecond);
}  // namespace

BENCHMARK_MAIN();
