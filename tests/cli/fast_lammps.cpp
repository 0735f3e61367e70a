// The LAMMPS deck's text and the export record (dem/io/lammps_deck.hpp), without LAMMPS:
// what the deck maps each parameter to, and what the importer refuses in the record. The
// engines' agreement and the dumps are tested with LAMMPS (tests/cli/lammps_test.sh).
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <sstream>

#include "dem/io/lammps_deck.hpp"
#include "dem/packing.hpp"
#include "io/input_error.hpp"

namespace gouge::io {
namespace {

dem::SceneParameters small_scene() {
  dem::SceneParameters s;
  s.cell.disk_count = 60;
  s.cell.length = 16;
  s.material.contact.normal_damping = 0.002;
  s.material.contact.tangential_damping = 0.0005;
  s.material.body_viscosity = 0.01;
  s.loading.shear_velocity = 1e-3;
  s.protocol.shear_strain = 0.5;
  return s;
}

std::string line_starting(const std::string& text, const std::string& start) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line))
    if (line.starts_with(start)) return line;
  return "";
}

TEST(LammpsDeck, MapsTheContactLawThePlatesAndTheBodyViscosity) {
  const dem::SceneParameters scene = small_scene();
  const dem::CellState state = dem::make_loose_packing(scene);
  const std::vector<double> forces = {0.002, 0.004};  // mean overlap 0.003 at kn = 1
  const LammpsDeck deck = lammps_deck(scene, state, forces);
  const auto& p = state.particles;
  EXPECT_EQ(deck.info.free_count, p.free_count);
  EXPECT_EQ(deck.info.free_count + deck.info.bottom_count + deck.info.top_count, p.size());
  EXPECT_DOUBLE_EQ(deck.info.mean_overlap, 0.003);
  // Damping: gamma_n <overlap>/R0 with mass_velocity, xgammat = gamma_t/gamma_n.
  EXPECT_EQ(line_starting(deck.input, "pair_coeff"),
            "pair_coeff * * hooke 1 6e-06 tangential linear_history 0.1 0.25 0.5 damping mass_velocity");
  // Two fix langevin: torque (4/3) m R^2 omega / damp = gamma m R^2 omega, and the forces add to gamma m v.
  EXPECT_EQ(line_starting(deck.input, "fix drag_spin"),
            "fix drag_spin free langevin 0.0 0.0 133.33333333333334 1 omega yes");
  EXPECT_EQ(line_starting(deck.input, "fix drag "), "fix drag free langevin 0.0 0.0 400 2");
  EXPECT_EQ(line_starting(deck.input, "fix integrate"), "fix integrate free nve/sphere disc");
  // The top plate: one body of Gouge's wall mass plus its disks, under p0 L.
  double top_mass = 0, top_area = 0;
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) {
    top_mass += p.mass[k];
    top_area += std::numbers::pi * p.radius[k] * p.radius[k];
  }
  EXPECT_DOUBLE_EQ(deck.info.top_plate_mass, state.walls.top_mass + top_mass);
  const std::string density = line_starting(deck.input, "set group top density/disc ");
  EXPECT_NEAR(std::stod(density.substr(27)), deck.info.top_plate_mass / top_area, 1e-12);
  const std::string load = line_starting(deck.input, "fix load");
  const double per_disk = -std::stod(load.substr(std::string("fix load top addforce 0.0 ").size()));
  EXPECT_NEAR(per_disk * static_cast<double>(deck.info.top_count), scene.loading.pressure * scene.cell.length, 1e-15);
  // Every disk in the data file, in Gouge's order, with its type.
  EXPECT_NE(deck.data.find(std::to_string(p.size()) + " atoms\n"), std::string::npos);
  // The first disk's line: id, type, diameter, density, x, y, z, each number read back exactly.
  std::istringstream first(line_starting(deck.data, "1 1 "));
  double id = 0, type = 0, diameter = 0, rho = 0, x = 0, y = 0, z = 1;
  ASSERT_TRUE(first >> id >> type >> diameter >> rho >> x >> y >> z) << deck.data.substr(0, 400);
  EXPECT_EQ(diameter, 2 * p.radius[0]);
  EXPECT_EQ(x, p.x[0]);
  EXPECT_EQ(y, p.y[0]);
  EXPECT_EQ(z, 0.0);
  EXPECT_NE(line_starting(deck.data, std::to_string(p.free_count + 1) + " 2 "), "");
  EXPECT_NE(line_starting(deck.data, std::to_string(p.size()) + " 3 "), "");
  // The run: whole snapshots, at least the scene's strain at the start's gap.
  EXPECT_EQ(deck.info.steps % deck.info.snapshot_interval, 0);
  EXPECT_EQ(deck.info.snapshot_interval % deck.info.sample_interval, 0);
  EXPECT_GE(static_cast<double>(deck.info.steps) * 2 * scene.loading.shear_velocity * scene.integration.time_step /
                state.walls.gap(),
            scene.protocol.shear_strain);
}

TEST(LammpsDeck, AFixedStepCountHasAHundredSamplesAndThreeDumps) {
  const dem::SceneParameters scene = small_scene();
  const LammpsDeck deck = lammps_deck(scene, dem::make_loose_packing(scene), {}, 1234);
  EXPECT_EQ(deck.info.sample_interval, 12);
  EXPECT_EQ(deck.info.snapshot_interval, 600);
  EXPECT_EQ(deck.info.steps, 1200);
  EXPECT_EQ(line_starting(deck.input, "run "), "run 1200");
  EXPECT_DOUBLE_EQ(deck.info.shear_strain,
                   1200 * 2 * scene.loading.shear_velocity * scene.integration.time_step / deck.info.initial_gap);
}

TEST(LammpsDeck, NonRotatingDisksIntegrateTranslationOnly) {
  dem::SceneParameters scene = small_scene();
  scene.material.rotation = false;
  const LammpsDeck deck = lammps_deck(scene, dem::make_loose_packing(scene), {});
  EXPECT_EQ(line_starting(deck.input, "fix integrate"), "fix integrate free nve");
  EXPECT_EQ(line_starting(deck.input, "fix drag_spin"), "");
  EXPECT_EQ(line_starting(deck.input, "fix drag "), "fix drag free langevin 0.0 0.0 100 2");
}

TEST(LammpsDeck, RefusesRollingResistanceByName) {
  dem::SceneParameters scene = small_scene();
  scene.material.rolling.friction = 0.1;
  try {
    lammps_deck(scene, dem::make_loose_packing(scene), {});
    FAIL() << "rolling resistance was exported";
  } catch (const InputError& e) {
    EXPECT_EQ(e.name(), "Material/Rolling friction");
    EXPECT_NE(std::string(e.what()).find("rolling sds"), std::string::npos) << e.what();
  }
}

TEST(LammpsExportRecord, RoundTripsEveryEntry) {
  const dem::SceneParameters scene = small_scene();
  const LammpsDeck deck = lammps_deck(scene, dem::make_loose_packing(scene), {0.001});
  const LammpsExport e = parse_lammps_metadata(deck.metadata, "gouge_export.txt");
  EXPECT_EQ(lammps_metadata_text(e), deck.metadata);
  EXPECT_EQ(e.top_count, deck.info.top_count);
  EXPECT_EQ(e.steps, deck.info.steps);
  EXPECT_EQ(e.initial_gap, deck.info.initial_gap);  // bit for bit: shortest round-trip text
}

TEST(LammpsExportRecord, RefusesAMissingOrBadEntryByName) {
  const dem::SceneParameters scene = small_scene();
  const std::string good = lammps_deck(scene, dem::make_loose_packing(scene), {0.001}).metadata;
  const auto refused = [](const std::string& text) {
    try {
      parse_lammps_metadata(text, "DIR/gouge_export.txt");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const auto replace = [&](const std::string& key, const std::string& value) {
    const auto at = good.find(key + " = ");
    const auto end = good.find('\n', at);
    return good.substr(0, at) + key + " = " + value + good.substr(end);
  };
  EXPECT_NE(refused(replace("steps", "12x")).find("steps = '12x'"), std::string::npos);
  EXPECT_NE(refused(replace("length", "nan")).find("length = 'nan'"), std::string::npos);
  EXPECT_NE(refused(replace("time_step", "0")).find("time_step"), std::string::npos);
  EXPECT_NE(refused(replace("format", "something else")).find("format is 'something else'"), std::string::npos);
  EXPECT_NE(refused(replace("snapshot_interval", "7")).find("multiple of sample_interval"), std::string::npos);
  const auto at = good.find("top_count = ");
  EXPECT_NE(refused(good.substr(0, at) + good.substr(good.find('\n', at) + 1)).find("no entry 'top_count'"),
            std::string::npos);
}

}  // namespace
}  // namespace gouge::io
