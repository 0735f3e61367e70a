#include "packing.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>
#include <string>
#include <utility>

#include "disk.hpp"

namespace gouge::dem {
namespace {

class Uniform {
 public:
  explicit Uniform(std::uint64_t seed) : engine_(seed) {}
  // Uniform in [a, b) from the top 53 bits of one draw.
  double operator()(double a, double b) { return a + (b - a) * ((engine_() >> 11) * 0x1.0p-53); }

 private:
  std::mt19937_64 engine_;
};

// A row of disks along a wall: radii drawn until the next disk would not fit, the
// slack shared out between the gaps so that the row is periodic with period L.
std::vector<double> plate_row(Uniform& draw, double length, double r_min, double r_max) {
  std::vector<double> radii;
  double used = 0;
  for (;;) {
    const double r = draw(r_min, r_max);
    if (used + 2 * r > length) break;
    radii.push_back(r);
    used += 2 * r;
  }
  return radii;
}

void add_plate(Particles& p, Uniform& draw, double length, double r_min, double r_max, double density, double wall_y,
               bool top) {
  const std::vector<double> radii = plate_row(draw, length, r_min, r_max);
  double used = 0;
  for (double r : radii) used += 2 * r;
  const double gap = (length - used) / static_cast<double>(radii.size());
  double left = 0;
  for (double r : radii) {
    const double y = top ? wall_y - r : wall_y + r;
    p.add(left + r, y, r, density, top ? DiskKind::top_plate : DiskKind::bottom_plate);
    left += 2 * r + gap;
  }
}

// Numbered in strips along x, one strip per two largest radii: the pair loops then read
// neighbours that are close in memory. Simple shear keeps a strip's disks together
// (their velocity depends on y), so the order stays good for a whole run.
std::vector<std::uint32_t> strip_order(const std::vector<double>& x, const std::vector<double>& y, double y0,
                                       double strip) {
  std::vector<std::uint32_t> order(x.size());
  for (std::uint32_t i = 0; i < order.size(); ++i) order[i] = i;
  auto row = [&](std::uint32_t i) { return static_cast<long>(std::floor((y[i] - y0) / strip)); };
  std::sort(order.begin(), order.end(), [&](std::uint32_t a, std::uint32_t b) {
    const long ra = row(a), rb = row(b);
    return ra != rb ? ra < rb : (x[a] != x[b] ? x[a] < x[b] : a < b);
  });
  return order;
}

}  // namespace

CellState tile_cell(const CellState& base, const SceneParameters& base_scene, int along, int across) {
  for (const auto& [name, copies] : {std::pair{"along", along}, std::pair{"across", across}})
    if (copies < 1)
      throw ParameterError(std::string("tile_cell: copies ") + name + " = " + std::to_string(copies) + " must be >= 1");
  const Particles& b = base.particles;
  const double L = base_scene.cell.length;
  const double r_max = base_scene.cell.max_radius_factor * base_scene.material.contact.mean_radius;
  double lo = 1e300, hi = -1e300;
  for (std::size_t i = 0; i < b.free_count; ++i) {
    lo = std::min(lo, b.y[i] - b.radius[i]);
    hi = std::max(hi, b.y[i] + b.radius[i]);
  }
  const double layer = hi - lo;  // copies stacked this far apart do not overlap
  std::vector<double> x, y;
  std::vector<std::size_t> source;
  for (int ty = 0; ty < across; ++ty)
    for (int tx = 0; tx < along; ++tx)
      for (std::size_t i = 0; i < b.free_count; ++i) {
        x.push_back(b.x[i] + tx * L);
        y.push_back(b.y[i] + ty * layer);
        source.push_back(i);
      }
  CellState state;
  Particles& p = state.particles;
  const double rho = base_scene.material.density;
  for (const std::uint32_t k : strip_order(x, y, lo, 2 * r_max)) {
    p.add(x[k], y[k], b.radius[source[k]], rho, DiskKind::free);
    p.vx.back() = b.vx[source[k]];
    p.vy.back() = b.vy[source[k]];
    p.spin.back() = b.spin[source[k]];
  }
  p.free_count = p.size();
  const double lift = (across - 1) * layer;
  for (DiskKind kind : {DiskKind::bottom_plate, DiskKind::top_plate})
    for (int tx = 0; tx < along; ++tx)
      for (std::size_t k = b.free_count; k < b.size(); ++k)
        if (b.kind[k] == kind) {
          p.add(b.x[k] + tx * L, b.y[k] + (kind == DiskKind::top_plate ? lift : 0.0), b.radius[k], rho, kind);
          p.rest_offset.back() = b.rest_offset[k];
        }
  p.bottom_count = static_cast<std::size_t>(along) * b.bottom_count;
  state.walls = base.walls;
  state.walls.top_y += lift;
  state.walls.load *= along;
  state.walls.top_mass *= along;
  state.body_viscosity = base.body_viscosity;
  return state;
}

SceneParameters tiled_scene(const SceneParameters& base, int along, int across) {
  SceneParameters scene = base;
  scene.cell.disk_count *= along * across;
  scene.cell.length *= along;
  return scene;
}

ShearCell settled_tiled_cell(const CellState& prepared, const SceneParameters& base, int along, int across,
                             double settle_time, int threads) {
  const SceneParameters scene = tiled_scene(base, along, across);
  ShearCell cell(scene, tile_cell(prepared, base, along, across));
  cell.set_threads(threads);
  cell.set_body_viscosity(scene.protocol.preparation_viscosity);
  cell.advance(static_cast<std::int64_t>(settle_time / scene.integration.time_step));
  cell.set_body_viscosity(scene.material.body_viscosity);
  cell.set_drive_velocity(scene.loading.shear_velocity);
  return cell;
}

CellState make_loose_packing(const SceneParameters& scene) {
  const auto& c = scene.cell;
  const double R0 = scene.material.contact.mean_radius;
  const double r_min = c.min_radius_factor * R0, r_max = c.max_radius_factor * R0;
  const double L = c.length;
  Uniform draw(c.seed);

  std::vector<double> radii(static_cast<std::size_t>(c.disk_count));
  double area = 0;
  for (double& r : radii) {
    r = draw(r_min, r_max);
    area += disk_area(r);
  }
  std::sort(radii.begin(), radii.end(), std::greater<>());

  const double free_bottom = 2 * r_max;  // above the tallest bottom-plate disk
  const double height = area / (c.initial_solid_fraction * L);
  const double free_top = free_bottom + height;

  // Random sequential addition on a bucket grid of cell size 2 r_max.
  const int nx = std::max(1, static_cast<int>(L / (2 * r_max)));
  const int ny = std::max(1, static_cast<int>(height / (2 * r_max)));
  const double wx = L / nx, wy = height / ny;
  std::vector<std::vector<std::uint32_t>> buckets(static_cast<std::size_t>(nx) * ny);
  std::vector<double> px, py;
  px.reserve(radii.size());
  py.reserve(radii.size());
  const PeriodicCell cell{L};
  const std::size_t max_attempts = 20000;
  for (std::size_t i = 0; i < radii.size(); ++i) {
    const double r = radii[i];
    bool placed = false;
    for (std::size_t attempt = 0; attempt < max_attempts && !placed; ++attempt) {
      const double x = draw(0, L);
      const double y = draw(free_bottom + r, free_top - r);
      const int cx = std::min(nx - 1, static_cast<int>(x / wx));
      const int cy = std::clamp(static_cast<int>((y - free_bottom) / wy), 0, ny - 1);
      bool overlaps = false;
      for (int dcx = -1; dcx <= 1 && !overlaps; ++dcx) {
        const int bx = ((cx + dcx) % nx + nx) % nx;
        for (int by = std::max(0, cy - 1); by <= std::min(ny - 1, cy + 1) && !overlaps; ++by) {
          for (std::uint32_t j : buckets[static_cast<std::size_t>(by) * nx + bx]) {
            const double dx = cell.minimum_image(px[j] - x), dy = py[j] - y;
            const double reach = r + radii[j];
            if (dx * dx + dy * dy < reach * reach) {
              overlaps = true;
              break;
            }
          }
        }
      }
      if (overlaps) continue;
      buckets[static_cast<std::size_t>(cy) * nx + cx].push_back(static_cast<std::uint32_t>(i));
      px.push_back(x);
      py.push_back(y);
      placed = true;
    }
    if (!placed) {
      std::ostringstream msg;
      msg << "the " << radii.size() << " disks cannot be placed at random without overlap at "
          << "'Initial solid fraction' = " << c.initial_solid_fraction << " (disk " << i + 1 << " found no room after "
          << max_attempts
          << " attempts); lower it (random placement jams near 0.55 for equal disks, somewhat higher for mixed sizes)";
      throw ParameterError(msg.str());
    }
  }

  const std::vector<std::uint32_t> order = strip_order(px, py, free_bottom, 2 * r_max);

  CellState state;
  Particles& p = state.particles;
  const double rho = scene.material.density;
  for (const std::uint32_t i : order) p.add(px[i], py[i], radii[i], rho, DiskKind::free);
  p.free_count = radii.size();
  add_plate(p, draw, L, r_min, r_max, rho, 0.0, false);
  p.bottom_count = p.size() - p.free_count;
  const double top_wall = free_top + 2 * r_max;
  add_plate(p, draw, L, r_min, r_max, rho, top_wall, true);

  Walls& w = state.walls;
  w.bottom_y = 0;
  w.top_y = top_wall;
  w.load = scene.loading.pressure * L;
  double top_disk_mass = 0;
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) top_disk_mass += p.mass[k];
  w.top_mass = scene.loading.plate_mass > 0 ? scene.loading.plate_mass : top_disk_mass;
  state.body_viscosity = scene.protocol.preparation_viscosity;
  return state;
}

}  // namespace gouge::dem
