// Throughput of the DEM engine in the shear stage of a shear-cell scene, with every
// observable sampled at its usual interval (Protocol::advance). Prints one figure per
// line, `name value`, for scripts:
//   ns_per_particle_step, particle_steps_per_second (medians over the repeats),
//   peak_memory_kib, memory_per_disk_bytes, contacts_per_disk, list_pairs_per_disk,
//   pair_ring_slots (the ring of pair forces on one thread), timed_steps_per_build,
//   verlet_skin (the skin at the end).
//
// The options: `gouge_bench_dem --help` (the text `usage` below).
#include <sys/resource.h>
#include <time.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <thread>
#include <vector>

#include "dem/packing.hpp"
#include "dem/protocol.hpp"
#include "shear_benchmark_scene.hpp"

using namespace gouge::dem;

namespace {

constexpr const char* usage = R"(usage: gouge_bench_dem [--disks N] [--length L] [--steps S] [--repeats R]
                       [--friction MU] [--no-rotation] [--no-kinematics]
                       [--threads T | --threads T1,T2,...] [--skin D] [--tile K]
                       [--shear-velocity V] [--two-cells | --variants | --scenes | --scaling K]
                       [--settle-time T] [--tall] [--no-skin-per-disk]
The paper's cell (1600 disks, L = 80, or N disks at its aspect ratio) is prepared first
(compression and relaxation with a large preparation viscosity, not timed), then
sheared at v0 for R timed blocks of S steps (defaults: S = 20000, R = 5). One figure per
line, `name value`; docs/performance.md explains each.
  --disks N, --length L  free disks (1600) and cell length (80 sqrt(N / 1600))
  --friction MU        μ of the scene (0.5); --no-rotation, --no-kinematics as named
  --skin D             a fixed skin D instead of the adaptive one (which starts at 0.1)
  --no-skin-per-disk   the adaptive skin without a skin per disk (one δ for all disks)
  --shear-velocity V   v0 of the timed shear (5e-4 unless given; the paper's is 1e-6)
  --threads T1,T2,...  the thread counts take turns, one block each per round; figures
                       per count, with the speed-up over T1 (ratios within each round)
  --two-cells          the machine's ceiling for two threads: two independent copies of
                       the cell stepped at once against one alone; and core_round_trip_ns
  --variants           full scene, frictionless, non-rotating and both, on copies of the
                       same prepared packing, in turns: the savings on equal contacts
  --scenes             the same four scenes, each prepared on its own to rest, in turns:
                       what each scene costs as a user runs it
  --tile K             the prepared cell repeated K x K times, settled under p0
                       (--settle-time) and sheared by the engine alone: 10^3 - 10^6 disks
  --scaling K          the cell of --tile K and the paper cell, settled and sheared the
                       same way, in turns: scaling_ratio in one invocation
  --tall               with --tile K or --scaling K, the K^2 copies in one column (the
                       paper cell's length and strips) instead of K x K
  --settle-time T      how long --tile and --scaling settle the tiled cell (20)
)";

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

long peak_memory_kib() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return usage.ru_maxrss;
}

double median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

// Lets the shear start with one block of `steps` steps, then times `repeats` rounds; a
// round is one block of `steps` steps for each thread count in `threads`, one after the
// other, so that every count sees the same state of the machine. Prints the figures of
// `cell` (medians over the rounds); with several counts, each figure once per count
// (suffix _T<count>) and the speed-up over the first count, the median of the rounds'
// ratios.
template <typename Advance, typename SetThreads>
int time_and_report(Advance advance, SetThreads set_threads, const ShearCell& cell, int disks,
                    const std::vector<int>& threads, long steps, int repeats) {
  advance(steps);
  const std::uint64_t builds_before = cell.state().list.builds;
  const double n = static_cast<double>(cell.state().particles.size());
  const double particle_steps = static_cast<double>(steps) * n;
  // Wall time and this process's CPU time: on a loaded machine a one-thread run's CPU
  // time is the figure to compare.
  std::vector<std::vector<double>> ns(threads.size()), cpu_ns(threads.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t t = 0; t < threads.size(); ++t) {
      set_threads(threads[t]);
      const double c0 = cpu_seconds();
      const auto t0 = std::chrono::steady_clock::now();
      advance(steps);
      const auto t1 = std::chrono::steady_clock::now();
      const double c1 = cpu_seconds();
      ns[t].push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / particle_steps);
      cpu_ns[t].push_back(1e9 * (c1 - c0) / particle_steps);
    }
  const auto& st = cell.state();
  std::size_t contacts = 0;
  for (double h : st.list.history) contacts += h != 0;
  std::printf("disks %d\n", disks);
  std::printf("particles %.0f\n", n);
  for (std::size_t t = 0; t < threads.size(); ++t) {
    const std::string suffix = threads.size() == 1 ? "" : "_T" + std::to_string(threads[t]);
    const char* x = suffix.c_str();
    const double m = median(ns[t]);
    if (threads.size() == 1) std::printf("threads %d\n", threads[t]);
    std::printf("ns_per_particle_step%s %.2f\n", x, m);
    std::printf("ns_per_particle_step_min%s %.2f\n", x, *std::min_element(ns[t].begin(), ns[t].end()));
    std::printf("ns_per_particle_step_max%s %.2f\n", x, *std::max_element(ns[t].begin(), ns[t].end()));
    std::printf("particle_steps_per_second%s %.4g\n", x, 1e9 / m);
    std::printf("cpu_ns_per_particle_step%s %.2f\n", x, median(cpu_ns[t]));
    if (t > 0) {
      std::vector<double> ratio;
      for (int r = 0; r < repeats; ++r) ratio.push_back(ns[0][r] / ns[t][r]);
      std::printf("speedup%s %.3f\n", x, median(ratio));
    }
  }
  std::printf("memory_bytes_per_disk %.0f\n", static_cast<double>(cell.memory_bytes()) / n);
  std::printf("peak_memory_kib %ld\n", peak_memory_kib());
  std::printf("list_pairs_per_disk %.2f\n", static_cast<double>(st.list.pair_count()) / n);
  std::printf("sticking_contacts_per_disk %.2f\n", static_cast<double>(contacts) / n);
  std::printf("list_builds %llu\n", static_cast<unsigned long long>(st.list.builds));
  const double timed_steps = static_cast<double>(steps) * repeats * static_cast<double>(threads.size());
  const auto timed_builds = std::max<std::uint64_t>(1, st.list.builds - builds_before);
  std::printf("timed_steps_per_build %.0f\n", timed_steps / static_cast<double>(timed_builds));
  std::printf("pair_ring_slots %zu\n", cell.pair_ring_size());
  std::printf("verlet_skin %.4g\n", st.list.skin);
  return 0;
}

// The prepared cell repeated `tile` × `tile` times (1 × tile² when `tall`), settled under
// p0 with the preparation viscosity for `settle_time` (which closes the gaps between the
// copies) and set to shear: what --tile and --scaling time. With tile 1 it is the prepared
// cell itself, settled the same way.
ShearCell tiled_cell(const Protocol& prepared, const SceneParameters& base, int tile, bool tall, int threads,
                     double settle_time) {
  const int along = tall ? 1 : tile, across = tall ? tile * tile : tile;
  return settled_tiled_cell(prepared.cell().state(), base, along, across, settle_time, threads);
}

// `count` steps of the engine alone, statistics recorded at the end of every 1000.
void engine_block(ShearCell& cell, long count) {
  for (long s = 0; s < count; s += 1000) cell.advance(std::min(1000L, count - s), Recording::statistics);
}

int tiled(const Protocol& prepared, const SceneParameters& base, int tile, bool tall, const std::vector<int>& threads,
          long steps, int repeats, double settle_time) {
  ShearCell cell = tiled_cell(prepared, base, tile, tall, threads.front(), settle_time);
  return time_and_report([&](long count) { engine_block(cell, count); }, [&](int t) { cell.set_threads(t); }, cell,
                         cell.scene().cell.disk_count, threads, steps, repeats);
}

// The scaling ratio in one invocation: the tiled cell and the prepared cell settled the
// same way take turns, one block of `steps` steps each per round, so that both see the
// same state of the machine and are at the same time of the shear; scaling_ratio is the
// median of the rounds' ratios of ns per particle-step, tiled over the paper cell.
int scaling(const Protocol& prepared, const SceneParameters& base, int tile, bool tall, long steps, int repeats,
            double settle_time) {
  ShearCell large = tiled_cell(prepared, base, tile, tall, 1, settle_time);
  ShearCell small = tiled_cell(prepared, base, 1, false, 1, settle_time);
  const double n_large = static_cast<double>(large.state().particles.size());
  const double n_small = static_cast<double>(small.state().particles.size());
  // The same steps for both, so that both are at the same time of the shear (the skin
  // adapts as the cells settle from the tiling and start to shear).
  const double particle_steps_large = static_cast<double>(steps) * n_large;
  const double particle_steps_small = static_cast<double>(steps) * n_small;
  engine_block(large, steps);
  engine_block(small, steps);
  std::vector<double> ns_large, ns_small, ratio;
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    engine_block(large, steps);
    const auto t1 = std::chrono::steady_clock::now();
    engine_block(small, steps);
    const auto t2 = std::chrono::steady_clock::now();
    ns_large.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / particle_steps_large);
    ns_small.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / particle_steps_small);
    ratio.push_back(ns_large.back() / ns_small.back());
  }
  std::printf("particles_large %.0f\n", n_large);
  std::printf("particles_small %.0f\n", n_small);
  std::printf("cell_length_large %g\n", large.cell().length);
  std::printf("ns_per_particle_step_large %.2f\n", median(ns_large));
  std::printf("ns_per_particle_step_small %.2f\n", median(ns_small));
  std::printf("scaling_ratio %.3f\n", median(ratio));
  std::printf("scaling_ratio_min %.3f\n", *std::min_element(ratio.begin(), ratio.end()));
  std::printf("scaling_ratio_max %.3f\n", *std::max_element(ratio.begin(), ratio.end()));
  std::printf("memory_bytes_per_disk_large %.0f\n", static_cast<double>(large.memory_bytes()) / n_large);
  for (const auto& [name, cell] : {std::pair{"large", &large}, std::pair{"small", &small}}) {
    const auto& st = cell->state();
    std::printf("list_pairs_per_disk_%s %.2f\n", name,
                static_cast<double>(st.list.pair_count()) / static_cast<double>(st.particles.size()));
    std::printf("verlet_skin_%s %.4g\n", name, st.list.skin);
  }
  return 0;
}

// The time for one cache line to go from one core to another and back: two threads
// hand a counter to each other. A threaded step pays about one such trip per step for
// its barrier and its last thread's wait for the other's pairs, and one latency per
// burst of lines the other core wrote (docs/performance.md, "Two threads").
double core_round_trip_ns() {
  alignas(64) std::atomic<long> ping{0};
  alignas(64) std::atomic<long> pong{0};
  constexpr long trips = 20000;
  std::vector<double> ns;
  for (int r = 0; r < 5; ++r) {
    const long base = r * trips;
    std::thread other([&] {
      for (long i = base + 1; i <= base + trips; ++i) {
        while (ping.load(std::memory_order_acquire) != i) {
        }
        pong.store(i, std::memory_order_release);
      }
    });
    // Both sides spin (no yield, which would add a system call to each trip). The other
    // thread's start-up falls into the first trip, a few microseconds of 20 000 trips.
    const auto t0 = std::chrono::steady_clock::now();
    for (long i = base + 1; i <= base + trips; ++i) {
      ping.store(i, std::memory_order_release);
      while (pong.load(std::memory_order_acquire) != i) {
      }
    }
    const auto t1 = std::chrono::steady_clock::now();
    other.join();
    ns.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / trips);
  }
  return *std::min_element(ns.begin(), ns.end());
}

// The ceiling of any threading of the engine on this machine: two independent copies of
// the cell, each stepped by its own thread, share nothing but the machine. Rounds
// alternate one copy alone and both at once (one block of `steps` each); the throughput
// ratio 2 t_alone / t_both is what two threads could give at most.
int two_cells(const ShearCell& prepared, long steps, int repeats) {
  ShearCell a(prepared.scene(), prepared.state()), b(prepared.scene(), prepared.state());
  engine_block(a, steps);
  engine_block(b, steps);
  std::vector<double> alone, both, ratio;
  const double particle_steps = static_cast<double>(steps) * static_cast<double>(a.state().particles.size());
  for (int r = 0; r < repeats; ++r) {
    const auto t0 = std::chrono::steady_clock::now();
    engine_block(a, steps);
    const auto t1 = std::chrono::steady_clock::now();
    std::thread other([&] { engine_block(b, steps); });
    engine_block(a, steps);
    other.join();
    const auto t2 = std::chrono::steady_clock::now();
    alone.push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / particle_steps);
    both.push_back(std::chrono::duration<double, std::nano>(t2 - t1).count() / particle_steps);
    ratio.push_back(2 * alone.back() / both.back());
  }
  std::printf("particles %zu\n", a.state().particles.size());
  std::printf("ns_per_particle_step_alone %.2f\n", median(alone));
  std::printf("ns_per_particle_step_each_of_two %.2f\n", median(both));
  std::printf("two_cell_throughput_ratio %.3f\n", median(ratio));
  std::printf("core_round_trip_ns %.0f\n", core_round_trip_ns());
  return 0;
}

// The full scene and its lighter variants, in this order.
struct Variant {
  const char* name;
  bool friction, rotation;
};
constexpr Variant scene_variants[] = {{"full", true, true},
                                      {"frictionless", false, true},
                                      {"non_rotating", true, false},
                                      {"frictionless_non_rotating", false, false}};

// The cells, named `names`, the first the full scene, sheared by the engine alone
// (statistics recorded every 1000 steps) in turns, one block each per round, so that
// every one sees the same state of the machine. Prints per cell the median ns per
// particle-step, its ratio to the first (the median of the rounds' ratios), the listed and
// the touching pairs per disk, the timed steps per list build and the skin at the end.
int compare_variants(std::vector<ShearCell>& cells, const std::vector<std::string>& names, long steps, int repeats) {
  for (ShearCell& c : cells) engine_block(c, steps);
  std::vector<std::uint64_t> builds_before;
  for (const ShearCell& c : cells) builds_before.push_back(c.state().list.builds);
  const double particles = static_cast<double>(cells.front().state().particles.size());
  std::vector<std::vector<double>> ns(cells.size());
  for (int r = 0; r < repeats; ++r)
    for (std::size_t v = 0; v < cells.size(); ++v) {
      const double n = static_cast<double>(cells[v].state().particles.size());
      const auto t0 = std::chrono::steady_clock::now();
      engine_block(cells[v], steps);
      const auto t1 = std::chrono::steady_clock::now();
      ns[v].push_back(std::chrono::duration<double, std::nano>(t1 - t0).count() / (static_cast<double>(steps) * n));
    }
  std::printf("particles %.0f\n", particles);
  for (std::size_t v = 0; v < cells.size(); ++v) {
    const char* name = names[v].c_str();
    std::vector<double> ratio;
    for (int r = 0; r < repeats; ++r) ratio.push_back(ns[v][r] / ns[0][r]);
    const auto& st = cells[v].state();
    const double n = static_cast<double>(st.particles.size());
    std::printf("ns_per_particle_step_%s %.2f\n", name, median(ns[v]));
    std::printf("ratio_to_full_%s %.3f\n", name, median(ratio));
    std::printf("list_pairs_per_disk_%s %.2f\n", name, static_cast<double>(st.list.pair_count()) / n);
    // Touching pairs at the last recorded step.
    std::printf("contacts_per_disk_%s %.2f\n", name, static_cast<double>(cells[v].statistics().contacts) / n);
    const auto builds = std::max<std::uint64_t>(1, st.list.builds - builds_before[v]);
    std::printf("timed_steps_per_build_%s %.0f\n", name,
                static_cast<double>(steps) * repeats / static_cast<double>(builds));
    std::printf("verlet_skin_%s %.4g\n", name, st.list.skin);
  }
  return 0;
}

// The savings of the lighter scenes on equal contacts: copies of one prepared cell
// (prepared with the scene's μ and rotation), one per variant. A frictionless copy of a
// frictional packing does not keep its contacts: it gives way under the load.
int variants(const ShearCell& prepared, long steps, int repeats) {
  std::vector<ShearCell> cells;
  cells.reserve(std::size(scene_variants));
  for (const Variant& v : scene_variants) {
    SceneParameters scene = prepared.scene();
    CellState state = prepared.state();
    if (!v.friction) {
      scene.material.contact.friction = 0;
      std::fill(state.list.history.begin(), state.list.history.end(), 0.0);
    }
    if (!v.rotation) {
      scene.material.rotation = false;
      std::fill(state.particles.spin.begin(), state.particles.spin.end(), 0.0);
    }
    cells.emplace_back(scene, std::move(state));
  }
  std::vector<std::string> names;
  for (const Variant& v : scene_variants) names.emplace_back(v.name);
  return compare_variants(cells, names, steps, repeats);
}

// The lighter scenes as a user runs them: each variant of `base` prepared on its own
// (compression and relaxation, to rest), then sheared in turns. Each packs as its
// friction and rotation make it, so this is what each scene costs. With a skin per disk,
// a copy of each cell with one skin for all (`<variant>_one_skin`) takes its turn too.
int scenes(const SceneParameters& base, long steps, int repeats) {
  std::vector<ShearCell> cells;
  std::vector<std::string> names;
  cells.reserve(2 * std::size(scene_variants));
  for (const Variant& v : scene_variants) {
    SceneParameters scene = base;
    if (!v.friction) scene.material.contact.friction = 0;
    scene.material.rotation = v.rotation;
    Protocol run(scene);
    prepare_for_shear(run, std::string("_") + v.name);
    cells.push_back(run.cell());
    names.emplace_back(v.name);
  }
  if (base.integration.skin_per_disk)
    for (std::size_t v = 0; v < std::size(scene_variants); ++v) {
      SceneParameters scene = cells[v].scene();
      scene.integration.skin_per_disk = false;
      cells.emplace_back(scene, cells[v].state());
      names.push_back(names[v] + "_one_skin");
    }
  return compare_variants(cells, names, steps, repeats);
}

}  // namespace

int main(int argc, char** argv) {
  int disks = 1600, repeats = 5, tile = 0, scaling_tile = 0;
  std::vector<int> threads{1};
  double skin = -1;
  double length = 80, friction = 0.5, shear_velocity = 5e-4, settle_time = 20;
  long steps = 20000;
  bool rotation = true, length_given = false, kinematics = true, two = false, variants_only = false, tall = false,
       scenes_only = false, skin_per_disk = true;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&]() -> const char* {
      if (i + 1 >= argc) {
        std::fprintf(stderr, "%s needs a value\n", a.c_str());
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--disks")
      disks = std::atoi(next());
    else if (a == "--length") {
      length = std::atof(next());
      length_given = true;
    } else if (a == "--steps")
      steps = std::atol(next());
    else if (a == "--repeats")
      repeats = std::atoi(next());
    else if (a == "--friction")
      friction = std::atof(next());
    else if (a == "--no-rotation")
      rotation = false;
    else if (a == "--no-kinematics")
      kinematics = false;
    else if (a == "--threads") {
      threads.clear();
      for (std::string list = next(); !list.empty();) {
        const std::size_t comma = list.find(',');
        threads.push_back(std::atoi(list.substr(0, comma).c_str()));
        list = comma == std::string::npos ? "" : list.substr(comma + 1);
      }
      if (threads.empty() || *std::min_element(threads.begin(), threads.end()) < 1) {
        std::fprintf(stderr, "--threads needs counts >= 1, as T or T1,T2,...\n");
        return 2;
      }
    } else if (a == "--skin")
      skin = std::atof(next());
    else if (a == "--shear-velocity")
      shear_velocity = std::atof(next());
    else if (a == "--tile")
      tile = std::atoi(next());
    else if (a == "--scaling")
      scaling_tile = std::atoi(next());
    else if (a == "--settle-time")
      settle_time = std::atof(next());
    else if (a == "--two-cells")
      two = true;
    else if (a == "--variants")
      variants_only = true;
    else if (a == "--scenes")
      scenes_only = true;
    else if (a == "--tall")
      tall = true;
    else if (a == "--no-skin-per-disk")
      skin_per_disk = false;
    else if (a == "--help") {
      std::fputs(usage, stdout);
      return 0;
    } else {
      std::fprintf(stderr, "unknown argument %s\n%s", a.c_str(), usage);
      return 2;
    }
  }
  if (!length_given) length = 80 * std::sqrt(disks / 1600.0);  // the paper cell's aspect ratio

  SceneParameters scene = shear_benchmark_scene(friction, shear_velocity);
  scene.cell.disk_count = disks;
  scene.cell.length = length;
  scene.material.rotation = rotation;
  scene.output.contact_kinematics = kinematics;
  scene.integration.skin_per_disk = skin_per_disk;
  if (skin > 0) {  // a fixed skin, for the skin sweep
    scene.integration.verlet_skin = skin;
    scene.integration.adaptive_skin = false;
  }
  if (scenes_only) return scenes(scene, steps, repeats);
  Protocol run(scene);
  prepare_for_shear(run);
  run.set_threads(threads.front());
  if (two) return two_cells(run.cell(), steps, repeats);
  if (variants_only) return variants(run.cell(), steps, repeats);
  if (tile > 0) return tiled(run, scene, tile, tall, threads, steps, repeats, settle_time);
  if (scaling_tile > 0) return scaling(run, scene, scaling_tile, tall, steps, repeats, settle_time);
  auto advance = [&](long count) {
    run.advance(count);
    run.pending_snapshots.clear();
  };
  return time_and_report(
      advance, [&](int t) { run.set_threads(t); }, run.cell(), disks, threads, steps, repeats);
}
