// Nonlinear solve of one load step with SUNDIALS KINSOL (deal.II wrapper,
// as in step-77): Newton with line search, the consistent tangent assembled in
// setup_jacobian, PETSc linear solvers in solve_with_jacobian.
#include "continuum/shear_layer_impl.hpp"

#include <deal.II/base/utilities.h>
#include <deal.II/lac/petsc_precondition.h>
#include <deal.II/lac/petsc_solver.h>
#include <deal.II/lac/solver_control.h>
#include <deal.II/sundials/kinsol.h>

#include <kinsol/kinsol.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <limits>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gouge::continuum {
using namespace dealii;

namespace {
using KinsolSolver = SUNDIALS::KINSOL<Vector>;

// KINSOL says why it gave up through its error handler, whose default prints
// "[KINSOL ERROR] ..." to stderr, also for a load step that is then cut and
// recovers. This handler keeps the message instead: solve_step() puts it into
// its one-line reason (the cut line of a verbose run, the stop message).
void keep_kinsol_message(int, const char*, const char*, char* message, void* kept) {
  *static_cast<std::string*>(kept) = message;
}

#if !DEAL_II_VERSION_GTE(9, 5, 0)
// deal.II 9.4 creates the KINSOL memory inside KINSOL::solve() and keeps it
// private, with no hook before KINSol() runs (9.5 adds custom_setup). The
// member is named in an explicit instantiation, where access is not checked
// (C++20 [temp.spec.general]/6): Expose defines KinsolMemory's friend, which
// returns the member pointer.
struct KinsolMemory {
  using type = void* KinsolSolver::*;
  friend type member(KinsolMemory);
};
template <class Tag, typename Tag::type pointer>
struct Expose {
  friend typename Tag::type member(Tag) { return pointer; }
};
template struct Expose<KinsolMemory, &KinsolSolver::kinsol_mem>;
#endif
}  // namespace

void ShearLayer::Implementation::solve_linear(const Vector& rhs, Vector& dst, const double) {
  TimerOutput::Scope phase(timer, "linear solve");
  const bool direct = prm.linear_solver == "direct" ||
                      (prm.linear_solver == "automatic" && dof_handler.n_dofs() <= prm.direct_solver_max_dofs);
  if (direct && constant_jacobian_assembled) {
    if (!constant_jacobian_solver)
      constant_jacobian_solver = std::make_unique<PETScWrappers::SparseDirectMUMPS>(direct_control, comm);
    constant_jacobian_solver->solve(jacobian, dst, rhs);
    linear_iterations += 1;
  } else if (direct) {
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
  failure_reason.clear();
  failure_residual = 0.0;
  make_constraints(top_displacement, step_constraints);
  Vector u = predictor(top_displacement);
  step_constraints.distribute(u);

  Vector F(owned, comm);
  double f0 = 0.0;
  try {
    // Kept: when the guess is accepted as it is (a linear step), this is its state.
    residual_at(u, F, response, /*keep_trial=*/true);
    f0 = F.linfty_norm();
  } catch (const std::exception& e) {
    f0 = std::numeric_limits<double>::infinity();
    failure_reason = std::string("the residual of the initial guess could not be evaluated (") + e.what() + ")";
  }
  // When the predictor is (nearly) exact, as in a linear step, ||F(guess)||
  // is round-off and would set an unreachable tolerance (measured: an elastic
  // layer under p0 = 0 cut its steps): the load of the step itself, the
  // residual of the last converged state with the new plate position, is
  // part of the scale. It only raises the tolerance: when the guess already meets the tolerance
  // without it (the extrapolated guess of an elastic step), the step is
  // accepted either way and the residual is not evaluated.
  const double tol_without_step_load =
      std::max(prm.absolute_tolerance, prm.relative_tolerance * std::max(f0, pressure_load_norm));
  double step_load = 0.0;
  if (has_previous && f0 < std::numeric_limits<double>::infinity() && f0 > tol_without_step_load) {
    Vector u_last(solution);
    step_constraints.distribute(u_last);
    Vector F_last(owned, comm);
    try {
      residual_at(u_last, F_last, response);
      step_load = F_last.linfty_norm();
    } catch (const std::exception&) {
      step_load = 0.0;  // the scale then falls back to the other two
    }
  }
  const double tol =
      std::max(prm.absolute_tolerance, prm.relative_tolerance * std::max({f0, pressure_load_norm, step_load}));

  bool ok = failure_reason.empty();
  if (ok && f0 > tol) {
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
    // KINSOL's own account of a failure (keep_kinsol_message), installed before
    // KINSol() can report anything: by custom_setup, or in 9.4 at the first
    // residual evaluation (the first callback KINSol() makes).
    std::string kinsol_message;
    auto quiet_kinsol = [&kinsol_message](void* kinsol_memory) {
      if (kinsol_memory) KINSetErrHandlerFn(kinsol_memory, keep_kinsol_message, &kinsol_message);
    };
#if DEAL_II_VERSION_GTE(9, 5, 0)
    solver.custom_setup = quiet_kinsol;
#endif
#if !DEAL_II_VERSION_GTE(9, 5, 0)
    bool kinsol_quiet = false;
#endif
    // KINSOL's backtracking stops only when the step falls below
    // step_tolerance / |Newton step|: with the step tolerance above and an
    // infinite Newton step (singular tangent) that bound is 0 and the line
    // search never ends (the measured 1-hour hang). Every KINSOL callback is
    // therefore bounded and checked here, and a failure says why.
    unsigned int evaluations_since_solve = 0;
    double last_norm = f0;
    auto fail = [&](const std::string& why) {
      if (failure_reason.empty()) failure_reason = why;
      return -1;  // unrecoverable: KINSOL returns, the load step is cut
    };
    solver.reinit_vector = [&](Vector& v) { v.reinit(owned, comm); };
    solver.residual = [&](const Vector& src, Vector& dst) -> int {
#if !DEAL_II_VERSION_GTE(9, 5, 0)
      if (!kinsol_quiet) quiet_kinsol(solver.*member(KinsolMemory{}));
      kinsol_quiet = true;
#endif
      if (++evaluations_since_solve > prm.max_line_search_steps + 1) {
        std::ostringstream os;
        os << "the line search did not reduce the residual in " << prm.max_line_search_steps
           << " steps (parameter 'Nonlinear solver/Maximum line search steps')";
        return fail(os.str());
      }
      if (!std::isfinite(src.linfty_norm())) return fail("a Newton iterate is not finite");
      try {
        residual_at(src, dst, response);
      } catch (const std::exception& e) {
        return fail(std::string("the residual could not be evaluated (") + e.what() + ")");
      }
      const double norm = dst.linfty_norm();  // collective: every rank computes it
      if (!std::isfinite(norm)) return fail("the residual is not finite");
      last_norm = norm;
      debug << "    residual " << norm << " (tol " << tol << ")\n";
      return 0;
    };
    solver.setup_jacobian = [&](const Vector& current_u, const Vector&) -> int {
      try {
        jacobian_at(current_u, response);
        debug << "    setup_jacobian\n";
      } catch (const std::exception& e) {
        return fail(std::string("the tangent could not be assembled (") + e.what() + ")");
      }
      return 0;
    };
    solver.solve_with_jacobian = [&](const Vector& rhs, Vector& dst, const double tolerance) -> int {
      evaluations_since_solve = 0;
      try {
        solve_linear(rhs, dst, tolerance);
      } catch (const std::exception& e) {
        return fail(std::string("the linear solver failed (") + e.what() + ")");
      }
      const double step = dst.linfty_norm();
      if (debugging) debug << "    solve |rhs| " << rhs.linfty_norm() << " |dst| " << step << "\n";
      // MUMPS returns inf/NaN rather than an error for a singular tangent.
      if (!std::isfinite(step)) return fail("the Newton step is not finite (singular tangent)");
      return 0;
    };
    try {
      iterations = solver.solve(u);
    } catch (const std::exception& e) {
      fail(std::string("KINSOL failed (") + e.what() + ")");
    }
    failure_residual = last_norm;
    // deal.II 9.4 checks KINSOL's return code only in debug builds, so the
    // convergence is decided here on the residual itself.
    if (failure_reason.empty()) {
      try {
        residual_at(u, F, response, /*keep_trial=*/true);  // the state update if converged
        failure_residual = F.linfty_norm();
      } catch (const std::exception& e) {
        fail(std::string("the residual could not be evaluated (") + e.what() + ")");
      }
    }
    if (failure_reason.empty() && !(failure_residual <= tol * (1.0 + 1e-6))) {
      std::ostringstream os;
      os << "the residual did not reach the tolerance " << tol << " within " << prm.max_newton_iterations
         << " Newton iterations (parameter 'Nonlinear solver/Maximum iterations')";
      // Here KINSOL itself gave up (a failure of ours above already says why,
      // and KINSOL's message would only repeat that a callback failed).
      if (!kinsol_message.empty()) os << " (KINSOL: " << kinsol_message << ")";
      failure_reason = os.str();
    }
    ok = failure_reason.empty();
  }
  if (!ok) {
    if (failure_residual == 0.0) failure_residual = f0;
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
    // The last kept evaluation was at this iterate (with its constraints
    // distributed, as `solution` is): its state is the converged one.
    TimerOutput::Scope phase(timer, "state update");
    accept_trial();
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
