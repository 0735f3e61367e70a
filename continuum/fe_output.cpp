// Profiles across the layer (x-averages at the Gauss-point levels) and
// VTU/PVD output through DataOut.
#include "continuum/shear_layer_impl.hpp"

#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/data_out.h>

#include <cmath>
#include <iterator>
#include <fstream>
#include <sstream>
#include <string>

#include "io/hdf5_file.hpp"

namespace gouge::continuum {
using namespace dealii;

namespace {
// Behind the XML declaration of the PVD record: says that the mesh
// written is the reduced one of an x-uniform scene (the fields cover the
// whole layer 0 <= x <= L, uniform in x, on fewer cells than 'Cells x').
std::string note_reduced_mesh(const std::string& pvd, const ShearLayerParameters& prm) {
  if (prm.solved_cells_x() == prm.cells_x) return pvd;
  std::ostringstream note;
  note << "<!-- gouge fe: the scene is uniform along x; these fields were solved on " << prm.solved_cells_x()
       << " cells along x instead of 'Geometry/Cells x' = " << prm.cells_x
       << " (same fields to the Newton tolerance; 'Geometry/Reduce uniform x = false' writes the full mesh) -->\n";
  const std::size_t after_declaration = pvd.find("?>");
  const std::size_t at = after_declaration == std::string::npos ? 0 : pvd.find('\n', after_declaration) + 1;
  return pvd.substr(0, at) + note.str() + pvd.substr(at);
}
}  // namespace

Profiles ShearLayer::Implementation::compute_profiles() const {
  TimerOutput::Scope phase(timer, "profiles");
  const unsigned int n_q1d = static_cast<unsigned int>(std::lround(std::sqrt(double(quadrature.size()))));
  const unsigned int n_rows = prm.cells_y * (1u << prm.refinements);
  const double h = prm.height / n_rows;
  const unsigned int n_y = n_rows * n_q1d;
  const QGauss<1> q1d(n_q1d);

  // The profiles of the state itself (the rates follow from two states,
  // shear_layer_run.cpp); the values v[] below are in this order.
  constexpr Profile at_points[] = {Profile::displacement_x,     Profile::displacement_y,    Profile::rotation,
                                   Profile::continuum_rotation, Profile::cosserat_rotation, Profile::shear_strain,
                                   Profile::stress_xx,          Profile::stress_yy,         Profile::stress_xy,
                                   Profile::stress_yx,          Profile::stress_zz,         Profile::couple_stress,
                                   Profile::plastic_strain,     Profile::void_ratio};
  constexpr unsigned int n_f = std::size(at_points);
  std::vector<double> sums(n_y * n_f, 0.0), weights(n_y, 0.0);

  FEValues<dim> fe_values(fe, quadrature, update_values | update_gradients | update_JxW_values);
  const unsigned int n_q = quadrature.size();
  std::vector<dealii::Vector<double>> values(n_q, dealii::Vector<double>(dim + 1));
  std::vector<std::vector<Tensor<1, dim>>> gradients(n_q, std::vector<Tensor<1, dim>>(dim + 1));
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values.get_function_values(ghosted, values);
    fe_values.get_function_gradients(ghosted, gradients);
    const unsigned int row = std::min(n_rows - 1, static_cast<unsigned int>(cell->center()[1] / h));
    for (unsigned int q = 0; q < n_q; ++q) {
      const unsigned int level = row * n_q1d + q / n_q1d;  // tensor quadrature: x runs fastest
      const unsigned int qp = cell->active_cell_index() * n_q + q;
      const auto& s = stresses[qp];
      const double Omega = 0.5 * (gradients[q][1][0] - gradients[q][0][1]);  // (d_x u_y - d_y u_x)/2
      const double v[] = {values[q][0],
                          values[q][1],
                          values[q][dim],
                          Omega,
                          values[q][dim] - Omega,
                          gradients[q][0][1],
                          s[xx],
                          s[yy],
                          s[yx],  // traction along x on planes y = const
                          s[xy],
                          s[zz],
                          s[my] * prm.elasticity.internal_length,  // m_y
                          state_at(qp).equivalent_plastic_strain,
                          state_at(qp).void_ratio};
      static_assert(sizeof(v) / sizeof(v[0]) == n_f, "one value per entry of at_points");
      const double w = fe_values.JxW(q);
      weights[level] += w;
      for (unsigned int f = 0; f < n_f; ++f) sums[level * n_f + f] += w * v[f];
    }
  }
  Utilities::MPI::sum(sums, comm, sums);
  Utilities::MPI::sum(weights, comm, weights);

  Profiles p;
  p.y.resize(n_y);
  for (unsigned int r = 0; r < n_rows; ++r)
    for (unsigned int k = 0; k < n_q1d; ++k) p.y[r * n_q1d + k] = (r + q1d.point(k)[0]) * h;
  for (unsigned int f = 0; f < n_f; ++f) {
    auto& column = p[at_points[f]];
    column.resize(n_y);
    for (unsigned int j = 0; j < n_y; ++j) column[j] = sums[j * n_f + f] / weights[j];
  }
  return p;
}

void ShearLayer::Implementation::write_vtu(const unsigned int step, const double time) {
  TimerOutput::Scope phase(timer, "output: VTU");
  std::vector<std::string> names = {"displacement", "displacement", "omega"};
  std::vector<DataComponentInterpretation::DataComponentInterpretation> kinds = {
      DataComponentInterpretation::component_is_part_of_vector,
      DataComponentInterpretation::component_is_part_of_vector, DataComponentInterpretation::component_is_scalar};

  // Cell averages of the quadrature-point fields.
  const unsigned int n_q = quadrature.size(), n_cells = triangulation.n_active_cells();
  const std::vector<std::string> cell_names = {
      "stress_xx",       "stress_yy",       "stress_xy",      "stress_yx",         "stress_zz",
      "couple_stress_x", "couple_stress_y", "plastic_strain", "cosserat_rotation", "subdomain"};
  std::vector<dealii::Vector<float>> cell_data(cell_names.size(), dealii::Vector<float>(n_cells));
  FEValues<dim> fe_values(fe, quadrature, update_values | update_gradients);
  std::vector<dealii::Vector<double>> values(n_q, dealii::Vector<double>(dim + 1));
  std::vector<std::vector<Tensor<1, dim>>> gradients(n_q, std::vector<Tensor<1, dim>>(dim + 1));
  const double l = prm.elasticity.internal_length;
  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    fe_values.get_function_values(ghosted, values);
    fe_values.get_function_gradients(ghosted, gradients);
    const unsigned int c = cell->active_cell_index();
    for (unsigned int q = 0; q < n_q; ++q) {
      const auto& s = stresses[c * n_q + q];
      const double Omega = 0.5 * (gradients[q][1][0] - gradients[q][0][1]);
      const double v[] = {s[xx],
                          s[yy],
                          s[yx],
                          s[xy],
                          s[zz],
                          s[mx] * l,
                          s[my] * l,
                          state_at(c * n_q + q).equivalent_plastic_strain,
                          values[q][dim] - Omega};
      for (unsigned int f = 0; f < 9; ++f) cell_data[f][c] += v[f] / n_q;
    }
    cell_data[9][c] = triangulation.locally_owned_subdomain();
  }

  DataOut<dim> data_out;
  data_out.attach_dof_handler(dof_handler);
  data_out.add_data_vector(ghosted, names, DataOut<dim>::type_dof_data, kinds);
  for (unsigned int f = 0; f < cell_names.size(); ++f)
    data_out.add_data_vector(cell_data[f], cell_names[f], DataOut<dim>::type_cell_data);
  data_out.build_patches(std::max(prm.displacement_degree, prm.rotation_degree));
  const std::string record = data_out.write_vtu_with_pvtu_record(prm.output_directory + "/", "solution", step, comm, 4);
  if (rank == 0) {
    pvd_entries.emplace_back(time, record);
    std::ostringstream text;
    DataOutBase::write_pvd_record(text, pvd_entries);
    io::write_text_atomically(prm.output_directory + "/solution.pvd", note_reduced_mesh(text.str(), prm));
  }
}
}  // namespace gouge::continuum
