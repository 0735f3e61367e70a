#include "cg_helpers.hpp"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <random>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "dem/io/run_file.hpp"
#include "dem/protocol.hpp"
#include "apps/cg_command.hpp"

namespace gouge::testing {

namespace {
// Free disks at rest in the shear stage: every per-disk array sized to the positions.
dem::Snapshot at_rest(dem::Snapshot s) {
  const std::size_t n = s.x.size();
  s.vx.assign(n, 0);
  s.vy.assign(n, 0);
  s.spin.assign(n, 0);
  s.displacement_x.assign(n, 0);
  s.displacement_y.assign(n, 0);
  s.kind.assign(n, 0);
  s.stage = 2;
  return s;
}
}  // namespace

dem::Snapshot random_packing(double length, double height, int disks, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1);
  dem::Snapshot s;
  int tries = 0;
  while (static_cast<int>(s.x.size()) < disks) {
    if (++tries > 1000000) throw std::runtime_error("random_packing: too dense");
    const double r = 0.25 + 0.5 * u(rng), x = u(rng) * length, y = r + u(rng) * (height - 2 * r);
    bool free = true;
    for (std::size_t p = 0; p < s.x.size() && free; ++p) {
      double dx = s.x[p] - x;
      if (dx > 0.5 * length) dx -= length;
      if (dx < -0.5 * length) dx += length;
      const double dy = s.y[p] - y;
      free = dx * dx + dy * dy >= (r + s.radius[p]) * (r + s.radius[p]);
    }
    if (!free) continue;
    s.x.push_back(x);
    s.y.push_back(y);
    s.radius.push_back(r);
  }
  return at_rest(std::move(s));
}

dem::Snapshot triangular_lattice(double length, double height, double radius) {
  dem::Snapshot s;
  const int per_row = static_cast<int>(std::lround(length / (2 * radius)));
  for (int row = 0; radius + row * std::sqrt(3.0) * radius <= height - radius; ++row)
    for (int k = 0; k < per_row; ++k) {
      s.x.push_back(std::fmod((2 * k + (row % 2)) * radius, length));
      s.y.push_back(radius + row * std::sqrt(3.0) * radius);
      s.radius.push_back(radius);
    }
  return at_rest(std::move(s));
}

void add_neighbour_contacts(dem::Snapshot& s, double length, double factor, double fn, double ft) {
  for (std::uint32_t i = 0; i < s.x.size(); ++i)
    for (std::uint32_t j = i + 1; j < s.x.size(); ++j) {
      double dx = s.x[j] - s.x[i];
      if (dx > 0.5 * length) dx -= length;
      if (dx < -0.5 * length) dx += length;
      const double dy = s.y[j] - s.y[i], reach = factor * (s.radius[i] + s.radius[j]);
      if (dx * dx + dy * dy >= reach * reach) continue;
      s.contact_i.push_back(i);
      s.contact_j.push_back(j);
      s.normal_force.push_back(fn);
      s.tangential_force.push_back(ft);
      s.tangential_displacement.push_back(0);
      s.sliding.push_back(0);
    }
}

void write_minimal_run_file(const std::filesystem::path& path, const std::vector<dem::Snapshot>& snapshots,
                            double length, const std::string& parameters, double density) {
  const io::Hdf5Object f = io::create_file(path);
  f.set_attribute("format", std::string("gouge-dem-run 1"));
  f.set_attribute("run_id", std::string("minimal-test-run"));
  f.set_attribute("parameters", parameters);
  const io::Hdf5Object ts = f.create_group("timeseries");
  ts.set_attribute("cell_length", length);
  if (density > 0) ts.set_attribute("density", density);
  ts.write("time", std::vector<double>{0.0});
  const io::Hdf5Object snaps = f.create_group("snapshots");
  for (std::size_t k = 0; k < snapshots.size(); ++k)
    io::write_snapshot(snaps.create_group(io::snapshot_name(k)), snapshots[k]);
}

const SharedRun& shared_run() {
  static const SharedRun run = [] {
    SharedRun r;
    r.file = std::filesystem::path(GOUGE_CG_TEST_DIR) / "shared_run" / "run.h5";
    r.pressure = 1e-3;
    r.shear_velocity = 5e-4;
    r.friction = 0.5;
    // Remake when missing or older than this test executable (the engine may have changed).
    std::error_code ec;
    const auto exe = std::filesystem::read_symlink("/proc/self/exe", ec);
    const bool fresh = std::filesystem::exists(r.file) &&
                       (ec || std::filesystem::last_write_time(r.file) >= std::filesystem::last_write_time(exe));
    if (fresh) return r;
    dem::SceneParameters scene;
    scene.cell.disk_count = 400;
    scene.cell.length = 40;
    scene.cell.seed = 1;
    scene.material.contact.friction = r.friction;
    scene.material.rotation = true;
    scene.loading.pressure = r.pressure;
    scene.loading.shear_velocity = r.shear_velocity;
    scene.protocol.preparation_viscosity = 0.01;
    scene.protocol.compression_time = 2000;
    scene.protocol.relaxation_kinetic_energy = 1e-10;
    scene.protocol.relaxation_max_time = 50000;
    scene.protocol.shear_strain = 0.6;
    scene.output.samples_per_strain = 1000;
    scene.output.snapshots_per_strain = 40;
    scene.output.vtk = false;
    scene.output.contact_kinematics = true;
    dem::Protocol protocol(scene);
    std::vector<dem::Snapshot> snapshots;
    while (!protocol.finished()) {
      protocol.advance(100000);
      for (auto& s : protocol.pending_snapshots) snapshots.push_back(std::move(s));
      protocol.pending_snapshots.clear();
    }
    const std::string text =
        "# the shared coarse-graining test run (tests/homogenization/cg_helpers.cpp)\n"
        "subsection Material\n  set Density = 1\nend\n";
    std::filesystem::create_directories(r.file.parent_path());
    // Unique temporary name, then rename: safe if two test processes make it at once.
    const auto tmp = r.file.parent_path() / ("run." + std::to_string(::getpid()) + ".h5");
    io::write_run_file(tmp, text, protocol, io::summarize(protocol, "finished"), snapshots, "shared-test-run");
    std::filesystem::rename(tmp, r.file);
    return r;
  }();
  return run;
}

std::filesystem::path fresh_directory(const std::string& name) {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const auto dir =
      std::filesystem::temp_directory_path() /
      ("gouge_cg_" + name + "_" + (info ? std::string(info->name()) : "") + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_cg(const std::vector<std::string>& args) {
  std::vector<std::string> a{"cg"};
  a.insert(a.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (auto& s : a) argv.push_back(s.data());
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = apps::cg_main(static_cast<int>(argv.size()), argv.data());
  CommandResult r{code, ::testing::internal::GetCapturedStdout(), ::testing::internal::GetCapturedStderr()};
  return r;
}

}  // namespace gouge::testing
