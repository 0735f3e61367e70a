// Throughput of the coarse-graining (homogenization/coarse_grain.hpp) on one snapshot of
// the paper's 1600-disk cell. Prints one figure per line, `name value`, for scripts:
//   seconds_per_snapshot_grid100x100     grid sums + fields, Gaussian w = mean radius
//   seconds_per_snapshot_grid100x100_lucy / _heaviside
//   seconds_per_snapshot_grid100x100_with_profile   grid + profile (what gouge cg does)
//   seconds_per_snapshot_gridNxN         N = 50, 200, 400 (scaling with grid size)
//   seconds_per_snapshot_disksN          N = 1600, 3200, 6400 disks (the cell tiled along
//                                        x, grid spacing kept: 100 × 100 per 1600 disks)
//   disks, contacts, width
// Each figure is the median of --repeats runs (default 7) of the per-snapshot work
// (discrete quantities, kernel sums, fields), in seconds of this thread's CPU time (one
// core; robust on a shared machine); reading run.h5 and writing are not timed.
//
// usage: gouge_bench_cg [RUN.h5] [--repeats R]
// With RUN.h5 the last snapshot of that run is used; without, a 1600-disk cell (L = 80,
// the paper's defaults) is compressed and relaxed under p0 first (not timed, about a
// minute): its last preparation snapshot is the one timed.
#include <algorithm>
#include <ctime>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "dem/protocol.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/discrete_quantities.hpp"
#include "homogenization/field_sums.hpp"
#include "homogenization/run_input.hpp"

using namespace gouge;
using namespace gouge::homogenization;

namespace {

dem::Snapshot prepared_cell(double& length) {
  dem::SceneParameters scene;  // the paper's defaults: 1600 disks, L = 80
  scene.loading.shear_velocity = 5e-4;
  scene.protocol.preparation_viscosity = 0.01;
  scene.protocol.compression_time = 2000;
  scene.protocol.relaxation_max_time = 50000;  // as examples/shear_cell_quick.prm
  scene.output.vtk = false;
  length = scene.cell.length;
  dem::Protocol run(scene);
  dem::Snapshot last;
  while (run.stage() != dem::Stage::shear) {
    run.advance(1000);
    for (auto& s : run.pending_snapshots) last = std::move(s);  // ends of compression, relaxation
    run.pending_snapshots.clear();
  }
  return last;
}

// The snapshot repeated `copies` times along x (cell length × copies); contacts across
// the seam are re-attached to the neighbouring copy.
dem::Snapshot tiled(const dem::Snapshot& s, double length, int copies) {
  dem::Snapshot t = s;
  if (copies == 1) return t;
  const std::uint32_t n = static_cast<std::uint32_t>(s.x.size());
  auto grow = [&](auto& v) {
    const auto original = v;
    for (int c = 1; c < copies; ++c) v.insert(v.end(), original.begin(), original.end());
  };
  grow(t.y), grow(t.radius), grow(t.vx), grow(t.vy), grow(t.spin), grow(t.kind), grow(t.displacement_x),
      grow(t.displacement_y);
  t.x.clear();
  for (int c = 0; c < copies; ++c)
    for (double x : s.x) t.x.push_back(x + c * length);
  grow(t.normal_force), grow(t.tangential_force), grow(t.tangential_displacement), grow(t.sliding);
  grow(t.cosserat_i), grow(t.cosserat_j), grow(t.rolling), grow(t.dislocation), grow(t.sliding_velocity);
  t.contact_i.clear();
  t.contact_j.clear();
  for (int c = 0; c < copies; ++c)
    for (std::size_t k = 0; k < s.contact_i.size(); ++k) {
      const std::uint32_t i = s.contact_i[k], j = s.contact_j[k];
      int cj = c;
      const double dx = s.x[j] - s.x[i];
      if (dx > 0.5 * length) cj = (c + copies - 1) % copies;  // j is i's left neighbour's image
      if (dx < -0.5 * length) cj = (c + 1) % copies;
      t.contact_i.push_back(i + static_cast<std::uint32_t>(c) * n);
      t.contact_j.push_back(j + static_cast<std::uint32_t>(cj) * n);
    }
  return t;
}

double cpu_seconds() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

// One snapshot onto `grid` (and the profile if bins > 0): the per-snapshot work of
// coarse_grain (discrete quantities, kernel sums, fields), without reading or writing.
double median_seconds(int repeats, const dem::Snapshot& s, const Grid2D& grid, const Kernel& kernel, int bins) {
  std::vector<double> times;
  for (int r = 0; r < repeats; ++r) {
    const double start = cpu_seconds();
    const DiskQuantities disks = disk_quantities(s, 1.0);
    const std::vector<ContactQuantities> contacts = contact_quantities(s, grid.length);
    const Fields f = derive_fields(accumulate(grid, kernel, s, disks, contacts), false);
    if (bins > 0) {
      const Profile profile{grid.length, grid.y_lo, grid.y_hi, bins};
      const Fields p = derive_fields(accumulate(profile, kernel, s, disks, contacts), true);
      if (p[0].empty()) std::abort();
    }
    times.push_back(cpu_seconds() - start);
    if (f[0].empty()) std::abort();
  }
  std::sort(times.begin(), times.end());
  return times[times.size() / 2];
}

}  // namespace

int main(int argc, char** argv) {
  int repeats = 7;
  std::string run_file;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeats" && i + 1 < argc)
      repeats = std::atoi(argv[++i]);
    else if (!a.empty() && a[0] != '-')
      run_file = a;
    else {
      std::fprintf(stderr, "usage: gouge_bench_cg [RUN.h5] [--repeats R]\n");
      return 2;
    }
  }
  double length = 0;
  dem::Snapshot snapshot;
  if (!run_file.empty()) {
    RunInput run = read_run_input(run_file);
    length = run.cell_length;
    snapshot = run.snapshots.back();
  } else {
    snapshot = prepared_cell(length);
  }
  std::printf("disks %zu\ncontacts %zu\n", snapshot.x.size(), snapshot.contact_i.size());

  // The grid the command would use in y (the disks' extent ± the support), 100 × 100.
  CoarseGrainOptions o;
  o.per_snapshot = false;
  o.nx = o.ny = 100;
  const CoarseGrainResult probe = coarse_grain({snapshot}, {0}, length, 1.0, o);
  const Kernel gaussian = probe.kernel;
  Grid2D grid = probe.grid;
  std::printf("width %.4g\n", gaussian.width());
  std::printf("seconds_per_snapshot_grid100x100 %.4g\n", median_seconds(repeats, snapshot, grid, gaussian, 0));
  for (KernelType t : {KernelType::lucy, KernelType::heaviside})
    std::printf("seconds_per_snapshot_grid100x100_%s %.4g\n", kernel_name(t),
                median_seconds(repeats, snapshot, grid, Kernel(t, gaussian.width()), 0));
  std::printf("seconds_per_snapshot_grid100x100_with_profile %.4g\n",
              median_seconds(repeats, snapshot, grid, gaussian, probe.profile.n));
  for (int n : {50, 200, 400}) {
    Grid2D g = grid;
    g.nx = g.ny = n;
    std::printf("seconds_per_snapshot_grid%dx%d %.4g\n", n, n, median_seconds(repeats, snapshot, g, gaussian, 0));
  }
  for (int copies : {1, 2, 4}) {
    Grid2D g = grid;
    g.nx = 100 * copies;
    g.length = length * copies;
    const dem::Snapshot big = tiled(snapshot, length, copies);
    std::printf("seconds_per_snapshot_disks%zu %.4g\n", big.x.size(), median_seconds(repeats, big, g, gaussian, 0));
  }
  return 0;
}
