#pragma once
// The loose random packing the protocol starts from: a row of disks attached to
// each plate, and the free disks placed at random without overlap between them
// (random sequential addition, largest first), at the scene's initial solid fraction.
// The free disks are numbered in strips along x (neighbours close in memory).
#include "shear_cell.hpp"

namespace gouge::dem {

// Deterministic for a given seed on every platform (own uniform generator on top of
// std::mt19937_64, whose sequence the standard fixes). Throws ParameterError if the
// disks cannot be placed.
CellState make_loose_packing(const SceneParameters& scene);

// A cell `along` times as long and `across` times as high as `base` (a prepared cell of
// `base_scene`): its free disks repeated along × across times, stacked without overlap
// (so with thin gaps between the layers, closed by a short compression), between
// plates repeated along x. For scaling studies of large cells, whose preparation from a
// loose packing would take far longer than the study itself. Throws ParameterError for
// a count below 1.
CellState tile_cell(const CellState& base, const SceneParameters& base_scene, int along, int across);

// The scene of that cell: `base` with along × across times the disks and along times the length.
SceneParameters tiled_scene(const SceneParameters& base, int along, int across);

// The large cells of the scaling studies (gouge_bench_dem --tile, gouge export-lammps
// --tile): `prepared`, a cell of `base` at the start of its shear, tiled, settled under
// p0 with the preparation viscosity for `settle_time` (which closes the gaps between the
// copies), then set to shear at v0 with the material's viscosity. A cell of
// tiled_scene(base, along, across), stepped on `threads` threads.
ShearCell settled_tiled_cell(const CellState& prepared, const SceneParameters& base, int along, int across,
                             double settle_time, int threads = 1);

}  // namespace gouge::dem
