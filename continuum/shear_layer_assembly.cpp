// Residual and consistent Jacobian of the Cosserat shear layer.
//   F_i = int S(E(u)) . B_i dx - int_top t . phi_i ds,   t = (0, -p0)
//   J_ij = int B_i . C . B_j dx,  C = dS/dE from the return map
// with B_i = E(phi_i) the generalised strain of shape function i
// (docs/continuum.md, Eqs. (W1)-(W2)).
#include "continuum/shear_layer_impl.hpp"

#include <deal.II/base/utilities.h>
#include <deal.II/fe/fe_values.h>
#include <deal.II/lac/full_matrix.h>
#include <deal.II/lac/vector.h>

#include <cmath>
#include <stdexcept>

namespace gouge::continuum {
using namespace dealii;

void ShearLayer::Implementation::assemble(const Vector& u, Vector* residual, Matrix* matrix, const bool keep_trial,
                                          const Response response) {
  const unsigned int n_q = quadrature.size(), dofs_per_cell = fe.n_dofs_per_cell();
  const double l = material.elasticity().internal_length;

  FEValues<dim> fe_values(fe, quadrature, update_values | update_gradients | update_JxW_values);
  FEFaceValues<dim> fe_face_values(fe, face_quadrature, update_values | update_JxW_values);

  FullMatrix<double> cell_matrix(dofs_per_cell, dofs_per_cell);
  dealii::Vector<double> cell_residual(dofs_per_cell);
  std::vector<types::global_dof_index> dof_indices(dofs_per_cell);
  std::vector<dealii::Vector<double>> values(n_q, dealii::Vector<double>(dim + 1));
  std::vector<std::vector<Tensor<1, dim>>> gradients(n_q, std::vector<Tensor<1, dim>>(dim + 1));
  std::vector<GeneralisedVector> B(dofs_per_cell);
  std::vector<GeneralisedVector> CB(dofs_per_cell);

  // The plate reaction is needed only of the state that may be committed.
  TopForces* forces = keep_trial ? &trial_forces : nullptr;
  if (residual) *residual = 0.0;
  if (matrix) *matrix = 0.0;
  TopForces local_forces;
  bool finite = true;

  for (const auto& cell : dof_handler.active_cell_iterators()) {
    if (!cell->is_locally_owned()) continue;
    fe_values.reinit(cell);
    cell->get_dof_indices(dof_indices);
    fe_values.get_function_values(u, values);
    fe_values.get_function_gradients(u, gradients);
    cell_matrix = 0.0;
    cell_residual = 0.0;

    for (unsigned int q = 0; q < n_q; ++q) {
      const unsigned int qp = cell->active_cell_index() * n_q + q;
      // grad_u[i][j] = d_i u_j
      double grad_u[2][2], grad_omega[2];
      for (unsigned int i = 0; i < dim; ++i) {
        for (unsigned int j = 0; j < dim; ++j) grad_u[i][j] = gradients[q][j][i];
        grad_omega[i] = gradients[q][dim][i];
      }
      const GeneralisedVector E = generalised_strain(grad_u, values[q][dim], grad_omega, l);
      // A non-finite iterate can still give a finite stress (the return map
      // sends NaN to the apex, stress 0): the strain is checked as well.
      for (double e : E) finite = finite && std::isfinite(e);
      const ReturnMappingResult r = material.evaluate(E, state_at(qp), strength[qp], response);
      if (keep_trial) {
        if (!trial_states.empty()) trial_states[qp] = r.state;
        trial_stresses[qp] = r.stress;
      }
      for (double s : r.stress) finite = finite && std::isfinite(s);

      // Generalised strain of each shape function (primitive FESystem).
      for (unsigned int i = 0; i < dofs_per_cell; ++i) {
        const unsigned int c = fe.system_to_component_index(i).first;
        const double phi = fe_values.shape_value(i, q);
        const auto grad = fe_values.shape_grad(i, q);
        B[i].fill(0.0);
        if (c == 0)  // u_x
        {
          B[i][xx] = grad[0];
          B[i][yx] = grad[1];
        } else if (c == 1)  // u_y
        {
          B[i][yy] = grad[1];
          B[i][xy] = grad[0];
        } else  // omega: eps_xy = ... - omega, eps_yx = ... + omega
        {
          B[i][xy] = -phi;
          B[i][yx] = phi;
          B[i][mx] = l * grad[0];
          B[i][my] = l * grad[1];
        }
      }
      const double JxW = fe_values.JxW(q);
      if (residual || forces)
        for (unsigned int i = 0; i < dofs_per_cell; ++i) cell_residual(i) += dot(r.stress, B[i]) * JxW;
      if (matrix) {
        for (unsigned int j = 0; j < dofs_per_cell; ++j) CB[j] = multiply(r.tangent, B[j]);
        for (unsigned int i = 0; i < dofs_per_cell; ++i)
          for (unsigned int j = 0; j < dofs_per_cell; ++j) cell_matrix(i, j) += dot(B[i], CB[j]) * JxW;
      }
    }

    // Reaction of the top plate = internal force at its dofs, before the
    // traction is added (the plate's x force is a Dirichlet reaction; its
    // y part must balance p0 L, which the tests check).
    if (forces)
      for (unsigned int i = 0; i < dofs_per_cell; ++i) {
        if (top_x_dofs.is_element(dof_indices[i])) local_forces.x += cell_residual(i);
        if (top_y_dofs.is_element(dof_indices[i])) local_forces.y += cell_residual(i);
      }

    if (residual) {
      for (const auto f : cell->face_indices())
        if (cell->face(f)->at_boundary() && cell->face(f)->boundary_id() == top_id) {
          fe_face_values.reinit(cell, f);
          for (unsigned int q = 0; q < face_quadrature.size(); ++q)
            for (unsigned int i = 0; i < dofs_per_cell; ++i)
              if (fe.system_to_component_index(i).first == 1)
                cell_residual(i) += prm.normal_pressure * fe_face_values.shape_value(i, q) * fe_face_values.JxW(q);
        }
      zero_constraints.distribute_local_to_global(cell_residual, dof_indices, *residual);
    }
    if (matrix) zero_constraints.distribute_local_to_global(cell_matrix, dof_indices, *matrix);
  }
  if (residual) residual->compress(VectorOperation::add);
  if (matrix) matrix->compress(VectorOperation::add);
  if (forces) {
    forces->x = Utilities::MPI::sum(local_forces.x, comm);
    forces->y = Utilities::MPI::sum(local_forces.y, comm);
  }
  if (Utilities::MPI::min(finite ? 1 : 0, comm) == 0)
    throw std::runtime_error("non-finite strain or stress at a quadrature point");
}

void ShearLayer::Implementation::residual_at(const Vector& owned_u, Vector& residual, const Response response,
                                             const bool keep_trial) {
  TimerOutput::Scope phase(timer, "assembly: residual");
  Vector tmp(owned_u);
  step_constraints.distribute(tmp);
  ghosted = tmp;
  assemble(ghosted, &residual, nullptr, keep_trial, response);
}

void ShearLayer::Implementation::jacobian_at(const Vector& owned_u, const Response response) {
  // Bit-identical to a new assembly: the same cell matrices summed in the same order.
  if (constant_jacobian_assembled) return;
  TimerOutput::Scope phase(timer, "assembly: Jacobian");
  Vector tmp(owned_u);
  step_constraints.distribute(tmp);
  ghosted = tmp;
  assemble(ghosted, nullptr, &jacobian, false, response);
  constant_jacobian_assembled = !material.is_plastic();
}

const PlasticState& ShearLayer::Implementation::state_at(const unsigned int qp) const {
  static const PlasticState no_plastic_strain{};
  return states.empty() ? no_plastic_strain : states[qp];
}

void ShearLayer::Implementation::accept_trial() {
  // Every locally owned point was written by the trial evaluation, so the
  // swapped-out buffers need no reset.
  states.swap(trial_states);
  stresses.swap(trial_stresses);
  last_forces = trial_forces;
}
}  // namespace gouge::continuum
