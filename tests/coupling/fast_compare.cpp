// `gouge compare` (coupling/compare.hpp, apps/compare_command.hpp): a DEM that is the
// FE continuum seen through the observation operator compares with zero discrepancy
// (every sign, scale, frame and window convention on the way); the block bootstrap's
// interval has the spread of independent repetitions; the boundary-layer fit recovers
// its decay length; bad inputs are refused with the file named and nothing written;
// corrupt fe.h5, fields.h5 and run.h5 (a valid file, one thing altered through the
// project's HDF5 layer) are refused by their readers naming the dataset, and gouge
// compare exits 2 on them.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <filesystem>
#include <iostream>
#include <functional>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "apps/compare_command.hpp"
#include "continuum/fe_hdf5.hpp"
#include "coupling/band_width.hpp"
#include "coupling/compare.hpp"
#include "coupling/observation.hpp"
#include "homogenization/coarse_grain.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "homogenization/kernel.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

namespace gouge::coupling {
namespace {

namespace fs = std::filesystem;
using continuum::Profile;
using homogenization::Field;

// A continuum shear layer and its DEM "observation", built independently of compare():
// the DEM side is written in the DEM's conventions (compression positive, W a rate,
// velocities ±v0) from the FE fields through the operator.
struct Synthetic {
  double H = 20, L = 16, V = 2e-6, p0_fe = 0.001;           // FE
  double v0 = 5e-4, p0_dem = 0.002, wall = 0.5, uy = -0.1;  // DEM
  double s = 1.5;                                           // band's s
  homogenization::FieldsFile dem;
  io::RunRecord run;
  continuum::FeFileContent fe;

  double gamma_dot(double y) const {
    return V / (std::sqrt(2 * M_PI) * s) * std::exp(-(y - 0.5 * H) * (y - 0.5 * H) / (2 * s * s));
  }

  Synthetic() {
    const std::vector<double> levels = gauss_levels(40, 3, H);
    // FE: 20 shear steps to γ = 1 (over the layer's height under p0, H + uy: the pressure
    // step compacts the unloaded H by uy), steady kinematics, a shear stress that grows with γ.
    fe.status = "completed";
    fe.completed = true;
    fe.length = L;
    fe.height = H;
    fe.normal_pressure = p0_fe;
    for (int k = 0; k <= 20; ++k) {
      const double gamma = 0.05 * k;
      continuum::LoadStepRecord r;
      r.step = static_cast<unsigned>(k);
      r.top_displacement = gamma * (H + uy);
      r.time = r.top_displacement / V;
      r.top_displacement_y = uy;
      r.force_x = (0.2 + 0.1 * gamma) * p0_fe * L;
      r.force_y = -p0_fe * L;
      fe.steps.push_back(r);
      continuum::Profiles p;
      p.y = levels;
      for (auto& v : p.values) v.assign(levels.size(), 0);
      for (std::size_t i = 0; i < levels.size(); ++i) {
        const double y = levels[i];
        const double rate = k == 0 ? 0 : 1;
        p[Profile::velocity_x][i] = rate * V * 0.5 * (1 + std::erf((y - 0.5 * H) / (std::sqrt(2.0) * s)));
        p[Profile::shear_strain_rate][i] = rate * gamma_dot(y);
        // spin: half the vorticity's rate, plus a boundary layer at each plate
        p[Profile::spin][i] =
            rate * (-0.5 * gamma_dot(y) + 0.2 * V / H * (std::exp(-y / 1.5) + std::exp(-(H - y) / 1.5)));
        p[Profile::stress_xy][i] = (0.2 + 0.1 * gamma) * p0_fe;  // tension positive: the traction on y planes
        p[Profile::stress_yx][i] = (0.18 + 0.1 * gamma) * p0_fe;
        p[Profile::stress_yy][i] = -p0_fe;
        p[Profile::stress_xx][i] = -0.9 * p0_fe;
      }
      fe.profiles.push_back(p);
    }
    // DEM run: shear stage to γ = 1, samples between the FE steps' bin edges, μ* and h
    // with an alternating noise that cancels in every FE step's interval.
    run.path = "synthetic-run.h5";
    run.shear_velocity = v0;
    run.pressure = p0_dem;
    run.cell_length = L;
    for (int i = 0; i < 1000; ++i) {
      const double gamma = 0.001 * i + 0.0005, sign = i % 2 == 0 ? 1 : -1;
      run.shear_strain.push_back(gamma);
      run.mu_eff.push_back(0.2 + 0.1 * gamma + 0.01 * sign);
      run.plate_bottom_y.push_back(wall);
      run.plate_top_y.push_back(wall + H + uy + 0.002 * sign);
    }
    // DEM fields: 9 snapshots on the FE steps 0.3 … 0.7; bins across the walls. The FE's
    // levels are those of the unloaded H, compacted uniformly to the gap.
    const double gap = H + uy;
    const LayerMap map = LayerMap::aligned_mid_planes(gap, wall, wall + gap);
    dem.kernel = "gaussian";
    dem.width = 1.0;
    dem.gaussian_cutoff = 3;
    const homogenization::Kernel kernel(homogenization::KernelType::gaussian, 1.0, 3.0);
    dem.support_1d = dem.support_2d = kernel.support_1d();
    dem.mean_radius = 0.5;
    dem.profile.length = L;
    dem.profile.n = 100;
    dem.profile.y_lo = -2;
    dem.profile.y_hi = H + 3;
    for (int b = 0; b < dem.profile.n; ++b) dem.profile_y.push_back(dem.profile.y(b));
    const std::size_t n = dem.profile_y.size();
    const ObservationOperator observe(kernel, map, loaded_levels(levels, H, gap), dem.profile_y);
    const double dem_rate = 2 * v0 / gap, fe_rate = V / gap;
    for (auto& f : dem.profile_mean) f.assign(n, 0);
    std::vector<homogenization::Fields> snaps;
    for (int k = 6; k <= 14; ++k) {
      homogenization::SnapshotInfo info;
      info.shear_strain = 0.05 * k;
      dem.window.push_back(info);
      const continuum::Profiles& p = fe.profiles[static_cast<std::size_t>(k)];
      homogenization::Fields f;
      for (auto& v : f) v.assign(n, std::nan(""));
      std::vector<double> u = p[Profile::velocity_x], w = p[Profile::spin];
      for (std::size_t i = 0; i < u.size(); ++i) {
        u[i] = (u[i] - 0.5 * V) * (2 * v0 / V);  // the DEM plates move at ±v0
        w[i] += 0.5 * p[Profile::shear_strain_rate][i];
      }
      const auto R = KernelNormalisation::renormalised, P = KernelNormalisation::plain;
      f[Field::velocity_x] = observe.apply(u, R);
      f[Field::velocity_gradient_yx] = observe.apply(p[Profile::shear_strain_rate], R);
      f[Field::spin] = observe.apply(p[Profile::spin], R);
      f[Field::cosserat_rotation] = observe.apply(w, R);
      f[Field::stress_yx] = observe.apply(p[Profile::stress_xy], P);
      f[Field::stress_xy] = observe.apply(p[Profile::stress_yx], P);
      f[Field::stress_yy] = observe.apply(p[Profile::stress_yy], P);
      f[Field::stress_xx] = observe.apply(p[Profile::stress_xx], P);
      for (double& x : f[Field::velocity_gradient_yx]) x *= dem_rate / fe_rate;
      for (double& x : f[Field::spin]) x *= dem_rate / fe_rate;
      for (double& x : f[Field::cosserat_rotation]) x *= dem_rate / fe_rate;
      for (const Field s : {Field::stress_yx, Field::stress_xy, Field::stress_yy, Field::stress_xx})
        for (double& x : f[s]) x *= -p0_dem / p0_fe;  // compression positive
      snaps.push_back(f);
    }
    // The mean over the snapshots; per-snapshot noise of known size on top for the bootstrap.
    for (std::size_t field = 0; field < homogenization::field_count; ++field)
      for (std::size_t b = 0; b < n; ++b) {
        double m = 0;
        for (const auto& f : snaps) m += f[field][b];
        dem.profile_mean[field][b] = m / static_cast<double>(snaps.size());
      }
    std::mt19937 generator(3);
    std::normal_distribution<double> noise(0, 1);
    for (auto& f : snaps)
      for (std::size_t b = 0; b < n; ++b) f[Field::velocity_x][b] += 0.01 * v0 * noise(generator);
    dem.profile_snapshots = snaps;
    dem.has_profile_noise = true;
    for (std::size_t field = 0; field < homogenization::field_count; ++field) {
      const double scale = std::abs(dem.profile_mean[field][n / 2]) + 1e-30;
      dem.profile_noise.standard_error[field].assign(n, 0.01 * scale);
      dem.profile_noise.block_length[field] = 2;
    }
    dem.profile_noise.snapshots = snaps.size();
  }
};

CompareOptions options() {
  CompareOptions o;
  o.replicates = 40;
  o.fields_path = "synthetic-fields.h5";
  o.fe_path = "synthetic-fe.h5";
  return o;
}

TEST(Compare, TheContinuumItselfComparesWithZeroDiscrepancy) {
  const Synthetic s;
  const CompareResult r = compare(s.dem, s.run, s.fe, options());
  EXPECT_TRUE(r.steps_coincide);
  EXPECT_EQ(r.fe_steps, (std::vector<std::size_t>{6, 7, 8, 9, 10, 11, 12, 13, 14}));
  EXPECT_NEAR(r.offset, s.wall, 1e-12);  // the FE layer under p0 fills the DEM's gap
  EXPECT_NEAR(r.fe_gap, s.H + s.uy, 1e-12);
  ASSERT_EQ(r.profiles.size(), 8u);
  for (const ProfileComparison& p : r.profiles) {
    EXPECT_GT(p.discrepancy.points, 40u) << p.name;
    EXPECT_LT(p.discrepancy.rms_z, 1e-8) << p.name;
  }
  // The scales: velocity −1/2 … 1/2 of V, shear stress −(0.2 + 0.1 × 0.5).
  const auto& u = r.profiles[0].fe;
  EXPECT_NEAR(u.back(), 0.5, 1e-6);
  EXPECT_NEAR(r.profiles[4].fe[r.y.size() / 2], -0.25, 1e-9);
  EXPECT_NEAR(r.profiles[6].fe[r.y.size() / 2], 1.0, 1e-9);
  EXPECT_LT(r.curves.mu.rms_z, 1e-6);
  EXPECT_LT(r.curves.h.rms_z, 1e-6);
  EXPECT_EQ(r.curves.mu.points, 19u);  // the last FE step (γ = 1) lies beyond the last DEM sample
  for (std::size_t d = 0; d < 4; ++d) EXPECT_NEAR(r.bands.fe[d], r.bands.dem[d].value, 1e-6 * s.H);
  EXPECT_NEAR(r.bottom.fe_lambda, r.bottom.dem.value, 1e-6);
  EXPECT_NEAR(r.top.fe_lambda, r.top.dem.value, 1e-6);
}

TEST(Compare, AWrongSignOrFrameShows) {
  Synthetic s;
  for (double& x : s.dem.profile_mean[Field::stress_yx]) x = -x;                // tension positive: the FE's sign
  for (double& x : s.dem.profile_mean[Field::velocity_x]) x += 0.5 * 2 * s.v0;  // bottom plate fixed
  const CompareResult r = compare(s.dem, s.run, s.fe, options());
  EXPECT_GT(r.profiles[0].discrepancy.rms_z, 10);
  EXPECT_GT(r.profiles[4].discrepancy.rms_z, 10);
}

TEST(Compare, RefusesInputsThatCannotBeCompared) {
  const auto refuses = [](const Synthetic& s, const std::string& needle) {
    try {
      compare(s.dem, s.run, s.fe, options());
      ADD_FAILURE() << "accepted; expected an error with '" << needle << "'";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(needle), std::string::npos) << e.what();
    }
  };
  {
    Synthetic s;
    s.fe.completed = false;
    s.fe.status = "stopped: load step cuts exhausted";
    refuses(s, "synthetic-fe.h5: the FE run is not finished");
  }
  {
    Synthetic s;
    s.fe.length = 2 * s.L;
    refuses(s, "different cells: DEM cell length");
  }
  {
    Synthetic s;
    s.fe.height = 1.2 * s.H;
    refuses(s, "mean gap over the window");
  }
  {
    Synthetic s;
    s.fe.steps.resize(10);
    s.fe.profiles.resize(10);
    refuses(s, "short of the DEM window");
  }
  {
    Synthetic s;
    s.dem.profile_snapshots.clear();
    refuses(s, "no per-snapshot profiles");
  }
  {
    Synthetic s;
    s.dem.has_profile_noise = false;
    refuses(s, "no /profile_error");
  }
}

TEST(Compare, BlockBootstrapGivesTheStandardErrorOfIndependentSnapshots) {
  // N independent values of standard deviation 1: the mean's error is 1/√N, and the
  // 68 % interval's half width too. Blocks of 1 and of 4 (independent data) alike.
  const std::size_t N = 400;
  std::mt19937 generator(11);
  std::normal_distribution<double> noise(0, 1);
  std::vector<double> x(N);
  for (double& v : x) v = noise(generator);
  for (const std::size_t block : {1u, 4u}) {
    const auto reps = block_bootstrap(N, block, 2000, 5, [&](const std::vector<std::size_t>& chosen) {
      double m = 0;
      for (const std::size_t i : chosen) m += x[i];
      return std::vector<double>{m / static_cast<double>(chosen.size())};
    });
    std::vector<double> means;
    for (const auto& r : reps) means.push_back(r[0]);
    const auto ci = interval_68(means);
    EXPECT_NEAR(0.5 * (ci[1] - ci[0]), 1 / std::sqrt(double(N)), 0.15 / std::sqrt(double(N))) << "block " << block;
  }
}

TEST(Compare, BandWidthIntervalHasTheSpreadOfRepeatedRuns) {
  // Snapshots: an erf band (s = 2) plus independent noise σ per bin. The bootstrap's 68 %
  // interval of the erf-fit width from one window against the spread of the width over
  // 40 independent windows: within 35 % (the interval from 30 snapshots is itself
  // uncertain by about 1/√(2 × 30) and the spread from 40 windows by 11 %).
  const double s = 2.0, sigma = 0.05;
  const std::size_t N = 30;
  std::vector<double> y;
  for (int b = 0; b < 80; ++b) y.push_back(-10 + 20.0 * (b + 0.5) / 80);
  std::mt19937 generator(7);
  std::normal_distribution<double> noise(0, 1);
  const auto window = [&]() {
    std::vector<std::vector<double>> snaps(N, std::vector<double>(y.size()));
    for (auto& p : snaps)
      for (std::size_t b = 0; b < y.size(); ++b)
        p[b] = std::erf(y[b] / (std::sqrt(2.0) * s)) + sigma * noise(generator);
    return snaps;
  };
  const std::vector<double> error(y.size(), sigma / std::sqrt(double(N)));
  const auto width_of_mean = [&](const std::vector<std::vector<double>>& snaps,
                                 const std::vector<std::size_t>& chosen) {
    VelocityProfile p{y, std::vector<double>(y.size(), 0), error};
    for (const std::size_t k : chosen)
      for (std::size_t b = 0; b < y.size(); ++b) p.velocity[b] += snaps[k][b] / double(chosen.size());
    return measure_band_widths(p).erf_fit;
  };
  std::vector<std::size_t> all(N);
  for (std::size_t k = 0; k < N; ++k) all[k] = k;
  std::vector<double> repeated;
  for (int run = 0; run < 40; ++run) repeated.push_back(width_of_mean(window(), all));
  double mean = 0, var = 0;
  for (const double w : repeated) mean += w / repeated.size();
  for (const double w : repeated) var += (w - mean) * (w - mean) / (repeated.size() - 1);
  const auto one = window();
  const auto reps = block_bootstrap(N, 1, 300, 9, [&](const std::vector<std::size_t>& chosen) {
    return std::vector<double>{width_of_mean(one, chosen)};
  });
  std::vector<double> widths;
  for (const auto& r : reps) widths.push_back(r[0]);
  const auto ci = interval_68(widths);
  EXPECT_NEAR(mean, 2 * std::sqrt(2 * std::log(2.0)) * s, 0.05);
  EXPECT_NEAR(0.5 * (ci[1] - ci[0]), std::sqrt(var), 0.35 * std::sqrt(var));
}

TEST(Compare, BoundaryLayerFitRecoversTheDecayLength) {
  std::vector<double> d, w;
  for (int i = 0; i < 60; ++i) {
    d.push_back(0.25 * i);
    w.push_back(0.05 + 0.3 * std::exp(-d.back() / 2.5));
  }
  const BoundaryLayerFit f = fit_boundary_layer(d, w, {}, 1.0, 10.0);
  EXPECT_TRUE(f.bounded);
  EXPECT_NEAR(f.lambda, 2.5, 1e-6);
  EXPECT_NEAR(f.amplitude, 0.3, 1e-6);
  EXPECT_NEAR(f.offset, 0.05, 1e-6);
}

TEST(CompareCommand, BadInputExitsTwoAndWritesNothing) {
  const fs::path dir = fs::temp_directory_path() / "gouge_fast_compare_bad_input";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const auto run = [](std::vector<std::string> args) {
    std::vector<char*> argv;
    for (auto& a : args) argv.push_back(a.data());
    return apps::compare_main(static_cast<int>(argv.size()), argv.data());
  };
  const std::string out = (dir / "out").string();
  EXPECT_EQ(run({"compare", (dir / "missing_fe.h5").string(), (dir / "missing_fields.h5").string(), "--output", out}),
            2);
  EXPECT_EQ(run({"compare", (dir / "missing_fe.h5").string(), "--output", out}), 2);  // no FIELDS.h5
  // An FE file that is no FE file.
  { io::create_file(dir / "not_fe.h5"); }
  EXPECT_EQ(run({"compare", (dir / "not_fe.h5").string(), (dir / "missing_fields.h5").string(), "--output", out}), 2);
  EXPECT_EQ(run({"compare", "--replicates", "three", "a.h5", "b.h5"}), 2);
  EXPECT_EQ(run({"compare", "--help"}), 0);
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// --- Corrupt inputs ----------------------------------------------------------------

io::Hdf5Object open_for_writing(const fs::path& path) {
  return {H5Fopen(path.c_str(), H5F_ACC_RDWR, H5P_DEFAULT), H5Fclose, path.string()};
}

// Dataset `name` (a path in the file) replaced by `change` of its values, written with
// `columns` columns (the steps x levels profile written with `steps` columns is transposed).
void edit(const io::Hdf5Object& f, const std::string& group, const std::string& name,
          const std::function<void(std::vector<double>&)>& change, std::size_t columns) {
  const io::Hdf5Object g = f.open_group(group);
  std::vector<double> v = g.read<double>(name);
  change(v);
  H5Ldelete(g.id(), name.c_str(), H5P_DEFAULT);
  g.write(name, v, columns);
}

void set_root(const io::Hdf5Object& f, const std::string& name, const std::string& value) {
  H5Adelete(f.id(), name.c_str());
  f.set_attribute(name, value);
}
void set_root(const io::Hdf5Object& f, const std::string& name, double value) {
  H5Adelete(f.id(), name.c_str());
  f.set_attribute(name, value);
}

struct Corruption {
  std::string what;
  std::function<void(const io::Hdf5Object&)> corrupt;
};

fs::path fresh(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("gouge_fast_compare_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

struct CompareRun {
  int code;
  std::string err;  // what gouge compare wrote to stderr
};

CompareRun run_compare(std::vector<std::string> args) {
  args.insert(args.begin(), "compare");
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  ::testing::internal::CaptureStderr();
  const int code = apps::compare_main(static_cast<int>(argv.size()), argv.data());
  const std::string err = ::testing::internal::GetCapturedStderr();
  std::cerr << err;
  return {code, err};
}

// The Synthetic's DEM fields as gouge cg writes them (a 1 x 1 grid: compare reads the
// profile), so that a command refused on another input is not refused on this one.
void write_synthetic_fields(const fs::path& path, const Synthetic& s) {
  homogenization::CoarseGrainResult r;
  r.kernel = homogenization::Kernel(homogenization::KernelType::gaussian, s.dem.width, s.dem.gaussian_cutoff);
  r.fields = homogenization::all_fields();
  r.grid = homogenization::Grid2D{s.dem.profile.length, s.dem.profile.y_lo, s.dem.profile.y_hi, 1, 1};
  r.profile = s.dem.profile;
  r.window = s.dem.window;
  for (auto& f : r.grid_mean) f.assign(1, 0.0);
  r.profile_mean = s.dem.profile_mean;
  r.profile_snapshots = s.dem.profile_snapshots;
  r.mean_radius = s.dem.mean_radius;
  r.has_profile_noise = s.dem.has_profile_noise;
  r.profile_noise = s.dem.profile_noise;
  homogenization::write_fields_file(path, r, "synthetic-run.h5", "", "synthetic");
}

// The synthetic FE layer as gouge fe writes it; each case alters a copy. read_fe_file
// refuses it naming the file and the dataset; gouge compare, given a valid fields file,
// exits 2 on it with the same on stderr.
TEST(CompareCommand, ACorruptFeFileIsRefusedNamingTheDataset) {
  const fs::path dir = fresh("corrupt_fe");
  const Synthetic s;
  const fs::path good = dir / "fe.h5";
  continuum::write_fe_file(good.string(), s.fe);
  ASSERT_EQ(continuum::read_fe_file(good.string()).steps.size(), s.fe.steps.size());
  // A valid fields file beside them: gouge compare's exit 2 is then the FE file's.
  const fs::path fields = dir / "fields.h5";
  write_synthetic_fields(fields, s);
  ASSERT_NO_THROW(homogenization::read_fields_file(fields, true));
  const std::size_t steps = s.fe.steps.size(), levels = s.fe.profiles.front().y.size();
  const std::string n = std::to_string(steps), l = std::to_string(levels);
  const auto keep = [](std::vector<double>&) {};
  const double nan = std::numeric_limits<double>::quiet_NaN(), inf = std::numeric_limits<double>::infinity();
  const std::vector<Corruption> cases = {
      {"format is 'gouge-dem-run 1', expected 'gouge-fe'", [](auto& f) { set_root(f, "format", "gouge-dem-run 1"); }},
      {"/profiles/spin has extents " + l + " x " + n + ", expected " + n + " x " + l,
       [&](auto& f) { edit(f, "profiles", "spin", keep, steps); }},  // transposed
      {"/profiles/velocity_x has extents " + std::to_string(steps - 1) + " x " + l,
       [&](auto& f) {
         edit(
             f, "profiles", "velocity_x", [&](auto& v) { v.resize(v.size() - levels); }, levels);
       }},
      {"/load_steps/force_x has extents " + std::to_string(steps - 1) + ", expected " + n,
       [&](auto& f) {
         edit(
             f, "load_steps", "force_x", [](auto& v) { v.pop_back(); }, 1);
       }},
      {"/profiles/stress_xy[3, 5] = nan: expected a finite number",
       [&](auto& f) {
         edit(
             f, "profiles", "stress_xy", [&](auto& v) { v[3 * levels + 5] = nan; }, levels);
       }},
      {"/profiles/y[2] = inf",
       [&](auto& f) {
         edit(
             f, "profiles", "y", [&](auto& v) { v[2] = inf; }, 1);
       }},
      {"/profiles/y[4]",
       [&](auto& f) {
         edit(
             f, "profiles", "y", [](auto& v) { std::swap(v[3], v[4]); }, 1);
       }},
      {"/load_steps/time[1] = nan",
       [&](auto& f) {
         edit(
             f, "load_steps", "time", [&](auto& v) { v[1] = nan; }, 1);
       }},
      {"/load_steps/step[2] = -1: expected a non-negative integer",
       [&](auto& f) {
         edit(
             f, "load_steps", "step", [](auto& v) { v[2] = -1; }, 1);
       }},
      {"/load_steps/newton_iterations[0] = 1e+300",
       [&](auto& f) {
         edit(
             f, "load_steps", "newton_iterations", [](auto& v) { v[0] = 1e300; }, 1);
       }},
      {"@normal_pressure = inf",
       [](auto& f) { set_root(f, "normal_pressure", std::numeric_limits<double>::infinity()); }},
      {"@length = -16", [](auto& f) { set_root(f, "length", -16.0); }},
  };
  int k = 0;
  for (const Corruption& c : cases) {
    SCOPED_TRACE(c.what);
    const fs::path file = dir / ("fe_" + std::to_string(++k) + ".h5");
    fs::copy_file(good, file);
    c.corrupt(open_for_writing(file));
    try {
      continuum::read_fe_file(file.string());
      ADD_FAILURE() << "read_fe_file accepted it";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
    const CompareRun r = run_compare({file.string(), fields.string(), "--output", (dir / "out").string()});
    EXPECT_EQ(r.code, 2) << r.err;
    // Refused for the FE file: stderr names it and the dataset.
    EXPECT_NE(r.err.find("FE.h5 " + file.string()), std::string::npos) << r.err;
    EXPECT_NE(r.err.find(c.what), std::string::npos) << r.err;
    EXPECT_EQ(r.err.find("FIELDS.h5"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// A fields file of another format stops gouge compare with exit 2 naming both formats;
// read_fields_file's own checks are tested in tests/homogenization/fast_bad_input.cpp.
TEST(CompareCommand, AFieldsFileOfAnotherFormatIsRefused) {
  const fs::path dir = fresh("corrupt_fields");
  continuum::write_fe_file((dir / "fe.h5").string(), Synthetic().fe);
  {
    const io::Hdf5Object f = io::create_file(dir / "fields.h5");
    f.set_attribute("format", std::string("gouge-compare 1"));
  }
  ::testing::internal::CaptureStderr();
  std::vector<std::string> args = {"compare", (dir / "fe.h5").string(), (dir / "fields.h5").string(), "--output",
                                   (dir / "out").string()};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  const int code = apps::compare_main(static_cast<int>(argv.size()), argv.data());
  const std::string err = ::testing::internal::GetCapturedStderr();
  EXPECT_EQ(code, 2) << err;
  EXPECT_NE(err.find("format is 'gouge-compare 1', expected 'gouge-cg-fields 1'"), std::string::npos) << err;
  EXPECT_FALSE(fs::exists(dir / "out"));
}

// run.h5's time series as gouge compare reads it (io::read_run_record): the format, one
// value per sample in every column, finite numbers, positive scales.
TEST(CompareCommand, ACorruptRunSeriesIsRefusedNamingTheDataset) {
  const fs::path dir = fresh("corrupt_run");
  const fs::path good = dir / "run.h5";
  {
    const io::Hdf5Object f = io::create_file(good);
    f.set_attribute("format", std::string("gouge-dem-run 1"));
    const io::Hdf5Object ts = f.create_group("timeseries");
    ts.set_attribute("shear_velocity", 5e-4);
    ts.set_attribute("pressure", 1e-3);
    ts.set_attribute("cell_length", 16.0);
    std::vector<double> stage, strain, mu, top, bottom;
    for (int i = 0; i < 20; ++i) {
      stage.push_back(i < 5 ? 1 : 2);
      strain.push_back(i < 5 ? 0 : 0.01 * (i - 5));
      mu.push_back(0.3);
      top.push_back(20);
      bottom.push_back(0.5);
    }
    ts.write("stage", stage);
    ts.write("shear_strain", strain);
    ts.write("mu_eff", mu);
    ts.write("plate_top_y", top);
    ts.write("plate_bottom_y", bottom);
  }
  EXPECT_EQ(io::read_run_record(good).shear_strain.size(), 15u);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const std::vector<Corruption> cases = {
      {"format is 'gouge-dem-checkpoint 1', expected 'gouge-dem-run 1'",
       [](auto& f) { set_root(f, "format", "gouge-dem-checkpoint 1"); }},
      {"/timeseries/mu_eff[7] = nan: expected a finite number",
       [&](auto& f) {
         edit(
             f, "timeseries", "mu_eff", [&](auto& v) { v[7] = nan; }, 1);
       }},
      {"/timeseries/plate_top_y has extents 19, expected 20",
       [&](auto& f) {
         edit(
             f, "timeseries", "plate_top_y", [](auto& v) { v.pop_back(); }, 1);
       }},
      {"/timeseries/shear_strain has extents 10 x 2, expected 20",
       [&](auto& f) {
         edit(
             f, "timeseries", "shear_strain", [](auto&) {}, 2);
       }},
      {"/timeseries@pressure = inf: expected a finite number > 0",
       [](auto& f) {
         const io::Hdf5Object ts = f.open_group("timeseries");
         H5Adelete(ts.id(), "pressure");
         ts.set_attribute("pressure", std::numeric_limits<double>::infinity());
       }},
  };
  int k = 0;
  for (const Corruption& c : cases) {
    SCOPED_TRACE(c.what);
    const fs::path file = dir / ("run_" + std::to_string(++k) + ".h5");
    fs::copy_file(good, file);
    c.corrupt(open_for_writing(file));
    try {
      io::read_run_record(file);
      ADD_FAILURE() << "read_run_record accepted it";
    } catch (const io::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(c.what), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace gouge::coupling
