// The loose random packing (dem/packing.cpp): the requested disks, radii in range,
// no overlap, determinism per seed, and a clear error when the fraction is impossible;
// the tiled cells of the scaling study (tile_cell).
#include <gtest/gtest.h>

#include <algorithm>
#include <numbers>
#include <string>

#include "dem/packing.hpp"

namespace {

using namespace gouge::dem;

SceneParameters small_scene(std::uint64_t seed) {
  SceneParameters s;
  s.cell.disk_count = 300;
  s.cell.length = 30;
  s.cell.seed = seed;
  s.material.contact.mean_radius = 1.2;  // radii scale with R0
  s.validate();
  return s;
}

TEST(Packing, RequestedDisksInRangeWithoutOverlap) {
  const SceneParameters scene = small_scene(4);
  const CellState st = make_loose_packing(scene);
  const Particles& p = st.particles;
  const double R0 = scene.material.contact.mean_radius, L = scene.cell.length;
  ASSERT_EQ(p.free_count, 300u);
  ASSERT_GT(p.bottom_count, 0u);
  ASSERT_GT(p.size() - p.top_begin(), 0u);
  const PeriodicCell cell{L};
  double solid = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    EXPECT_GE(p.radius[i], scene.cell.min_radius_factor * R0);
    EXPECT_LE(p.radius[i], scene.cell.max_radius_factor * R0);
    EXPECT_GE(p.x[i], 0);
    EXPECT_LT(p.x[i], L);
    const DiskKind want = i < p.free_count    ? DiskKind::free
                          : i < p.top_begin() ? DiskKind::bottom_plate
                                              : DiskKind::top_plate;
    EXPECT_EQ(p.kind[i], want);
    EXPECT_DOUBLE_EQ(p.mass[i], scene.material.density * std::numbers::pi * p.radius[i] * p.radius[i]);
    EXPECT_DOUBLE_EQ(p.inertia[i], 0.5 * p.mass[i] * p.radius[i] * p.radius[i]);
    if (i < p.free_count) solid += std::numbers::pi * p.radius[i] * p.radius[i];
    // No overlap between free disks, nor between a free disk and a plate disk.
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      if (p.kind[i] != DiskKind::free && p.kind[j] != DiskKind::free) continue;
      const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double reach = p.radius[i] + p.radius[j];
      EXPECT_GE(dx * dx + dy * dy, reach * reach) << i << " " << j;
    }
  }
  // The free disks fill their layer (between the plates' rows) at the requested fraction.
  const double rmax = scene.cell.max_radius_factor * R0;
  const double layer = st.walls.top_y - st.walls.bottom_y - 4 * rmax;
  EXPECT_NEAR(solid / (L * layer), scene.cell.initial_solid_fraction, 1e-12);
  EXPECT_DOUBLE_EQ(st.walls.load, scene.loading.pressure * L);
  EXPECT_EQ(st.body_viscosity, scene.protocol.preparation_viscosity);
  // Plate disks touch their wall.
  for (std::size_t k = p.bottom_begin(); k < p.top_begin(); ++k) EXPECT_DOUBLE_EQ(p.y[k], p.radius[k]);
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) EXPECT_DOUBLE_EQ(p.y[k], st.walls.top_y - p.radius[k]);
}

TEST(Packing, DeterministicPerSeed) {
  const CellState a = make_loose_packing(small_scene(4));
  const CellState b = make_loose_packing(small_scene(4));
  const CellState c = make_loose_packing(small_scene(5));
  EXPECT_EQ(a.particles.x, b.particles.x);
  EXPECT_EQ(a.particles.y, b.particles.y);
  EXPECT_EQ(a.particles.radius, b.particles.radius);
  EXPECT_NE(a.particles.x, c.particles.x);
  EXPECT_NE(a.particles.radius, c.particles.radius);
}

TEST(Packing, ImpossibleSolidFractionThrowsNamingIt) {
  // Random sequential addition of equal disks jams at a solid fraction of about 0.547
  // (Hinrichsen, Feder, Jossang 1986), so 0.6 is out of reach for monodisperse disks.
  // (With the default radii in [0.5, 1.5] R0, placed largest first, the small disks
  // fill the gaps and 0.6 is reached without overlap: measured, 1600 disks in 13 ms.)
  SceneParameters s = small_scene(1);
  s.cell.disk_count = 1000;
  s.cell.min_radius_factor = 1.0;
  s.cell.max_radius_factor = 1.0;
  s.cell.initial_solid_fraction = 0.6;
  s.validate();  // in range for validate()
  try {
    make_loose_packing(s);
    ADD_FAILURE() << "placed 1000 disks at solid fraction 0.6";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("'Initial solid fraction' = 0.6"), std::string::npos) << e.what();
  }
}

// 2 copies along x and 3 across: six copies of every free disk at offsets (tx L, ty h)
// for one layer height h, without overlap, in strips (y never falls by more than a strip
// from one disk to the next), between plates twice as long, with the load and the top
// plate's mass of a cell twice as long.
TEST(Packing, TiledCellRepeatsTheFreeDisksWithoutOverlap) {
  const SceneParameters scene = small_scene(4);
  const CellState base = make_loose_packing(scene);
  const Particles& b = base.particles;
  const CellState tiled = tile_cell(base, scene, 2, 3);
  const Particles& p = tiled.particles;
  const double L = scene.cell.length, r_max = scene.cell.max_radius_factor * scene.material.contact.mean_radius;
  ASSERT_EQ(p.free_count, 6 * b.free_count);
  ASSERT_EQ(p.bottom_count, 2 * b.bottom_count);
  ASSERT_EQ(p.size() - p.top_begin(), 2 * (b.size() - b.top_begin()));
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < b.free_count; ++i) {
    lo = std::min(lo, b.y[i] - b.radius[i]);
    hi = std::max(hi, b.y[i] + b.radius[i]);
  }
  const double layer = hi - lo;
  // Each base disk appears once per copy, at its offsets.
  for (std::size_t i = 0; i < b.free_count; ++i) {
    int found = 0;
    for (std::size_t k = 0; k < p.free_count; ++k) {
      const double tx = (p.x[k] - b.x[i]) / L, ty = (p.y[k] - b.y[i]) / layer;
      const bool at_offsets = std::abs(tx - std::round(tx)) < 1e-9 && std::abs(ty - std::round(ty)) < 1e-9 &&
                              tx > -0.5 && tx < 1.5 && ty > -0.5 && ty < 2.5;
      if (at_offsets && p.radius[k] == b.radius[i]) ++found;
    }
    EXPECT_EQ(found, 6) << "base disk " << i;
  }
  const PeriodicCell cell{2 * L};
  for (std::size_t i = 0; i < p.free_count; ++i) {
    EXPECT_EQ(p.kind[i], DiskKind::free);
    EXPECT_GE(p.x[i], 0);
    EXPECT_LT(p.x[i], 2 * L);
    if (i > 0) {
      EXPECT_GT(p.y[i], p.y[i - 1] - 2 * r_max) << i;
    }
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      const double dx = cell.minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double reach = p.radius[i] + p.radius[j];
      EXPECT_GE(dx * dx + dy * dy, reach * reach) << i << " " << j;
    }
  }
  for (std::size_t k = p.bottom_begin(); k < p.top_begin(); ++k) EXPECT_EQ(p.kind[k], DiskKind::bottom_plate);
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) {
    EXPECT_EQ(p.kind[k], DiskKind::top_plate);
    EXPECT_DOUBLE_EQ(p.y[k], tiled.walls.top_y - p.radius[k]);
  }
  EXPECT_DOUBLE_EQ(tiled.walls.top_y, base.walls.top_y + 2 * layer);
  EXPECT_DOUBLE_EQ(tiled.walls.load, 2 * base.walls.load);
  EXPECT_DOUBLE_EQ(tiled.walls.top_mass, 2 * base.walls.top_mass);
}

TEST(Packing, TiledCellRefusesACountBelowOneNamingIt) {
  const SceneParameters scene = small_scene(4);
  const CellState base = make_loose_packing(scene);
  try {
    tile_cell(base, scene, 2, 0);
    ADD_FAILURE() << "tiled 0 copies across";
  } catch (const ParameterError& e) {
    EXPECT_NE(std::string(e.what()).find("across = 0"), std::string::npos) << e.what();
  }
}

}  // namespace
