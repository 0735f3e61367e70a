// The Cosserat shear-layer scene: mesh, periodic constraints, assembly with the
// consistent tangent, KINSOL Newton solve per load step, load-step cutting.
// The deal.II objects live behind a pointer (shear_layer_impl.hpp) so that
// users of this header compile without deal.II's heavy headers.
#pragma once

#include "continuum/closed_form_shear_layer.hpp"
#include "continuum/fe_records.hpp"
#include "continuum/shear_layer_parameters.hpp"

#include <mpi.h>

#include <cstdint>
#include <memory>
#include <functional>
#include <string>
#include <vector>

namespace gouge::continuum {
struct ErrorNorms {
  double l2_displacement = 0.0, h1_displacement = 0.0;  // H1: seminorm
  double l2_rotation = 0.0, h1_rotation = 0.0;
};

// Wall time spent in one phase of the model since it was constructed
// (deal.II TimerOutput sections; on several ranks, rank 0's clock after
// the phase's collective operations).
struct PhaseTime {
  std::string phase;
  double seconds = 0.0;
  unsigned int calls = 0;
};

struct RunSummary {
  bool completed = false;
  std::string message;
  unsigned int converged_shear_steps = 0;
  unsigned int total_newton_iterations = 0;
  unsigned int total_cuts = 0;
  double wall_time = 0.0;         // of run()
  std::vector<PhaseTime> phases;  // setup, assembly, linear solve, ... (see ShearLayer::phase_times)
};

struct RunOptions {
  // fe.h5, VTU/PVD into parameters.output_directory.
  bool write_output = false;
  // Called on rank 0 with one line for every converged load step and every cut as it
  // happens, the summary, and one line per phase of the wall time at the end; empty:
  // quiet. The library itself prints nothing (the command line prints these lines).
  std::function<void(const std::string&)> progress;
  // Stored in fe.h5 as the parameters used (the text of the parameter file).
  std::string parameter_text;
};

class ShearLayer {
 public:
  ShearLayer(const ShearLayerParameters& parameters, MPI_Comm communicator);
  ~ShearLayer();

  // Of the mesh solved, which for an x-uniform scene has
  // parameters.solved_cells_x() cells along x, not 'Cells x'.
  std::uint64_t n_dofs() const;
  std::uint64_t n_active_cells() const;
  unsigned int n_ranks() const;

  // Pressure step then the shear load steps with cutting (docs/continuum.md,
  // section 5).
  RunSummary run(const RunOptions& options);
  // Quiet run: run({write_output, {}, parameter_text}).
  RunSummary run(bool write_output, const std::string& parameter_text = "");

  // One load step from the last converged state to the top displacement
  // `top_displacement`; on success the state is committed. Returns false
  // (state unchanged) when KINSOL does not reach the tolerance.
  bool solve_load_step(double top_displacement, unsigned int& newton_iterations);

  // Verification hook: relative difference between J v and the central
  // difference of the residual along a random v, at the last converged
  // state with the top plate moved to `top_displacement`.
  double jacobian_check(double top_displacement, double step);

  // Of the last converged state; the increments (velocity_x ...
  // plastic_strain_increment) need two states and are empty here: they are
  // filled in profile_history().
  Profiles profiles() const;
  ErrorNorms errors(const ClosedFormShearLayer& exact) const;
  LoadStepRecord last_record() const;
  const std::vector<LoadStepRecord>& history() const;
  const std::vector<Profiles>& profile_history() const;
  // Wall time per phase since construction: "setup" (mesh, DoFs, sparsity),
  // "assembly: residual", "assembly: Jacobian", "linear solve", "state update"
  // (taking over the quadrature-point states of a converged step), "profiles", "output: VTU",
  // "output: HDF5". Only phases that ran are listed.
  std::vector<PhaseTime> phase_times() const;

  struct Implementation;

 private:
  std::unique_ptr<Implementation> impl;
};
}  // namespace gouge::continuum
