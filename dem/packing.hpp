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

}  // namespace gouge::dem
