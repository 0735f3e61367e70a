// Load stepping with step cutting, records and checkpoints; error norms
// against the closed-form elastic solution.
#include "continuum/band_width.hpp"
#include "continuum/fe_hdf5.hpp"
#include "continuum/shear_layer_impl.hpp"
#include "io/hdf5_file.hpp"

#include <deal.II/base/function.h>
#include <deal.II/base/timer.h>
#include <deal.II/base/utilities.h>
#include <deal.II/lac/vector.h>
#include <deal.II/numerics/vector_tools.h>

#include <algorithm>
#include <cmath>
#include <exception>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gouge::continuum {
using namespace dealii;

namespace {
// Rates between two converged states and the plastic increment of the step.
void add_increments(Profiles& current, const Profiles* previous, const double dt) {
  const std::pair<Profile, Profile> rates[] = {{Profile::displacement_x, Profile::velocity_x},
                                               {Profile::displacement_y, Profile::velocity_y},
                                               {Profile::rotation, Profile::spin},
                                               {Profile::shear_strain, Profile::shear_strain_rate},
                                               {Profile::plastic_strain, Profile::plastic_strain_rate}};
  const std::size_t n = current.y.size();
  for (const auto& [field, rate] : rates) {
    std::vector<double> r(n, 0.0);
    if (previous && dt > 0.0)
      for (std::size_t j = 0; j < n; ++j) r[j] = (current[field][j] - (*previous)[field][j]) / dt;
    current[rate] = std::move(r);
  }
  std::vector<double> inc(n, 0.0);
  if (previous)
    for (std::size_t j = 0; j < n; ++j)
      inc[j] = current[Profile::plastic_strain][j] - (*previous)[Profile::plastic_strain][j];
  current[Profile::plastic_strain_increment] = std::move(inc);
}
}  // namespace

RunSummary ShearLayer::run(const bool write_output, const std::string& parameter_text) {
  return run(RunOptions{write_output, {}, parameter_text});
}

RunSummary ShearLayer::run(const RunOptions& options) {
  auto& m = *impl;
  const auto& p = m.prm;
  const bool write_output = options.write_output;
  Timer timer(m.comm, /*sync_lap_times=*/true);
  RunSummary summary;
  // Rank 0 only, and only when asked.
  const auto say = [&](const std::ostringstream& line) {
    if (options.progress && m.rank == 0) options.progress(line.str());
  };
  m.records.clear();
  m.profile_records.clear();
  m.pvd_entries.clear();

  if (write_output && m.rank == 0) std::filesystem::create_directories(p.output_directory);
  MPI_Barrier(m.comm);

  // Scale of the residual tolerance: the nodal load of p0 alone.
  {
    m.make_constraints(0.0, m.step_constraints);
    Vector zero(m.owned, m.comm), F(m.owned, m.comm);
    m.residual_at(zero, F, Response::elastoplastic);
    m.pressure_load_norm = F.linfty_norm();
  }

  // fe.h5 is written on rank 0 and refused (io::NonFiniteOutputError, the file
  // on disk left as it was) when a number in it is not finite: checkpoint()
  // then returns false on every rank and the run stops, keeping the last good
  // file. Any other failure to write is rethrown (exit 1) on every rank.
  std::string last_good_file = "no fe.h5 was written by this run";
  std::string refused_output;
  auto checkpoint = [&](const std::string& status, bool completed) -> bool {
    if (!write_output || !p.write_hdf5) return true;
    // On every rank: the timer's sections synchronise the ranks.
    TimerOutput::Scope phase(m.timer, "output: HDF5");
    int outcome = 0;  // 0 written, 1 refused as non-finite, 2 failed
    std::exception_ptr failure;
    if (m.rank == 0) {
      FeFileContent c;
      c.parameters = options.parameter_text;
      c.status = status;
      c.completed = completed;
      c.length = p.length;
      c.height = p.height;
      c.normal_pressure = p.normal_pressure;
      c.run_id = p.source_run_id;
      c.steps = m.records;
      c.profiles = m.profile_records;
      try {
        write_fe_file(p.output_directory + "/fe.h5", c);
      } catch (const io::NonFiniteOutputError& e) {
        outcome = 1;
        refused_output = e.what();
      } catch (...) {
        outcome = 2;
        failure = std::current_exception();
      }
    }
    MPI_Bcast(&outcome, 1, MPI_INT, 0, m.comm);
    if (outcome == 2) {
      if (failure) std::rethrow_exception(failure);
      throw std::runtime_error("fe.h5 could not be written (rank 0 failed)");
    }
    if (outcome == 1) return false;
    last_good_file = "the last good fe.h5 (" + std::to_string(m.records.size()) + " load-step records, status '" +
                     status.substr(0, status.find(':')) + "') is kept";
    return true;
  };
  // The run stops when fe.h5 would hold a NaN or Inf (exit 3 in gouge fe).
  auto refused = [&](const std::string& before) {
    summary.completed = false;
    summary.message =
        (before.empty() ? "" : before + "; ") + "fe.h5 was not written: " + refused_output + "; " + last_good_file;
  };

  auto record = [&](unsigned int step, double dt, unsigned int its, unsigned int cuts) {
    Profiles prof = m.compute_profiles();
    add_increments(prof, m.profile_records.empty() ? nullptr : &m.profile_records.back(), dt);
    LoadStepRecord r;
    r.step = step;
    r.time = m.current_top_displacement / p.top_velocity;
    r.top_displacement = m.current_top_displacement;
    r.top_displacement_y = prof[Profile::displacement_y].back();  // nearest level to the plate
    r.force_x = m.last_forces.x;
    r.force_y = m.last_forces.y;
    r.newton_iterations = its;
    r.cuts = cuts;
    const auto& inc = prof[Profile::plastic_strain_increment];
    const bool plastic = *std::max_element(inc.begin(), inc.end()) > 0.0;
    if (step > 0) r.band_width = half_maximum_width(prof.y, plastic ? inc : prof[Profile::shear_strain_rate]).width;
    std::ostringstream line;
    line << "  step " << r.step << "  u_top " << r.top_displacement << "  F_x " << r.force_x << "  F_y " << r.force_y
         << "  Newton " << r.newton_iterations << "  cuts " << r.cuts << "  band " << r.band_width;
    say(line);
    m.records.push_back(r);
    m.profile_records.push_back(std::move(prof));
    if (write_output && p.vtu_interval > 0 && step % p.vtu_interval == 0) m.write_vtu(step, r.time);
  };

  // Step 0: the normal pressure alone.
  unsigned int its = 0;
  m.current_top_displacement = 0.0;
  m.has_previous = false;
  // From the stress-free state a cohesionless material sits on the apex of
  // its cone, where the return map is not differentiable: the pressure step
  // is solved elastically first and then re-solved with plasticity from that
  // state (no iteration at all when the elastic K0 state is admissible).
  bool pressure_ok = true;
  if (m.material.is_plastic()) {
    pressure_ok = m.solve_step(0.0, its, Response::elastic);
    summary.total_newton_iterations += its;
  }
  // Every way out of run() reports the time and, when asked, the phases.
  auto finish = [&]() -> RunSummary {
    summary.wall_time = timer.wall_time();
    summary.phases = m.phase_times();
    std::ostringstream line;
    line << "shear layer: " << summary.message << "; " << summary.converged_shear_steps << " shear steps, "
         << summary.total_newton_iterations << " Newton iterations, " << summary.total_cuts << " cuts, wall time "
         << summary.wall_time << " s";
    say(line);
    for (const PhaseTime& t : summary.phases) {
      std::ostringstream phase;
      phase << "  " << std::left << std::setw(24) << t.phase << std::right << std::setw(10) << std::fixed
            << std::setprecision(3) << t.seconds << " s  " << std::setw(6) << t.calls << " calls";
      say(phase);
    }
    return summary;
  };
  if (!pressure_ok || !m.solve_step(0.0, its, Response::elastoplastic)) {
    std::ostringstream os;
    os << "the pressure step (p0 alone, no shear) did not converge: " << m.failure_reason << "; residual "
       << m.failure_residual;
    summary.message = os.str();
    if (!checkpoint("stopped: " + summary.message, false)) refused(summary.message);
    return finish();
  }
  summary.total_newton_iterations += its;
  record(0, 0.0, its, 0);
  if (!checkpoint("running", false)) {
    refused("");
    return finish();
  }

  // Step cutting: the step is nominal / 2^level. A failure raises the level
  // (the step is retried from the last converged state); two successes lower
  // it again. The run stops when the level would exceed 'Maximum step cuts',
  // so the smallest step tried is nominal / 2^max_cuts.
  const double target = p.final_top_displacement;
  const double nominal = target / p.load_steps;
  unsigned int n = 0, level = 0, successes = 0;
  while (std::abs(target - m.current_top_displacement) > 1e-12 * std::abs(target)) {
    const double step = std::ldexp(nominal, -static_cast<int>(level));
    const double remaining = target - m.current_top_displacement;
    const double increment = (std::abs(step) < std::abs(remaining)) ? step : remaining;
    const double previous = m.current_top_displacement;
    if (m.solve_step(previous + increment, its)) {
      ++n;
      summary.total_newton_iterations += its;
      record(n, increment / p.top_velocity, its, level);
      if (level > 0 && ++successes >= 2) {
        --level;
        successes = 0;
      }
      if (n % 10 == 0 && !checkpoint("running", false)) {
        refused("");
        summary.converged_shear_steps = n;
        return finish();
      }
    } else {
      ++summary.total_cuts;
      successes = 0;
      if (++level > p.max_cuts) {
        std::ostringstream os;
        os << "load step from top displacement " << previous << " by " << increment << " did not converge after "
           << p.max_cuts << " step cuts (parameter 'Maximum step cuts'): shear step " << n + 1 << ", cut level "
           << level - 1 << ", " << m.failure_reason << ", residual " << m.failure_residual
           << "; the last converged state (top displacement " << previous << ", shear step " << n << ") is written";
        summary.message = os.str();
        summary.converged_shear_steps = n;
        if (!checkpoint("stopped: " + summary.message, false)) refused(summary.message);
        return finish();
      }
      // A recovered failure is one line of ours (KINSOL's own text is kept by
      // solve_step, not printed).
      std::ostringstream line;
      line << "  shear step " << n + 1 << " cut to 1/" << (1u << level)
           << " of its nominal size: from top displacement " << previous << " by " << increment
           << " the nonlinear solver failed (" << m.failure_reason << "; residual " << m.failure_residual << ")";
      say(line);
    }
  }
  summary.converged_shear_steps = n;
  if (!checkpoint("completed", true)) {
    refused("");
    return finish();
  }
  summary.completed = true;
  summary.message = "completed";
  return finish();
}

namespace {
class ExactSolution : public Function<dim> {
 public:
  explicit ExactSolution(const ClosedFormShearLayer& s) : Function<dim>(dim + 1), exact(s) {}
  double value(const Point<dim>& p, const unsigned int c) const override {
    return c == 0 ? exact.displacement_x(p[1]) : c == 1 ? exact.displacement_y(p[1]) : exact.rotation(p[1]);
  }
  Tensor<1, dim> gradient(const Point<dim>& p, const unsigned int c) const override {
    Tensor<1, dim> g;
    g[1] = c == 0   ? exact.displacement_x_derivative(p[1])
           : c == 1 ? exact.displacement_y_derivative(p[1])
                    : exact.rotation_derivative(p[1]);
    return g;
  }

 private:
  const ClosedFormShearLayer& exact;
};
}  // namespace

ErrorNorms ShearLayer::errors(const ClosedFormShearLayer& exact) const {
  auto& m = *impl;
  const ExactSolution f(exact);
  const QGauss<dim> q(std::max(m.prm.displacement_degree, m.prm.rotation_degree) + 3);
  const Functions::ConstantFunction<dim> dummy(0.0, dim + 1);
  const ComponentSelectFunction<dim> u_mask(std::make_pair(0u, 2u), dim + 1), w_mask(dim, dim + 1);
  dealii::Vector<float> cell_errors(m.triangulation.n_active_cells());
  auto norm = [&](const ComponentSelectFunction<dim>& mask, VectorTools::NormType type) {
    VectorTools::integrate_difference(m.dof_handler, m.ghosted, f, cell_errors, q, type, &mask);
    return VectorTools::compute_global_error(m.triangulation, cell_errors, type);
  };
  ErrorNorms e;
  e.l2_displacement = norm(u_mask, VectorTools::L2_norm);
  e.h1_displacement = norm(u_mask, VectorTools::H1_seminorm);
  e.l2_rotation = norm(w_mask, VectorTools::L2_norm);
  e.h1_rotation = norm(w_mask, VectorTools::H1_seminorm);
  return e;
}
}  // namespace gouge::continuum
