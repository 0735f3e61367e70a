#include "vtk_snapshot.hpp"

#include <vtkCellArray.h>
#include <vtkCellData.h>
#include <vtkDoubleArray.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkUnsignedCharArray.h>
#include <vtkXMLPolyDataWriter.h>

#include <fstream>
#include <stdexcept>

#include "io/hdf5_file.hpp"

namespace gouge::io {
namespace {

vtkNew<vtkDoubleArray> scalar_array(const char* name) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  return a;
}

vtkNew<vtkDoubleArray> vector_array(const char* name) {
  vtkNew<vtkDoubleArray> a;
  a->SetName(name);
  a->SetNumberOfComponents(3);
  return a;
}

}  // namespace

void write_vtp(const std::filesystem::path& path, const dem::Snapshot& s, double cell_length) {
  const std::size_t n = s.x.size();
  vtkNew<vtkPoints> points;
  auto radius = scalar_array("radius");
  auto spin = scalar_array("spin");
  auto velocity = vector_array("velocity");
  auto displacement = vector_array("displacement");
  vtkNew<vtkUnsignedCharArray> kind, ghost;
  kind->SetName("kind");
  ghost->SetName("ghost");
  vtkNew<vtkCellArray> vertices;

  const bool kinematics = !s.cosserat_rotation.empty();
  auto cosserat = scalar_array("cosserat_rotation");
  auto add_point = [&](std::size_t i, double x, bool is_ghost) {
    const vtkIdType id = points->InsertNextPoint(x, s.y[i], 0.0);
    radius->InsertNextValue(s.radius[i]);
    spin->InsertNextValue(s.spin[i]);
    velocity->InsertNextTuple3(s.vx[i], s.vy[i], 0.0);
    displacement->InsertNextTuple3(s.displacement_x[i], s.displacement_y[i], 0.0);
    kind->InsertNextValue(s.kind[i]);
    ghost->InsertNextValue(is_ghost ? 1 : 0);
    if (kinematics) cosserat->InsertNextValue(s.cosserat_rotation[i]);
    return id;
  };
  for (std::size_t i = 0; i < n; ++i) {
    const vtkIdType id = add_point(i, s.x[i], false);
    vertices->InsertNextCell(1, &id);
  }

  vtkNew<vtkCellArray> lines;
  auto normal_force = scalar_array("normal_force");
  auto tangential_force = scalar_array("tangential_force");
  auto tangential_displacement = scalar_array("tangential_displacement");
  vtkNew<vtkUnsignedCharArray> sliding;
  sliding->SetName("sliding");
  auto rolling = scalar_array("rolling");
  auto dislocation = scalar_array("dislocation");
  auto sliding_velocity = scalar_array("sliding_velocity");
  auto rigid_body = scalar_array("rigid_body_velocity");
  for (std::size_t c = 0; c < s.contact_i.size(); ++c) {
    const std::size_t i = s.contact_i[c], j = s.contact_j[c];
    vtkIdType ends[2] = {static_cast<vtkIdType>(i), static_cast<vtkIdType>(j)};
    const double dx = s.x[j] - s.x[i];
    if (dx > 0.5 * cell_length)
      ends[1] = add_point(j, s.x[j] - cell_length, true);
    else if (dx < -0.5 * cell_length)
      ends[1] = add_point(j, s.x[j] + cell_length, true);
    lines->InsertNextCell(2, ends);
    normal_force->InsertNextValue(s.normal_force[c]);
    tangential_force->InsertNextValue(s.tangential_force[c]);
    tangential_displacement->InsertNextValue(s.tangential_displacement[c]);
    sliding->InsertNextValue(s.sliding[c]);
    if (kinematics) {
      rolling->InsertNextValue(s.rolling[c]);
      dislocation->InsertNextValue(s.dislocation[c]);
      sliding_velocity->InsertNextValue(s.sliding_velocity[c]);
      rigid_body->InsertNextValue(s.rigid_body[c]);
    }
  }

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  poly->SetVerts(vertices);
  poly->SetLines(lines);
  for (vtkDataArray* a :
       {static_cast<vtkDataArray*>(radius), static_cast<vtkDataArray*>(spin), static_cast<vtkDataArray*>(velocity),
        static_cast<vtkDataArray*>(displacement), static_cast<vtkDataArray*>(kind), static_cast<vtkDataArray*>(ghost)})
    poly->GetPointData()->AddArray(a);
  if (kinematics) poly->GetPointData()->AddArray(cosserat);
  poly->GetPointData()->SetActiveScalars("radius");
  // Cell data has one tuple per cell: vertices first (no contact values), then lines.
  std::vector<vtkDoubleArray*> contact_arrays{normal_force, tangential_force, tangential_displacement};
  if (kinematics) contact_arrays.insert(contact_arrays.end(), {rolling, dislocation, sliding_velocity, rigid_body});
  for (vtkDoubleArray* a : contact_arrays) {
    vtkNew<vtkDoubleArray> full;
    full->SetName(a->GetName());
    for (std::size_t i = 0; i < n; ++i) full->InsertNextValue(0.0);
    for (vtkIdType k = 0; k < a->GetNumberOfTuples(); ++k) full->InsertNextValue(a->GetValue(k));
    poly->GetCellData()->AddArray(full);
  }
  vtkNew<vtkUnsignedCharArray> full_sliding;
  full_sliding->SetName("sliding");
  for (std::size_t i = 0; i < n; ++i) full_sliding->InsertNextValue(0);
  for (vtkIdType k = 0; k < sliding->GetNumberOfTuples(); ++k) full_sliding->InsertNextValue(sliding->GetValue(k));
  poly->GetCellData()->AddArray(full_sliding);

  write_atomically(path, [&](const std::filesystem::path& tmp) {
    vtkNew<vtkXMLPolyDataWriter> writer;
    writer->SetFileName(tmp.c_str());
    writer->SetInputData(poly);
    writer->SetDataModeToAppended();
    writer->SetCompressorTypeToZLib();
    if (writer->Write() != 1) throw std::runtime_error("VTK: cannot write " + tmp.string());
  });
}

void write_pvd(const std::filesystem::path& path, const std::vector<PvdEntry>& entries) {
  write_atomically(path, [&](const std::filesystem::path& tmp) {
    std::ofstream out(tmp);
    out << "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n  <Collection>\n";
    for (const PvdEntry& e : entries)
      out << "    <DataSet timestep=\"" << e.time << "\" part=\"0\" file=\"" << e.file.string() << "\"/>\n";
    out << "  </Collection>\n</VTKFile>\n";
    if (!out) throw std::runtime_error("cannot write " + tmp.string());
  });
}

}  // namespace gouge::io
