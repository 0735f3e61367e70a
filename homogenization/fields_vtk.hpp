#pragma once
// The 2D fields as VTK image data for ParaView: one .vti per snapshot and one for the
// time average, and a .pvd collection over the snapshots' times (only with VTK).
#include <filesystem>
#include <string>

#include "coarse_grain.hpp"

namespace gouge::homogenization {

// The fields of `selected`, and the velocity vector when both its components are.
void write_vti(const std::filesystem::path& path, const Grid2D& grid, const Fields& fields,
               const FieldSet& selected = all_fields());

// Writes DIR/fields_mean.vti, DIR/vtk/fields_NNNNNN.vti and DIR/fields.pvd (time = model
// time of each snapshot).
void write_vtk_series(const std::filesystem::path& dir, const CoarseGrainResult& result);

}  // namespace gouge::homogenization
