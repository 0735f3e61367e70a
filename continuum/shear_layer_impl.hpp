// Internal: the deal.II state of ShearLayer, shared by its translation units
// (setup, assembly, solve, output), which are split for compile time.
#pragma once

#include "continuum/constitutive_law.hpp"
#include "continuum/shear_layer.hpp"

#include <deal.II/base/conditional_ostream.h>
#include <deal.II/base/index_set.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/quadrature_lib.h>
#include <deal.II/distributed/tria.h>
#include <deal.II/dofs/dof_handler.h>
#include <deal.II/fe/fe_system.h>
#include <deal.II/lac/affine_constraints.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/petsc_sparse_matrix.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/lac/petsc_vector.h>

#include <memory>
#include <string>
#include <utility>
#include <vector>

namespace gouge::continuum {
constexpr unsigned int dim = 2;
// Boundary ids of GridGenerator::subdivided_hyper_rectangle(colorize = true).
constexpr dealii::types::boundary_id left_id = 0, right_id = 1, bottom_id = 2, top_id = 3;

using Vector = dealii::PETScWrappers::MPI::Vector;
using Matrix = dealii::PETScWrappers::MPI::SparseMatrix;

struct ShearLayer::Implementation {
  Implementation(const ShearLayerParameters& parameters, MPI_Comm communicator);

  // setup (shear_layer_setup.cpp)
  void make_mesh();
  void setup_dofs();
  void make_constraints(double top_displacement, dealii::AffineConstraints<double>& c) const;

  // assembly (shear_layer_assembly.cpp). `u` is ghosted. Any output pointer may
  // be null. With keep_trial, the stresses, states and plate forces of this
  // evaluation are kept as the trial state (trial_*). `response` is the
  // material response asked of `material` at every point.
  struct TopForces {
    double x = 0.0, y = 0.0;
  };
  void assemble(const Vector& u, Vector* residual, Matrix* jacobian, bool keep_trial, Response response);
  // Residual at an owned vector: constraints of the current step are
  // distributed on a copy first (periodic slaves follow masters, Dirichlet values).
  // With keep_trial, as in assemble(): the evaluation that decides that a
  // load step has converged is then also its state update (accept_trial()),
  // instead of a further assembly at the same iterate.
  void residual_at(const Vector& owned_u, Vector& residual, Response response, bool keep_trial = false);
  void jacobian_at(const Vector& owned_u, Response response);
  void solve_linear(const Vector& rhs, Vector& dst, double tolerance);

  // solve (shear_layer_solve.cpp)
  bool solve_step(double top_displacement, unsigned int& iterations, Response response = Response::elastoplastic);
  // Why the last failed solve_step failed and the residual it ended at: the
  // stop message names them (a cut that is exhausted must say why).
  std::string failure_reason;
  double failure_residual = 0.0;

  // output (fe_output.cpp)
  Profiles compute_profiles() const;
  void write_vtu(unsigned int step, double time);

  ShearLayerParameters prm;
  ConstitutiveLaw material;
  MPI_Comm comm;
  unsigned int rank = 0;
  // Rank 0 prints (deal.II step-40); the phases are timed from construction
  // on and listed by phase_times() (names there).
  dealii::ConditionalOStream pcout;
  mutable dealii::TimerOutput timer;
  // GOUGE_FE_DEBUG=1: every KINSOL residual and linear solve, on std::cerr.
  bool debugging;
  dealii::ConditionalOStream debug;
  std::vector<PhaseTime> phase_times() const;

  dealii::parallel::distributed::Triangulation<dim> triangulation;
  dealii::FESystem<dim> fe;
  dealii::DoFHandler<dim> dof_handler;
  dealii::QGauss<dim> quadrature;
  dealii::QGauss<dim - 1> face_quadrature;

  dealii::IndexSet owned, relevant, top_x_dofs, top_y_dofs;
  dealii::AffineConstraints<double> zero_constraints, step_constraints;

  Matrix jacobian;
  Vector solution;           // owned, last converged, constraints distributed
  Vector ghosted;            // scratch, ghosted
  Vector previous_solution;  // converged state before `solution` (for the predictor)
  double previous_top_displacement = 0.0;
  bool has_previous = false;
  // Initial guess of a load step: linear extrapolation of the last increment.
  Vector predictor(double top_displacement) const;

  // Quadrature-point data of the last converged state, index
  // active_cell_index * n_q + q (valid for locally owned cells). An elastic
  // material has no plastic state: `states` is then empty and every point
  // is at zero plastic strain (state_at()).
  std::vector<PlasticState> states;
  std::vector<GeneralisedVector> stresses;
  std::vector<double> strength;
  const PlasticState& state_at(unsigned int qp) const;
  // The same of the last evaluation made with keep_trial, and its plate forces.
  std::vector<PlasticState> trial_states;
  std::vector<GeneralisedVector> trial_stresses;
  TopForces trial_forces;
  // Commits the trial state as the converged one.
  void accept_trial();
  // The tangent of an elastic material does not depend on u: assembled once,
  // and factorised once by a MUMPS solver kept for the run (PETSc does not
  // factorise an unchanged matrix again).
  bool constant_jacobian_assembled = false;
  dealii::SolverControl direct_control{1, 0.0};
  std::unique_ptr<dealii::PETScWrappers::SparseDirectMUMPS> constant_jacobian_solver;

  double pressure_load_norm = 0.0;  // ||F_p0||_inf, scale of the residual tolerance
  double current_top_displacement = 0.0;
  TopForces last_forces;
  unsigned int linear_iterations = 0;

  std::vector<LoadStepRecord> records;
  std::vector<Profiles> profile_records;
  std::vector<std::pair<double, std::string>> pvd_entries;
};
}  // namespace gouge::continuum
