// A small shear cell through Gouge's C++ API, written to run.h5 and coarse-grained:
// the downstream example (docs/install.md). It prints the time-averaged velocity
// profile of the shear stage and exits 1 unless the profile goes from the bottom plate's
// -v0 to the top plate's +v0, as a sheared layer's must.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "dem/io/run_file.hpp"
#include "dem/protocol.hpp"
#include "dem/scene.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/run_input.hpp"
#include "io/run_identity.hpp"
#include "io/version.hpp"

namespace dem = gouge::dem;
namespace cg = gouge::homogenization;

int main(int argc, char** argv) {
  const std::filesystem::path out = argc > 1 ? argv[1] : "downstream_output";
  std::filesystem::create_directories(out);
  std::printf("Gouge %s, a 200-disk cell sheared to strain 0.2\n", gouge::version);

  dem::SceneParameters scene;
  scene.cell.disk_count = 200;
  scene.cell.length = 30;
  scene.loading.shear_velocity = 1e-3;
  scene.protocol.preparation_viscosity = 1e-2;
  scene.protocol.compression_time = 500;
  scene.protocol.relaxation_max_time = 3000;
  scene.protocol.shear_strain = 0.2;
  scene.output.snapshots_per_strain = 100;

  dem::Protocol run(scene);
  std::vector<dem::Snapshot> snapshots;
  while (!run.finished()) {
    run.advance(20000);
    for (dem::Snapshot& s : run.pending_snapshots) snapshots.push_back(std::move(s));
    run.pending_snapshots.clear();
    std::printf("  %-11s %3.0f %%\n", dem::stage_name(run.stage()), 100 * run.stage_progress());
  }
  const std::filesystem::path run_file = out / "run.h5";
  gouge::io::write_run_file(run_file, "", run, gouge::io::summarize(run, "finished"), snapshots,
                            gouge::io::new_run_id());

  // The shear stage's second half, as `gouge cg run.h5 --strain-window 0.1 0.2` would.
  const cg::RunInput input = cg::read_run_input(run_file);
  cg::CoarseGrainOptions options;
  options.per_snapshot = false;
  options.window.kind = cg::TimeWindow::Kind::strain;
  options.window.strain_lo = 0.1;
  options.window.strain_hi = 0.2;
  const cg::CoarseGrainResult fields = cg::coarse_grain(input, options);

  const std::vector<double>& u = fields.profile_mean[cg::Field::velocity_x];
  const std::vector<double>& phi = fields.profile_mean[cg::Field::solid_fraction];
  std::printf("%8s %12s %8s\n", "y", "u_x / v0", "phi");
  for (int k = 0; k < fields.profile.n; k += 4)
    if (phi[k] > 0.05)  // the bins inside the layer
      std::printf("%8.2f %12.3f %8.3f\n", fields.profile.y(k), u[k] / scene.loading.shear_velocity, phi[k]);

  // The layer's bulk (solid fraction above half the densest value), bottom to top.
  double densest = 0;
  for (double p : phi) densest = std::max(densest, p);
  int first = -1, last = -1;
  for (int k = 0; k < fields.profile.n; ++k)
    if (phi[k] > 0.5 * densest) {
      if (first < 0) first = k;
      last = k;
    }
  const double v0 = scene.loading.shear_velocity, bottom = u[first] / v0, top = u[last] / v0;
  std::printf("u_x / v0 from %.2f at the bottom to %.2f at the top (the plates: -1 and +1)\n", bottom, top);
  const bool sheared = bottom < -0.5 && top > 0.5;
  std::puts(sheared ? "ok: the layer is sheared between its plates" : "FAILED: the profile does not span the plates");
  return sheared ? 0 : 1;
}
