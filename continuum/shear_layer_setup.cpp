// Mesh, periodicity, DoFs, constraints and the ShearLayer facade.
#include "continuum/shear_layer_impl.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/utilities.h>
#include <deal.II/dofs/dof_tools.h>
#include <deal.II/fe/fe_q.h>
#include <deal.II/grid/grid_generator.h>
#include <deal.II/grid/grid_tools.h>
#include <deal.II/lac/dynamic_sparsity_pattern.h>
#include <deal.II/lac/sparsity_tools.h>
#include <deal.II/numerics/vector_tools.h>

#include <cstdlib>
#include <iostream>

namespace gouge::continuum {
using namespace dealii;

ShearLayer::Implementation::Implementation(const ShearLayerParameters& parameters, MPI_Comm communicator)
    : prm(parameters),
      material(parameters.material()),
      comm(communicator),
      rank(Utilities::MPI::this_mpi_process(communicator)),
      pcout(std::cout, rank == 0),
      timer(communicator, pcout, TimerOutput::never, TimerOutput::wall_times),
      debugging(std::getenv("GOUGE_FE_DEBUG") != nullptr),
      debug(std::cerr, debugging && rank == 0),
      triangulation(communicator),
      fe(FE_Q<dim>(parameters.displacement_degree), dim, FE_Q<dim>(parameters.rotation_degree), 1),
      quadrature(std::max(parameters.displacement_degree, parameters.rotation_degree) + 1),
      face_quadrature(std::max(parameters.displacement_degree, parameters.rotation_degree) + 1) {
  prm.validate();
  TimerOutput::Scope phase(timer, "setup");
  make_mesh();
  setup_dofs();
}

void ShearLayer::Implementation::make_mesh() {
  // An x-uniform scene is solved on its reduced mesh (solved_cells_x()).
  GridGenerator::subdivided_hyper_rectangle(triangulation, {prm.solved_cells_x(), prm.cells_y}, Point<dim>(0.0, 0.0),
                                            Point<dim>(prm.length, prm.height),
                                            /*colorize=*/true);
  // Periodicity is registered on the coarse mesh, before refinement, so that
  // p4est keeps the periodic neighbours as ghosts (TOOLCHAIN.md pitfall 8).
  std::vector<GridTools::PeriodicFacePair<parallel::distributed::Triangulation<dim>::cell_iterator>> pairs;
  GridTools::collect_periodic_faces(triangulation, left_id, right_id, /*direction=*/0, pairs);
  triangulation.add_periodicity(pairs);
  triangulation.refine_global(prm.refinements);
}

void ShearLayer::Implementation::make_constraints(const double top_displacement, AffineConstraints<double>& c) const {
  c.clear();
  c.reinit(relevant);
  // Periodicity first; interpolate_boundary_values then skips the already
  // constrained slave corner dofs, which follow their (Dirichlet) masters.
  DoFTools::make_periodicity_constraints(dof_handler, left_id, right_id, /*direction=*/0, c);
  const ComponentMask all(dim + 1, true);
  ComponentMask top_mask(dim + 1, false);
  top_mask.set(0, true);  // u_x prescribed, u_y free under the traction -p0
  if (prm.rotation_fixed) top_mask.set(dim, true);
  ComponentMask bottom_mask(dim + 1, true);
  if (!prm.rotation_fixed) bottom_mask.set(dim, false);
  VectorTools::interpolate_boundary_values(dof_handler, bottom_id, Functions::ZeroFunction<dim>(dim + 1), c,
                                           bottom_mask);
  dealii::Vector<double> top_values(dim + 1);
  top_values[0] = top_displacement;
  VectorTools::interpolate_boundary_values(dof_handler, top_id, Functions::ConstantFunction<dim>(top_values), c,
                                           top_mask);
  c.close();
}

void ShearLayer::Implementation::setup_dofs() {
  dof_handler.reinit(triangulation);
  dof_handler.distribute_dofs(fe);
  owned = dof_handler.locally_owned_dofs();
  DoFTools::extract_locally_relevant_dofs(dof_handler, relevant);

  ComponentMask ux(dim + 1, false), uy(dim + 1, false);
  ux.set(0, true);
  uy.set(1, true);
  top_x_dofs = DoFTools::extract_boundary_dofs(dof_handler, ux, {top_id});
  top_y_dofs = DoFTools::extract_boundary_dofs(dof_handler, uy, {top_id});

  make_constraints(0.0, zero_constraints);
  make_constraints(0.0, step_constraints);

  DynamicSparsityPattern dsp(relevant);
  DoFTools::make_sparsity_pattern(dof_handler, dsp, zero_constraints, /*keep_constrained_dofs=*/false);
  SparsityTools::distribute_sparsity_pattern(dsp, owned, comm, relevant);
  jacobian.reinit(owned, owned, dsp, comm);

  solution.reinit(owned, comm);
  previous_solution.reinit(owned, comm);
  ghosted.reinit(owned, relevant, comm);

  const unsigned int n_q = quadrature.size();
  const std::size_t n_points = triangulation.n_active_cells() * n_q;
  states.assign(material.is_plastic() ? n_points : 0, material.initial_state());
  trial_states = states;
  stresses.assign(n_points, GeneralisedVector{});
  trial_stresses = stresses;
  strength.assign(triangulation.n_active_cells() * n_q, 1.0);
  const auto& points = quadrature.get_points();
  for (const auto& cell : dof_handler.active_cell_iterators())
    if (cell->is_locally_owned())
      for (unsigned int q = 0; q < n_q; ++q) {
        // Map the reference point on the axis-aligned rectangle.
        const double y = cell->vertex(0)[1] + points[q][1] * (cell->vertex(2)[1] - cell->vertex(0)[1]);
        strength[cell->active_cell_index() * n_q + q] = prm.imperfection_strength(y);
        if (!states.empty()) states[cell->active_cell_index() * n_q + q].void_ratio = prm.initial_void_ratio(y);
      }
}

// ---------------------------------------------------------------- facade

ShearLayer::ShearLayer(const ShearLayerParameters& parameters, MPI_Comm communicator)
    : impl(std::make_unique<Implementation>(parameters, communicator)) {}

ShearLayer::~ShearLayer() = default;

std::uint64_t ShearLayer::n_dofs() const { return impl->dof_handler.n_dofs(); }

std::uint64_t ShearLayer::n_active_cells() const { return impl->triangulation.n_global_active_cells(); }

unsigned int ShearLayer::n_ranks() const { return Utilities::MPI::n_mpi_processes(impl->comm); }

bool ShearLayer::solve_load_step(const double top_displacement, unsigned int& newton_iterations) {
  return impl->solve_step(top_displacement, newton_iterations);
}

Profiles ShearLayer::profiles() const { return impl->compute_profiles(); }

LoadStepRecord ShearLayer::last_record() const {
  LoadStepRecord r;
  r.top_displacement = impl->current_top_displacement;
  r.force_x = impl->last_forces.x;
  r.force_y = impl->last_forces.y;
  return r;
}

const std::vector<LoadStepRecord>& ShearLayer::history() const { return impl->records; }

const std::vector<Profiles>& ShearLayer::profile_history() const { return impl->profile_records; }

std::vector<PhaseTime> ShearLayer::phase_times() const { return impl->phase_times(); }

std::vector<PhaseTime> ShearLayer::Implementation::phase_times() const {
  // In the order of a load step, not TimerOutput's alphabetical one.
  static const char* const order[] = {"setup",        "assembly: residual", "assembly: Jacobian", "linear solve",
                                      "state update", "profiles",           "output: VTU",        "output: HDF5"};
  const auto seconds = timer.get_summary_data(TimerOutput::total_wall_time);
  const auto calls = timer.get_summary_data(TimerOutput::n_calls);
  std::vector<PhaseTime> phases;
  for (const char* name : order)
    if (const auto c = calls.find(name); c != calls.end() && c->second > 0)
      phases.push_back({name, seconds.at(name), static_cast<unsigned int>(c->second)});
  return phases;
}
}  // namespace gouge::continuum
