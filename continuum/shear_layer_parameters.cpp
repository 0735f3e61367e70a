#include "continuum/shear_layer_parameters.hpp"

#include "io/input_error.hpp"

#include <cerrno>
#include <cmath>
#include <cstdlib>
#include <memory>
#include <sstream>

namespace gouge::continuum {
using dealii::ParameterHandler;
namespace Patterns = dealii::Patterns;

namespace {
// CPU time (user + sys) of examples/shear_layer_fe.prm with 'Output/VTU
// interval = 0' (docs/accuracy-fe-cg.md, "What a scene pays for").
constexpr const char* x_reduction_measured_saving = "5 s of CPU instead of 335 s";

// An angle entered in degrees and used as its sine (mu0 = sin phi,
// beta = sin psi: docs/continuum.md, Eqs. (P3)-(P4)). The default is given as
// text because asin of the stored sine does not give back "30".
void add_angle(ParameterHandler& prm, const std::string& entry, const std::string& default_degrees, double& sine,
               const std::string& documentation) {
  prm.declare_entry(entry, default_degrees, Patterns::Double(0, 89), documentation);
  prm.add_action(entry, [&sine, entry](const std::string& degrees) {
    // The pattern has passed the text; what is left is a value a double cannot hold
    // (1e-320, subnormal), refused as the DEM's entries are (io/parameter_binding.cpp).
    errno = 0;
    const double value = std::strtod(degrees.c_str(), nullptr);
    if (errno == ERANGE || !std::isfinite(value))
      throw io::InputError("parameter", "Plasticity/" + entry, degrees,
                           "a double cannot hold it (beyond 1.8e308, or below 2.2e-308 and not 0); allowed range "
                           "[0, 89] degrees");
    sine = std::sin(M_PI / 180.0 * value);
  });
}

std::string text(const double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

// The laws name their parameters by entry; the file puts them in a section.
template <class Law>
void validate_in_section(const Law& law, const std::string& section) {
  try {
    validate(law);
  } catch (const io::InputError& e) {
    throw io::InputError(e.kind(), section + "/" + e.name(), e.value(), e.allowed());
  }
}
}  // namespace

// Defaults come from the member initialisers (ParameterHandler::add_parameter
// prints them with the stream's default precision of 6 digits: a default that
// needs more would be rounded, so keep them short).
void ShearLayerParameters::add_parameters(ParameterHandler& prm) {
  prm.enter_subsection("Geometry");
  prm.add_parameter("Length", length, "Layer length L along x (periodic), in units of the mean disk radius R0.",
                    Patterns::Double(0));
  prm.add_parameter("Height", height, "Layer height H between the plates.", Patterns::Double(0));
  prm.add_parameter("Cells x", cells_x,
                    "Coarse cells along x (at least 2: periodic faces of one cell are not supported).",
                    Patterns::Integer(1, 100000));
  prm.add_parameter("Cells y", cells_y, "Coarse cells along y.", Patterns::Integer(1, 100000));
  prm.add_parameter(
      "Reduce uniform x", reduce_uniform_x,
      "true: a scene uniform along x (every scene of this model: periodic x, imperfection of y "
      "alone) is solved on 2 cells along x instead of 'Cells x', with the same profiles, forces and "
      "band width to the Newton tolerance (docs/continuum.md, section 5); false: the full 'Cells x' mesh.",
      Patterns::Bool());
  prm.add_parameter("Global refinements", refinements, "Uniform refinements of the coarse mesh.",
                    Patterns::Integer(0, 12));
  prm.leave_subsection();

  prm.enter_subsection("Finite element");
  prm.add_parameter("Displacement degree", displacement_degree, "Polynomial degree of the FE_Q for u_x and u_y.",
                    Patterns::Integer(1, 5));
  prm.add_parameter("Rotation degree", rotation_degree, "Polynomial degree of the FE_Q for the micro-rotation omega.",
                    Patterns::Integer(1, 5));
  prm.leave_subsection();

  prm.enter_subsection("Material");
  prm.add_parameter("Shear modulus", elasticity.shear_modulus, "G > 0.", Patterns::Double());
  prm.add_parameter("Poisson ratio", elasticity.poisson_ratio, "nu in (-1, 0.5).", Patterns::Double());
  prm.add_parameter("Coupling modulus", elasticity.coupling_modulus,
                    "Cosserat coupling modulus G_c >= 0: sigma_skew = 2 G_c (eps_skew).", Patterns::Double());
  prm.add_parameter("Internal length", elasticity.internal_length,
                    "l > 0; bending modulus B = 2 G l^2 (de Borst 1991).", Patterns::Double());
  prm.leave_subsection();

  prm.enter_subsection("Plasticity");
  prm.add_parameter("Enabled", plasticity_enabled,
                    "Cosserat Drucker-Prager plasticity on (true) or linear elasticity (false).", Patterns::Bool());
  add_angle(prm, "Friction angle", "30", plasticity.friction_coefficient,
            "Peak friction angle phi in degrees; mu0 = sin(phi).");
  add_angle(prm, "Residual friction angle", "0", plasticity.residual_friction_coefficient,
            "Floor of the friction angle under softening, degrees.");
  prm.add_parameter("Friction hardening modulus", plasticity.friction_hardening,
                    "h_mu = d sin(phi) / d gamma_p; negative: softening.", Patterns::Double());
  add_angle(prm, "Dilatancy angle", "0", plasticity.dilatancy_coefficient,
            "psi in degrees (<= phi); beta = sin(psi); non-associated when psi < phi.");
  prm.add_parameter("Cohesion", plasticity.cohesion, "c0 >= 0 (stress units).", Patterns::Double());
  prm.add_parameter("Residual cohesion", plasticity.residual_cohesion, "Floor of the cohesion under softening.",
                    Patterns::Double());
  prm.add_parameter("Cohesion hardening modulus", plasticity.cohesion_hardening,
                    "h_c = dc/d gamma_p; negative: softening.", Patterns::Double());
  prm.add_parameter(
      "Invariant weight a1", plasticity.a1,
      "Weight of s_ij s_ij in tau^2 (default 3/8, attributed to Muehlhaus & Vardoulakis 1987; see docs/continuum.md). "
      "a1 - a2 >= 0 weighs the skew-symmetric stress; with a1 > a2 keep G_c >= G (docs: slip-mode stiffness).",
      Patterns::Double());
  prm.add_parameter("Invariant weight a2", plasticity.a2,
                    "Weight of s_ij s_ji in tau^2 (default 1/8); a1 + a2 = 1/2 recovers J2 for symmetric stress; a1 = "
                    "a2 keeps the skew-symmetric stress elastic.",
                    Patterns::Double());
  prm.add_parameter("Invariant weight a3", plasticity.a3,
                    "Weight of m_i m_i / l^2 in tau^2 (default 1/4; 0: couple stresses stay elastic).",
                    Patterns::Double());
  prm.leave_subsection();

  prm.enter_subsection("Imperfection");
  prm.add_parameter("Amplitude", imperfection_amplitude,
                    "Relative strength reduction a: strength factor 1 - a exp(-((y-y0)/w)^2), uniform in x.",
                    Patterns::Double(0, 0.99));
  prm.add_parameter("Position", imperfection_position, "y0 / H.", Patterns::Double(0, 1));
  prm.add_parameter("Width", imperfection_width, "w / H.", Patterns::Double(0));
  prm.leave_subsection();

  prm.enter_subsection("Loading");
  prm.add_parameter("Normal pressure", normal_pressure, "p0 on the top plate (compressive).", Patterns::Double(0));
  {
    const std::string entry = "Rotation at plates";
    prm.declare_entry(entry, rotation_fixed ? "fixed" : "free", Patterns::Selection("fixed|free"),
                      "fixed: omega = 0 on both plates (the plate disks do not rotate); free: zero couple traction.");
    prm.add_action(entry, [this](const std::string& value) { rotation_fixed = value == "fixed"; });
  }
  prm.add_parameter("Final top displacement", final_top_displacement,
                    "Horizontal displacement of the top plate at the end of the run.", Patterns::Double());
  prm.add_parameter("Top velocity", top_velocity,
                    "v0 of the top plate; converts displacement increments to time (rates in fe.h5).",
                    Patterns::Double(0));
  prm.add_parameter("Load steps", load_steps, "Number of equal shear steps after the pressure step.",
                    Patterns::Integer(1, 1000000));
  prm.add_parameter("Maximum step cuts", max_cuts, "Halvings of a load step allowed after KINSOL fails.",
                    Patterns::Integer(0, 30));
  prm.leave_subsection();

  prm.enter_subsection("Nonlinear solver");
  prm.add_parameter("Maximum iterations", max_newton_iterations, "KINSOL Newton iterations per load step.",
                    Patterns::Integer(1, 10000));
  prm.add_parameter("Maximum line search steps", max_line_search_steps,
                    "Residual evaluations allowed per Newton iteration after the first (KINSOL's backtracking "
                    "has no cap of its own). Each backtrack shortens the step by 0.1 to 0.5: 60 reach 2^-60 "
                    "(below the round-off of u); more fail the load step, which is then cut.",
                    Patterns::Integer(1, 1000));
  prm.add_parameter("Relative tolerance", relative_tolerance, "||F||_inf <= rel * max(||F(guess)||_inf, ||F_p0||_inf).",
                    Patterns::Double(0));
  prm.add_parameter("Absolute tolerance", absolute_tolerance, "Lower bound of the residual tolerance.",
                    Patterns::Double(0));
  prm.add_parameter("Maximum setup calls", maximum_setup_calls, "KINSOL Jacobian reuse; 1 is true Newton.",
                    Patterns::Integer(1, 100));
  prm.leave_subsection();

  prm.enter_subsection("Linear solver");
  prm.add_parameter(
      "Type", linear_solver,
      "direct: MUMPS; iterative: GMRES + BoomerAMG; automatic: direct below 'Direct solver maximum DoFs'.",
      Patterns::Selection("direct|iterative|automatic"));
  prm.add_parameter("Direct solver maximum DoFs", direct_solver_max_dofs, "Threshold of the automatic choice.",
                    Patterns::Integer(0));
  prm.add_parameter("Tolerance", linear_tolerance, "Relative tolerance of the iterative solver.",
                    Patterns::Double(0, 1));
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.add_parameter("Directory", output_directory, "Output directory (overridden by --output).", Patterns::Anything());
  prm.add_parameter("VTU interval", vtu_interval, "Write VTU every n converged load steps (0: never).",
                    Patterns::Integer(0));
  prm.add_parameter("HDF5", write_hdf5, "Write fe.h5 (profiles and plate force per load step).", Patterns::Bool());
  prm.add_parameter("Source run id", source_run_id,
                    "The id of the DEM run this scene was calibrated from (set by gouge calibrate; copied into "
                    "fe.h5 as run_id, so that gouge compare refuses fields of another run). Empty: a scene of "
                    "no run.",
                    Patterns::Anything());
  prm.leave_subsection();
}

void ShearLayerParameters::declare(ParameterHandler& prm) {
  // add_parameters() binds the entries to an object; here that object only
  // receives what prm parses (parse() reads prm itself) and has to live as
  // long as prm's actions: the last action owns it.
  auto target = std::make_shared<ShearLayerParameters>();
  target->add_parameters(prm);
  prm.enter_subsection("Output");
  prm.add_action("HDF5", [target](const std::string&) {});
  prm.leave_subsection();
}

void ShearLayerParameters::parse(const ParameterHandler& prm) {
  // The values as prm holds them (text, already checked against the
  // patterns), read through this object's own bindings.
  ParameterHandler bound;
  add_parameters(bound);
  std::ostringstream values;
  prm.print_parameters(values, ParameterHandler::ShortPRM);
  bound.parse_input_from_string(values.str());
}

void ShearLayerParameters::validate() const {
  validate_in_section(elasticity, "Material");
  if (plasticity_enabled) {
    validate_in_section(plasticity, "Plasticity");
    if (!(elasticity.coupling_modulus > 0.0))
      throw io::InputError("parameter", "Material/Coupling modulus", text(elasticity.coupling_modulus),
                           "allowed range (0, inf) when plasticity is enabled");
  }
  if (plasticity_enabled) {
    // The strength mu0 p0 + c0 must stand above the Newton tolerance of the
    // elastic trial force (relative 1e-9): measured on the shear layer (G =
    // 100, phi = 30 deg), strength/G = 5e-9 converged, 5e-11 exhausted the
    // step cuts; at p0 = 0 without cohesion nothing carries shear and the
    // displacement is undetermined.
    const double strength = plasticity.friction_coefficient * normal_pressure + plasticity.cohesion;
    if (!(strength >= min_strength_ratio * elasticity.shear_modulus)) {
      std::ostringstream os;
      os << "outside the allowed range ";
      if (plasticity.friction_coefficient > 0.0)
        os << "[" << min_strength_ratio * elasticity.shear_modulus / plasticity.friction_coefficient << ", inf)";
      else
        os << "none (friction angle 0)";
      os << " for a plastic layer: the strength sin(phi) p0 + c0 = " << strength << " must be at least "
         << min_strength_ratio << " G (raise p0 or 'Plasticity/Cohesion')";
      throw io::InputError("parameter", "Loading/Normal pressure", text(normal_pressure), os.str());
    }
  }
  if (!rotation_fixed && !(elasticity.coupling_modulus > 0.0))
    throw io::InputError("parameter", "Material/Coupling modulus", text(elasticity.coupling_modulus),
                         "allowed range (0, inf) with 'Loading/Rotation at plates' = free, which otherwise leaves "
                         "omega undetermined");
  if (cells_x < 2)
    throw io::InputError("parameter", "Geometry/Cells x", std::to_string(cells_x),
                         "allowed range [2, 100000] (periodic faces of one cell are not supported)");
  if (!(length > 0.0)) throw io::InputError("parameter", "Geometry/Length", text(length), "allowed range (0, inf)");
  if (!(height > 0.0)) throw io::InputError("parameter", "Geometry/Height", text(height), "allowed range (0, inf)");
}

ConstitutiveLaw ShearLayerParameters::material() const {
  return plasticity_enabled ? ConstitutiveLaw(elasticity, plasticity) : ConstitutiveLaw(elasticity);
}

double ShearLayerParameters::cell_height() const { return height / (cells_y * std::pow(2.0, refinements)); }

std::vector<std::string> ShearLayerParameters::warnings() const {
  std::vector<std::string> w;
  // The Cosserat length must be resolved by the mesh: a Q_p cell resolves
  // about p points per cell, we ask for a nodal spacing h/p <= l/2 (and the
  // same for the elastic boundary-layer length 1/k of Eq. (S5)).
  const double spacing = cell_height() / std::min(displacement_degree, rotation_degree);
  const double lc = std::min(elasticity.internal_length, elasticity.boundary_layer_length());
  // Below the element size the length cannot set a band width at all: the
  // band is one element wide whatever l, and changes with the mesh. Only a
  // plastic layer forms a band.
  if (plasticity_enabled && elasticity.internal_length < cell_height()) {
    std::ostringstream os;
    os << "internal length l = " << elasticity.internal_length << " is below the element size h = " << cell_height()
       << ": a shear band will be mesh dependent (its width set by h, not by l)";
    w.push_back(os.str());
  }
  if (spacing > 0.5 * lc) {
    std::ostringstream os;
    os << "mesh too coarse to resolve the internal length: nodal spacing h/p = " << spacing << " > l_c/2 = " << 0.5 * lc
       << " (l_c = min(l, 1/k) = " << lc << "); use at least "
       << static_cast<unsigned int>(std::ceil(2.0 * height / lc / std::min(displacement_degree, rotation_degree)))
       << " cells across the layer";
    w.push_back(os.str());
  }
  // Skew-symmetric stress in the invariant with softening: the band stays
  // regularised only while the layer-parallel slip stiffness C_yxyx of the
  // tangent is positive (docs/continuum.md, Eq. (P10)); its margin grows with
  // 2 G G_c / (G + G_c). Measured in the band test: G_c = G/2 collapses onto
  // the mesh, G_c = G does not.
  const bool softening = plasticity.friction_hardening < 0.0 || plasticity.cohesion_hardening < 0.0;
  if (plasticity_enabled && softening && plasticity.a1 > plasticity.a2 &&
      elasticity.coupling_modulus < elasticity.shear_modulus) {
    std::ostringstream os;
    os << "skew-symmetric stress in the yield invariant (a1 - a2 = " << plasticity.a1 - plasticity.a2
       << " > 0) with softening and coupling modulus G_c = " << elasticity.coupling_modulus
       << " < G = " << elasticity.shear_modulus
       << ": the shear band may collapse onto the mesh (slip-mode stiffness, docs/continuum.md); use G_c >= G";
    w.push_back(os.str());
  }
  return w;
}

bool ShearLayerParameters::uniform_along_x() const {
  // Everything this model accepts: periodic x, flat plates under a uniform
  // p0 and displacement, a homogeneous material, an imperfection of y alone
  // (imperfection_strength). An x-dependent feature adds its test here.
  return true;
}

unsigned int ShearLayerParameters::solved_cells_x() const {
  constexpr unsigned int fewest_periodic_cells = 2;
  return reduce_uniform_x && uniform_along_x() && cells_x > fewest_periodic_cells ? fewest_periodic_cells : cells_x;
}

std::uint64_t ShearLayerParameters::n_dofs(const unsigned int coarse_cells_x) const {
  const std::uint64_t refined = std::uint64_t{1} << refinements;
  auto nodes = [&](unsigned int cells, unsigned int degree) { return cells * refined * degree + 1; };
  return 2 * nodes(coarse_cells_x, displacement_degree) * nodes(cells_y, displacement_degree) +
         nodes(coarse_cells_x, rotation_degree) * nodes(cells_y, rotation_degree);
}

std::vector<std::string> ShearLayerParameters::reductions() const {
  std::vector<std::string> r;
  if (solved_cells_x() != cells_x) {
    std::ostringstream os;
    os << "the scene is uniform along x (periodic, imperfection a function of y alone): solving on " << solved_cells_x()
       << " instead of " << cells_x << " cells along x (" << n_dofs(solved_cells_x()) << " instead of "
       << n_dofs(cells_x) << " DoFs), same results to the Newton tolerance; measured on examples/shear_layer_fe.prm: "
       << x_reduction_measured_saving << "; 'Geometry/Reduce uniform x = false' solves the full mesh";
    r.push_back(os.str());
  }
  return r;
}

double ShearLayerParameters::imperfection_strength(const double y) const {
  if (imperfection_amplitude == 0.0) return 1.0;
  const double z = (y / height - imperfection_position) / imperfection_width;
  return 1.0 - imperfection_amplitude * std::exp(-z * z);
}
}  // namespace gouge::continuum
