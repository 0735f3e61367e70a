// Nonlinear solve of one load step with SUNDIALS KINSOL (deal.II wrapper,
// as in step-77): Newton with line search, the consistent tangent assembled in
// setup_jacobian, PETSc linear solvers in solve_with_jacobian.
#include "continuum/shear_layer_impl.hpp"

#include <deal.II/base/utilities.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/sundials/kinsol.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <stdexcept>

namespace gouge::continuum {
using namespace dealii;

void ShearLayer::Implementation::solve_linear(const Vector& rhs, Vector& dst, const double) {
  TimerOutput::Scope phase(timer, "linear solve");
  const bool direct = prm.linear_solver == "direct" ||
                      (prm.linear_solver == "automatic" && dof_handler.n_dofs() <= prm.direct_solver_max_dofs);
  if (direct) {
    SolverControl control(1, 0.0);
    PETScWrappers::SparseDirectMUMPS solver(control, comm);
    solver.solve(jacobian, dst, rhs);
    linear_iterations += 1;
  } else {
    // The Cosserat tangent is not symmetric with non-associated flow: GMRES.
    SolverControl control(5000, std::max(1e-300, prm.linear_tolerance * rhs.l2_norm()));
    PETScWrappers::SolverGMRES solver(control, comm, PETScWrappers::SolverGMRES::AdditionalData(200));
    PETScWrappers::PreconditionBoomerAMG::AdditionalData amg;
    amg.symmetric_operator = false;
    amg.strong_threshold = 0.5;  // recommended for 2D in deal.II's documentation
    PETScWrappers::PreconditionBoomerAMG preconditioner(jacobian, amg);
    dst = 0.0;
    solver.solve(jacobian, dst, rhs, preconditioner);
    linear_iterations += control.last_step();
    debug << "    GMRES + BoomerAMG: " << control.last_step() << " iterations\n";
  }
  zero_constraints.set_zero(dst);
}

Vector ShearLayer::Implementation::predictor(const double top_displacement) const {
  // Extrapolating the last converged increment puts the Gauss points that sit
  // on the yield surface clearly on the loading side, where the consistent
  // tangent is the derivative of the residual (Newton converges from there).
  Vector u(solution);
  const double last = current_top_displacement - previous_top_displacement;
  if (has_previous && last != 0.0) {
    Vector increment(solution);
    increment.add(-1.0, previous_solution);
    u.add((top_displacement - current_top_displacement) / last, increment);
  }
  return u;
}

bool ShearLayer::Implementation::solve_step(const double top_displacement, unsigned int& iterations,
                                            const Response response) {
  iterations = 0;
  make_constraints(top_displacement, step_constraints);
  Vector u = predictor(top_displacement);
  step_constraints.distribute(u);

  Vector F(owned, comm);
  residual_at(u, F, response);
  const double f0 = F.linfty_norm();
  const double tol = std::max(prm.absolute_tolerance, prm.relative_tolerance * std::max(f0, pressure_load_norm));

  bool ok = true;
  if (f0 > tol) {
    using KINSOL = SUNDIALS::KINSOL<Vector>;
    KINSOL::AdditionalData data(KINSOL::AdditionalData::linesearch, prm.max_newton_iterations,
                                /*function_tolerance=*/tol,
                                /*step_tolerance=*/1e-300,
                                /*no_init_setup=*/false,
                                /*maximum_setup_calls=*/prm.maximum_setup_calls,
                                // KINSOL's default cap on the scaled Newton step is
                                // 1000 ||u0|| (about 1 when u0 = 0): it turned the
                                // linear pressure step of a 1e5-DoF layer into
                                // hundreds of 7 % steps. The line search guards the step.
                                /*maximum_newton_step=*/1e12);
    KINSOL solver(data, comm);
    solver.reinit_vector = [&](Vector& v) { v.reinit(owned, comm); };
    solver.residual = [&](const Vector& src, Vector& dst) -> int {
      try {
        residual_at(src, dst, response);
        if (debugging)  // the norm is collective: every rank computes it
          debug << "    residual " << dst.linfty_norm() << " (tol " << tol << ")\n";
      } catch (const std::exception&) {
        return 1;  // recoverable: KINSOL shortens the step
      }
      return 0;
    };
    solver.setup_jacobian = [&](const Vector& current_u, const Vector&) -> int {
      try {
        jacobian_at(current_u, response);
        debug << "    setup_jacobian\n";
      } catch (const std::exception&) {
        return 1;
      }
      return 0;
    };
    solver.solve_with_jacobian = [&](const Vector& rhs, Vector& dst, const double tolerance) -> int {
      try {
        solve_linear(rhs, dst, tolerance);
        if (debugging) debug << "    solve |rhs| " << rhs.linfty_norm() << " |dst| " << dst.linfty_norm() << "\n";
      } catch (const std::exception&) {
        return -1;
      }
      return 0;
    };
    try {
      iterations = solver.solve(u);
    } catch (const std::exception&) {
      ok = false;
    }
    // deal.II 9.4 checks KINSOL's return code only in debug builds, so the
    // convergence is decided here on the residual itself.
    if (ok) {
      try {
        residual_at(u, F, response);
        const double f = F.linfty_norm();
        ok = std::isfinite(f) && f <= tol * (1.0 + 1e-6);
      } catch (const std::exception&) {
        ok = false;
      }
    }
  }
  if (!ok) {
    ghosted = solution;  // scratch back to the last converged state
    return false;
  }

  step_constraints.distribute(u);
  previous_solution = solution;
  previous_top_displacement = current_top_displacement;
  has_previous = true;
  solution = u;
  ghosted = solution;
  {
    TimerOutput::Scope phase(timer, "state update");
    assemble(ghosted, nullptr, nullptr, /*commit=*/true, &last_forces, response);
  }
  current_top_displacement = top_displacement;
  return true;
}

double ShearLayer::jacobian_check(const double top_displacement, const double h) {
  auto& m = *impl;
  m.make_constraints(top_displacement, m.step_constraints);
  Vector u = m.predictor(top_displacement);
  m.step_constraints.distribute(u);
  Vector v(m.owned, m.comm);
  for (const auto i : m.owned) v[i] = std::sin(1.0 + 7.0 * i);  // deterministic "random" direction
  v.compress(VectorOperation::insert);
  m.zero_constraints.set_zero(v);
  m.jacobian_at(u, Response::elastoplastic);
  Vector Jv(m.owned, m.comm), Fp(m.owned, m.comm), Fm(m.owned, m.comm), up(u), um(u);
  m.jacobian.vmult(Jv, v);
  up.add(h, v);
  um.add(-h, v);
  m.residual_at(up, Fp, Response::elastoplastic);
  m.residual_at(um, Fm, Response::elastoplastic);
  Fp.add(-1.0, Fm);
  Fp *= 1.0 / (2.0 * h);
  Fp.add(-1.0, Jv);
  m.ghosted = m.solution;
  return Fp.linfty_norm() / Jv.linfty_norm();
}
}  // namespace gouge::continuum
