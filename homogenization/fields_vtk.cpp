#include "fields_vtk.hpp"

#include <vtkDoubleArray.h>
#include <vtkImageData.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkXMLImageDataWriter.h>

#include <cstdio>
#include <sstream>
#include <stdexcept>
#include <string>

#include "io/hdf5_file.hpp"

namespace gouge::homogenization {

void write_vti(const std::filesystem::path& path, const Grid2D& grid, const Fields& fields, const FieldSet& selected) {
  vtkNew<vtkImageData> image;
  image->SetDimensions(grid.nx, grid.ny, 1);
  image->SetOrigin(grid.x(0), grid.y(0), 0);
  image->SetSpacing(grid.dx(), grid.dy(), 1);
  const vtkIdType n = static_cast<vtkIdType>(grid.size());
  for (std::size_t f = 0; f < field_count; ++f) {
    if (!selected[f]) continue;
    vtkNew<vtkDoubleArray> a;
    a->SetName(std::string(field_table[f].name).c_str());
    a->SetNumberOfComponents(1);
    a->SetNumberOfTuples(n);
    for (vtkIdType k = 0; k < n; ++k) a->SetValue(k, fields[f][static_cast<std::size_t>(k)]);
    image->GetPointData()->AddArray(a);
  }
  if (selected[static_cast<std::size_t>(Field::velocity_x)] && selected[static_cast<std::size_t>(Field::velocity_y)]) {
    vtkNew<vtkDoubleArray> v;  // velocity as a vector, for glyphs and streamlines
    v->SetName("velocity");
    v->SetNumberOfComponents(3);
    v->SetNumberOfTuples(n);
    const auto& vx = fields[Field::velocity_x];
    const auto& vy = fields[Field::velocity_y];
    for (vtkIdType k = 0; k < n; ++k) {
      const double t[3] = {vx[static_cast<std::size_t>(k)], vy[static_cast<std::size_t>(k)], 0};
      v->SetTuple(k, t);
    }
    image->GetPointData()->AddArray(v);
  }
  vtkNew<vtkXMLImageDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(image);
  writer->SetDataModeToAppended();
  writer->EncodeAppendedDataOff();
  if (writer->Write() != 1) throw std::runtime_error("cannot write " + path.string());
}

void write_vtk_series(const std::filesystem::path& dir, const CoarseGrainResult& r) {
  write_vti(dir / "fields_mean.vti", r.grid, r.grid_mean, r.fields);
  if (r.grid_snapshots.empty()) return;
  std::filesystem::create_directories(dir / "vtk");
  std::ostringstream pvd;
  pvd << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
  for (std::size_t k = 0; k < r.grid_snapshots.size(); ++k) {
    char name[48];
    std::snprintf(name, sizeof name, "vtk/fields_%06zu.vti", k);
    write_vti(dir / name, r.grid, r.grid_snapshots[k], r.fields);
    char line[160];
    std::snprintf(line, sizeof line, "    <DataSet timestep=\"%.12g\" part=\"0\" file=\"%s\"/>\n", r.window[k].time,
                  name);
    pvd << line;
  }
  pvd << "  </Collection>\n</VTKFile>\n";
  io::write_text_atomically(dir / "fields.pvd", pvd.str());
}

}  // namespace gouge::homogenization
