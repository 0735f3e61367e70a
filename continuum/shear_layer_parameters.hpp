// Parameters of the Cosserat shear-layer scene (deal.II ParameterHandler:
// every entry has a default, a Patterns:: range and a doc string, each named
// once in add_parameters(); physical ranges that a Pattern cannot express are
// checked in validate()). The complete file with its documentation is
// docs/parameters-fe.prm (kept current by a test).
#pragma once

#include "continuum/constitutive_law.hpp"
#include "continuum/cosserat_elasticity.hpp"
#include "continuum/cosserat_plasticity.hpp"
#include "continuum/void_ratio_profile.hpp"

#include <deal.II/base/parameter_handler.h>

#include <cstdint>
#include <string>
#include <vector>

namespace gouge::continuum {
// Smallest accepted plastic strength (sin(phi) p0 + c0) / G (validate()).
inline constexpr double min_strength_ratio = 1e-8;
// What the run can compute (validate(), docs/continuum.md section 9): every
// dimensional entry within [1/max_parameter_scale, max_parameter_scale] (or 0
// where 0 is allowed), and the strains the entries form (p0/G, c0/G,
// |delta|/H) at most max_strain_scale, so that every product and square the run
// forms stays a finite double.
inline constexpr double max_parameter_scale = 1e50;
inline constexpr double max_strain_scale = 1e6;

struct ShearLayerParameters {
  // Geometry and mesh
  double length = 80.0, height = 80.0;
  unsigned int cells_x = 16, cells_y = 16, refinements = 0;
  // Solve an x-uniform scene on 2 cells along x (solved_cells_x()).
  bool reduce_uniform_x = true;
  unsigned int displacement_degree = 2, rotation_degree = 2;

  // Material. The member initialisers are the defaults of the parameter file
  // (add_parameter declares each entry with its variable's value).
  CosseratElasticity elasticity{1.0, 0.25, 0.5, 1.0};
  bool plasticity_enabled = false;
  DruckerPragerCosserat plasticity{};
  // The critical-state law's e0 across the layer (y/H, e); empty: 'Initial void ratio'.
  VoidRatioProfile initial_void_ratio_profile;

  // Imperfection: strength factor 1 - amplitude * exp(-((y - y0)/w)^2)
  double imperfection_amplitude = 0.0, imperfection_position = 0.5, imperfection_width = 0.05;

  // Boundary conditions and loading
  double normal_pressure = 0.001;
  bool rotation_fixed = true;
  double final_top_displacement = 0.01;
  double top_velocity = 1e-6;  // converts load steps to (pseudo) time
  unsigned int load_steps = 10;
  unsigned int max_cuts = 6;

  // Nonlinear and linear solvers
  unsigned int max_newton_iterations = 30;
  unsigned int max_line_search_steps = 60;
  double relative_tolerance = 1e-9, absolute_tolerance = 1e-14;
  unsigned int maximum_setup_calls = 1;
  std::string linear_solver = "automatic";  // direct | iterative | automatic
  unsigned int direct_solver_max_dofs = 200000;
  double linear_tolerance = 1e-12;

  // Output
  std::string output_directory = "output-fe";
  std::string source_run_id;      // the DEM run a calibrated scene came from (io/run_identity.hpp); empty: none
  unsigned int vtu_interval = 1;  // 0: no VTU
  bool write_hdf5 = true;

  // Declares every entry on `prm` bound to this object's members (deal.II
  // step-86, ParameterHandler::add_parameter): prm.parse_input() and
  // prm.set() then write the members directly. This object must outlive
  // prm's use.
  void add_parameters(dealii::ParameterHandler& prm);

  // Two-step use, for callers that declare before they hold the object
  // (printing the file, parsing and overriding entries): declare() declares
  // the same entries, parse() takes the values of a handler declared by
  // declare().
  static void declare(dealii::ParameterHandler& prm);
  void parse(const dealii::ParameterHandler& prm);

  // Throws gouge::io::InputError (kind "parameter", the entry as
  // 'Section/Entry', its value and the allowed range) for unphysical input, for
  // values the run cannot compute (each entry's range, then the ranges that
  // depend on other entries: the message names the entry it combines with) and
  // for a run whose estimated memory exceeds the machine's.
  void validate() const;
  // Estimated bytes of the run (mesh, matrices and solver, records) and of its
  // load-step records alone.
  double memory_estimate() const;
  double record_bytes() const;
  // Non-fatal diagnostics (e.g. a mesh too coarse to resolve the internal length).
  std::vector<std::string> warnings() const;

  double cell_height() const;
  // True when nothing in the scene depends on x: x is periodic, the plates
  // and the loading are uniform along them and the imperfection is a
  // function of y alone, so the solution does not depend on x either. A
  // feature that varies along x must make this return false.
  bool uniform_along_x() const;
  // Coarse cells along x of the mesh actually solved: 2 (the fewest that
  // periodic faces allow) for an x-uniform scene with 'Reduce uniform x',
  // else 'Cells x'. Measured: the same results to the Newton tolerance
  // (docs/accuracy-fe-cg.md, "What a scene pays for").
  unsigned int solved_cells_x() const;
  // DoFs of the mesh with `coarse_cells_x` coarse cells along x (periodic
  // slaves counted, as DoFHandler::n_dofs() does).
  std::uint64_t n_dofs(unsigned int coarse_cells_x) const;
  // What the model leaves out for this scene and why (printed at start), one
  // line each; empty when the full problem is solved.
  std::vector<std::string> reductions() const;
  double imperfection_strength(double y) const;
  // e before shear at height y of the unloaded layer: the profile's, else 'Initial void ratio'.
  double initial_void_ratio(double y) const;
  // The material of the layer: elastic, or elastoplastic when 'Plasticity/Enabled'.
  ConstitutiveLaw material() const;
};
}  // namespace gouge::continuum
