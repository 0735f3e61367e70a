#include "continuum/shear_layer_parameters.hpp"
#include "continuum/void_ratio_profile.hpp"
#include "io/machine_memory.hpp"

#include "continuum/profile_fields.hpp"
#include "io/input_error.hpp"

#include <algorithm>
#include <cerrno>
#include <charconv>
#include <limits>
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

// A number as the messages and the printed file show it: 6 significant digits,
// the exponent without '+' or leading zeros ("1e50", "2e-6").
std::string text(const double value) {
  std::ostringstream os;
  os << value;
  std::string s = os.str();
  if (auto e = s.find('e'); e != std::string::npos) {
    ++e;
    if (s[e] == '+') s.erase(e, 1);
    if (s[e] == '-') ++e;
    while (e + 1 < s.size() && s[e] == '0') s.erase(e, 1);
  }
  return s;
}

// The default of an entry: the shortest text that reads back as the same double.
std::string default_text(const double value) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, value).ptr;
  return std::string(buffer, end);
}

// The closed range of a real entry: its Patterns::Double(lo, hi), printed at the
// end of its documentation ("Allowed: [1e-50, 1e50]."). `note` adds what
// validate() checks beyond it (an open end, a combination with other entries).
struct RealRange {
  double lo, hi;
  std::string note = "";
  bool open_below = false;  // lo itself refused (by the law's validate())
  bool contains(const double v) const { return (open_below ? v > lo : v >= lo) && v <= hi; }  // false for NaN
  std::string text() const {
    return (open_below ? "(" : "[") + continuum::text(lo) + ", " + continuum::text(hi) + "]" + note;
  }
};
constexpr double min_scale = 1.0 / max_parameter_scale;
const RealRange positive{min_scale, max_parameter_scale};
const RealRange non_negative{0.0, max_parameter_scale};
const RealRange any_sign{-max_parameter_scale, max_parameter_scale};
RealRange with(RealRange r, const std::string& note) {
  r.note = " " + note;
  return r;
}

std::string allowed(const std::string& documentation, const std::string& range) {
  return documentation + " Allowed: " + range + ".";
}

// The text of a real entry as a double. The pattern has passed the text; what is
// left is a value a double cannot hold (1e-320, subnormal: deal.II's own
// conversion throws "stod" or rounds it), refused by name as the DEM's entries are
// (io/parameter_binding.cpp).
double parse_real(const std::string& name, const std::string& value, const std::string& range) {
  errno = 0;
  const double v = std::strtod(value.c_str(), nullptr);
  if (errno == ERANGE || !std::isfinite(v))
    throw io::InputError(
        "parameter", name, value,
        "a double cannot hold it (beyond 1.8e308, or below 2.2e-308 and not 0); allowed range " + range);
  return v;
}

// Declares the real entry `entry` of `section` (entered on prm) bound to `value`.
void add_real(ParameterHandler& prm, const std::string& section, const std::string& entry, double& value,
              const RealRange& range, const std::string& documentation) {
  prm.declare_entry(entry, default_text(value), Patterns::Double(range.lo, range.hi),
                    allowed(documentation, range.text()));
  prm.add_action(entry, [&value, name = section + "/" + entry, r = range.text()](const std::string& v) {
    value = parse_real(name, v, r);
  });
}

// An integer entry bound to `value`, its range in its documentation.
void add_integer(ParameterHandler& prm, const std::string& entry, unsigned int& value, const int lo, const int hi,
                 const std::string& documentation) {
  prm.add_parameter(entry, value, allowed(documentation, "[" + std::to_string(lo) + ", " + std::to_string(hi) + "]"),
                    Patterns::Integer(lo, hi));
}
constexpr int max_int = std::numeric_limits<int>::max();

// An angle entered in degrees and used as its sine (mu0 = sin phi,
// beta = sin psi: docs/continuum.md, Eqs. (P3)-(P4)). The default is given as
// text because asin of the stored sine does not give back "30".
void add_angle(ParameterHandler& prm, const std::string& entry, const std::string& default_degrees, double& sine,
               const std::string& documentation, const std::string& note = "") {
  const std::string range = "[0, 89] degrees" + note;
  prm.declare_entry(entry, default_degrees, Patterns::Double(0, 89), allowed(documentation, range));
  prm.add_action(entry, [&sine, entry, range](const std::string& degrees) {
    sine = std::sin(M_PI / 180.0 * parse_real("Plasticity/" + entry, degrees, range));
  });
}

// Every real entry of the file with its range, each named once: declared by
// add_parameters() and checked by validate() (for values set in code, which no
// pattern has seen). The combinations that a single range cannot express are
// checked after these in validate(); each entry's note says which.
template <class Parameters, class Visit>
void visit_real_entries(Parameters& p, Visit&& visit) {
  visit("Geometry", "Length", p.length, positive,
        "Layer length L along x (periodic), in units of the mean disk radius R0.");
  visit("Geometry", "Height", p.height, with(positive, "(and |Final top displacement| / H <= 1e6)"),
        "Layer height H between the plates.");
  visit("Material", "Shear modulus", p.elasticity.shear_modulus,
        with(positive, "(and p0 / G <= 1e6; plastic: (sin(phi) p0 + c0) / G >= 1e-8, c0 / G <= 1e6)"),
        "G (stress units).");
  visit("Material", "Poisson ratio", p.elasticity.poisson_ratio, RealRange{-1.0, max_poisson_ratio, "", true},
        "nu (K/G <= 5000: nearer 0.5 the volumetric stiffness swamps the round-off of the residual).");
  visit("Material", "Coupling modulus", p.elasticity.coupling_modulus,
        with(non_negative, "(and > 0 when plasticity is enabled or the plates' rotation is free)"),
        "Cosserat coupling modulus G_c: sigma_skew = 2 G_c (eps_skew).");
  visit("Material", "Internal length", p.elasticity.internal_length, positive,
        "l; bending modulus B = 2 G l^2 (de Borst 1991).");
  visit("Plasticity", "Friction hardening modulus", p.plasticity.friction_hardening, any_sign,
        "h_mu = d sin(phi) / d gamma_p; negative: softening.");
  visit("Plasticity", "Cohesion", p.plasticity.cohesion, with(non_negative, "(and c0 / G <= 1e6)"),
        "c0 (stress units).");
  visit("Plasticity", "Residual cohesion", p.plasticity.residual_cohesion, with(non_negative, "(and <= 'Cohesion')"),
        "Floor of the cohesion under softening.");
  visit("Plasticity", "Cohesion hardening modulus", p.plasticity.cohesion_hardening, any_sign,
        "h_c = dc/d gamma_p; negative: softening.");
  visit("Plasticity", "Invariant weight a1", p.plasticity.a1, with(non_negative, "(and a1 >= |a2|, a1 + a2 > 0)"),
        "Weight of s_ij s_ij in tau^2 (default 3/8, attributed to Muehlhaus & Vardoulakis 1987; see "
        "docs/continuum.md). a1 - a2 >= 0 weighs the skew-symmetric stress; with a1 > a2 keep G_c >= G (docs: "
        "slip-mode stiffness).");
  visit("Plasticity", "Invariant weight a2", p.plasticity.a2, with(any_sign, "(and |a2| <= a1, a1 + a2 > 0)"),
        "Weight of s_ij s_ji in tau^2 (default 1/8); a1 + a2 = 1/2 recovers J2 for symmetric stress; a1 = a2 "
        "keeps the skew-symmetric stress elastic.");
  visit("Plasticity", "Invariant weight a3", p.plasticity.a3, non_negative,
        "Weight of m_i m_i / l^2 in tau^2 (default 1/4; 0: couple stresses stay elastic).");
  visit("Plasticity", "Critical void ratio", p.plasticity.critical_state.critical_void_ratio,
        RealRange{0.0, 10.0, "", true},
        "e_c of the critical-state dilatancy: the void ratio the layer reaches in steady shear (the DEM's "
        "critical state; e = 1 / solid fraction - 1). Read with 'Dilatancy law = critical state'.");
  visit("Plasticity", "Initial void ratio", p.plasticity.critical_state.initial_void_ratio,
        RealRange{0.0, 10.0, "", true},
        "e0 of every point before shear (the DEM's relaxed packing). Read with 'Dilatancy law = critical state'.");
  visit("Plasticity", "State dilatancy", p.plasticity.critical_state.dilatancy_rate,
        RealRange{0.0, 1e6, " (and k_d |e0 - e_c| <= 1)"},
        "k_d: sin(psi) = -k_d (e - e_c), so a loose layer compacts and a dense one dilates toward e_c "
        "(docs/continuum.md, section 4b). Read with 'Dilatancy law = critical state'.");
  visit("Plasticity", "State strength", p.plasticity.critical_state.strength_rate,
        RealRange{0.0, 1e6, " (and 0 < sin(phi) (1 - k_mu (e0 - e_c)) < 1)"},
        "k_mu: mu = mu(gp) (1 - k_mu (e - e_c)), the dense packing's peak. Read with 'Dilatancy law = critical "
        "state'.");
  visit("Imperfection", "Amplitude", p.imperfection_amplitude, RealRange{0.0, 0.99},
        "Relative strength reduction a: strength factor 1 - a exp(-((y-y0)/w)^2), uniform in x.");
  visit("Imperfection", "Position", p.imperfection_position, RealRange{0.0, 1.0}, "y0 / H.");
  visit("Imperfection", "Width", p.imperfection_width, positive, "w / H.");
  visit("Loading", "Normal pressure", p.normal_pressure,
        with(non_negative, "(and p0 / G <= 1e6; plastic: sin(phi) p0 + c0 >= 1e-8 G)"),
        "p0 on the top plate (compressive).");
  visit("Loading", "Final top displacement", p.final_top_displacement,
        with(any_sign, "(0 or |value| >= 1e-50, and |value| / H <= 1e6)"),
        "Horizontal displacement of the top plate at the end of the run.");
  visit("Loading", "Top velocity", p.top_velocity, positive,
        "v0 of the top plate; converts displacement increments to time (rates in fe.h5).");
  visit("Nonlinear solver", "Relative tolerance", p.relative_tolerance, RealRange{0.0, 1.0},
        "||F||_inf <= rel * max(||F(guess)||_inf, ||F_p0||_inf).");
  visit("Nonlinear solver", "Absolute tolerance", p.absolute_tolerance, non_negative,
        "Lower bound of the residual tolerance.");
  visit("Linear solver", "Tolerance", p.linear_tolerance, RealRange{0.0, 1.0},
        "Relative tolerance of the iterative solver.");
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

// Defaults come from the member initialisers (printed as the shortest text that
// reads back as the same double).
void ShearLayerParameters::add_parameters(ParameterHandler& prm) {
  // The real entries are declared from one table (visit_real_entries), section by section.
  auto reals = [&](const std::string& section) {
    visit_real_entries(*this, [&](const std::string& s, const std::string& entry, double& value, const RealRange& range,
                                  const std::string& documentation) {
      if (s == section) add_real(prm, section, entry, value, range, documentation);
    });
  };
  prm.enter_subsection("Geometry");
  reals("Geometry");
  add_integer(prm, "Cells x", cells_x, 2, 100000,
              "Coarse cells along x (at least 2: periodic faces of one cell are not supported).");
  add_integer(prm, "Cells y", cells_y, 1, 100000, "Coarse cells along y.");
  prm.add_parameter(
      "Reduce uniform x", reduce_uniform_x,
      "true: a scene uniform along x (every scene of this model: periodic x, imperfection of y "
      "alone) is solved on 2 cells along x instead of 'Cells x', with the same profiles, forces and "
      "band width to the Newton tolerance (docs/continuum.md, section 5); false: the full 'Cells x' mesh. "
      "Allowed: true or false.",
      Patterns::Bool());
  add_integer(prm, "Global refinements", refinements, 0, 12,
              "Uniform refinements of the coarse mesh (with the cells and degrees: the run's estimated memory "
              "must fit the machine's, validate()).");
  prm.leave_subsection();

  prm.enter_subsection("Finite element");
  add_integer(prm, "Displacement degree", displacement_degree, 1, 5, "Polynomial degree of the FE_Q for u_x and u_y.");
  add_integer(prm, "Rotation degree", rotation_degree, 1, 5,
              "Polynomial degree of the FE_Q for the micro-rotation omega.");
  prm.leave_subsection();

  prm.enter_subsection("Material");
  reals("Material");
  prm.leave_subsection();

  prm.enter_subsection("Plasticity");
  prm.add_parameter(
      "Enabled", plasticity_enabled,
      allowed("Cosserat Drucker-Prager plasticity on (true) or linear elasticity (false).", "true or false"),
      Patterns::Bool());
  add_angle(prm, "Friction angle", "30", plasticity.friction_coefficient,
            "Peak friction angle phi in degrees; mu0 = sin(phi).");
  add_angle(prm, "Residual friction angle", "0", plasticity.residual_friction_coefficient,
            "Floor of the friction angle under softening, degrees.", " (and <= 'Friction angle')");
  add_angle(prm, "Dilatancy angle", "0", plasticity.dilatancy_coefficient,
            "psi in degrees; beta = sin(psi); non-associated when psi < phi. The constant dilatancy law's; 0 with "
            "the critical-state law.",
            " (and <= 'Friction angle')");
  {
    const std::string entry = "Dilatancy law";
    prm.declare_entry(entry, plasticity.critical_state.enabled ? "critical state" : "constant",
                      Patterns::Selection("constant|critical state"),
                      "constant: beta = sin('Dilatancy angle') throughout; critical state: beta = -k_d (e - e_c) "
                      "with the void ratio e a state of each point ('Critical void ratio', 'Initial void ratio', "
                      "'State dilatancy', 'State strength'; docs/continuum.md, section 4b). Allowed: constant or "
                      "critical state.");
    prm.add_action(entry,
                   [this](const std::string& value) { plasticity.critical_state.enabled = value != "constant"; });
  }
  {
    const std::string entry = "Initial void ratio profile";
    prm.declare_entry(entry, format_void_ratio_profile(initial_void_ratio_profile), Patterns::Anything(),
                      "e0 across the layer, as points y/H:e separated by commas (H the unloaded height; piecewise "
                      "linear between them, held beyond the ends): the DEM's relaxed packing, written by gouge "
                      "calibrate. Empty: 'Initial void ratio' everywhere. Read with 'Dilatancy law = critical "
                      "state'. Allowed: empty, or at least 2 points with y/H strictly ascending in [0, 1] and e in "
                      "(0, 10].");
    prm.add_action(entry, [this](const std::string& value) {
      initial_void_ratio_profile = parse_void_ratio_profile(value, "Plasticity/Initial void ratio profile");
    });
  }
  reals("Plasticity");
  prm.leave_subsection();

  prm.enter_subsection("Imperfection");
  reals("Imperfection");
  prm.leave_subsection();

  prm.enter_subsection("Loading");
  reals("Loading");
  {
    const std::string entry = "Rotation at plates";
    prm.declare_entry(entry, rotation_fixed ? "fixed" : "free", Patterns::Selection("fixed|free"),
                      "fixed: omega = 0 on both plates (the plate disks do not rotate); free: zero couple traction. "
                      "Allowed: fixed or free.");
    prm.add_action(entry, [this](const std::string& value) { rotation_fixed = value == "fixed"; });
  }
  add_integer(prm, "Load steps", load_steps, 1, 1000000,
              "Number of equal shear steps after the pressure step (their records count in the run's estimated "
              "memory).");
  add_integer(prm, "Maximum step cuts", max_cuts, 0, 30, "Halvings of a load step allowed after KINSOL fails.");
  prm.leave_subsection();

  prm.enter_subsection("Nonlinear solver");
  add_integer(prm, "Maximum iterations", max_newton_iterations, 1, 10000, "KINSOL Newton iterations per load step.");
  add_integer(prm, "Maximum line search steps", max_line_search_steps, 1, 1000,
              "Residual evaluations allowed per Newton iteration after the first (KINSOL's backtracking "
              "has no cap of its own). Each backtrack shortens the step by 0.1 to 0.5: 60 reach 2^-60 "
              "(below the round-off of u); more fail the load step, which is then cut.");
  reals("Nonlinear solver");
  add_integer(prm, "Maximum setup calls", maximum_setup_calls, 1, 100, "KINSOL Jacobian reuse; 1 is true Newton.");
  prm.leave_subsection();

  prm.enter_subsection("Linear solver");
  prm.add_parameter(
      "Type", linear_solver,
      "direct: MUMPS; iterative: GMRES + BoomerAMG; automatic: direct below 'Direct solver maximum DoFs'. "
      "Allowed: direct, iterative or automatic.",
      Patterns::Selection("direct|iterative|automatic"));
  add_integer(prm, "Direct solver maximum DoFs", direct_solver_max_dofs, 0, max_int,
              "Threshold of the automatic choice.");
  reals("Linear solver");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  prm.add_parameter("Directory", output_directory, allowed("Output directory (overridden by --output).", "any path"),
                    Patterns::Anything());
  add_integer(prm, "VTU interval", vtu_interval, 0, max_int, "Write VTU every n converged load steps (0: never).");
  prm.add_parameter("HDF5", write_hdf5,
                    allowed("Write fe.h5 (profiles and plate force per load step).", "true or false"),
                    Patterns::Bool());
  prm.add_parameter("Source run id", source_run_id,
                    "The id of the DEM run this scene was calibrated from (set by gouge calibrate; copied into "
                    "fe.h5 as run_id, so that gouge compare refuses fields of another run). Empty: a scene of "
                    "no run. Allowed: any text.",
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

namespace {
// An entry in a message: its name, value and default.
struct Entry {
  std::string name;
  double value, default_value;
  bool is_default() const { return value == default_value; }
};

// Orders of magnitude from 1, the scale of the scene's units (R0, kn = 1); 0 is
// infinitely far.
double decades_from_one(const double v) {
  return v == 0.0 ? std::numeric_limits<double>::infinity() : std::abs(std::log10(std::abs(v)));
}

// A range that depends on other entries, checked on `subject` with the range
// [lo, hi] that the others leave it. The entry named is the one whose value is
// at fault: `other` instead of the subject when `other` is outside the range the
// subject leaves it and either only `other` was moved from its default (a huge
// shear modulus with the default pressure) or, both moved or neither, `other`
// is the further from the scale of the units. Either way the message names the
// entry it combines with.
void check_combined(const Entry& subject, const double lo, const double hi, const Entry& other, const double other_lo,
                    const double other_hi, const std::string& why) {
  auto range = [](const double a, const double b) {
    return a <= b ? "[" + text(a) + ", " + text(b) + "]" : std::string("empty");
  };
  if (subject.value >= lo && subject.value <= hi) return;
  const bool other_at_fault = subject.is_default() != other.is_default()
                                  ? subject.is_default()
                                  : decades_from_one(other.value) > decades_from_one(subject.value);
  if (other_at_fault && !(other.value >= other_lo && other.value <= other_hi))
    throw io::InputError("parameter", other.name, text(other.value),
                         "outside the allowed range " + range(other_lo, other_hi) + " with '" + subject.name +
                             "' = " + text(subject.value) + ": " + why);
  throw io::InputError(
      "parameter", subject.name, text(subject.value),
      "outside the allowed range " + range(lo, hi) + " with '" + other.name + "' = " + text(other.value) + ": " + why);
}

// What the run holds in memory, measured with /usr/bin/time on 5e4 and 2e5 DoFs
// (elastic, one rank; 2026-12 build): 180 MB at start (MPI, PETSc), then 4.6 kB
// per DoF with MUMPS and 3.7 kB with GMRES + AMG; 8 kB leaves room for the
// direct solver's fill, which grows with n log n.
constexpr double fixed_bytes = 200e6, bytes_per_dof = 8e3;

std::string gigabytes(const double bytes) {
  std::ostringstream os;
  os << std::fixed;
  os.precision(1);
  os << bytes / 1e9 << " GB";
  return os.str();
}
}  // namespace

double ShearLayerParameters::record_bytes() const {
  // One Profiles per converged step (every profile at every level), held by the
  // run and copied once more into the fe.h5 being written.
  const double levels =
      double(cells_y) * std::ldexp(1.0, int(refinements)) * (std::max(displacement_degree, rotation_degree) + 1);
  return 2.0 * (double(load_steps) + 1.0) * levels * (double(n_profiles) + 1.0) * sizeof(double);
}

double ShearLayerParameters::memory_estimate() const {
  return fixed_bytes + bytes_per_dof * double(n_dofs(solved_cells_x())) + record_bytes();
}

void ShearLayerParameters::validate() const {
  // Each real entry in its own range: the patterns' ranges, for values set in code
  // (a struct filled by a test or by calibrate), which no pattern has seen.
  visit_real_entries(*this, [](const std::string& section, const std::string& entry, const double& value,
                               const RealRange& range, const std::string&) {
    if (!range.contains(value))
      throw io::InputError("parameter", section + "/" + entry, text(value),
                           "outside the allowed range " + range.text());
  });
  validate_in_section(elasticity, "Material");
  const ShearLayerParameters defaults;
  if (plasticity_enabled) {
    // The weights' combinations, named by entry (the law names them 'a1 - a2', 'a1 + a2').
    const Entry a1{"Plasticity/Invariant weight a1", plasticity.a1, defaults.plasticity.a1},
        a2{"Plasticity/Invariant weight a2", plasticity.a2, defaults.plasticity.a2};
    check_combined(a2, -plasticity.a1, plasticity.a1, a1, std::abs(plasticity.a2), max_parameter_scale,
                   "the weights must satisfy a1 - a2 >= 0 and a1 + a2 > 0");
    validate_in_section(plasticity, "Plasticity");
    if (!initial_void_ratio_profile.empty()) {
      // The law's range at every point of the profile, as at the uniform e0.
      const std::string entry = "Plasticity/Initial void ratio profile";
      continuum::validate(initial_void_ratio_profile, entry);
      if (plasticity.critical_state.enabled)
        for (const auto& [f, e] : initial_void_ratio_profile) {
          DruckerPragerCosserat at = plasticity;
          at.critical_state.initial_void_ratio = e;
          try {
            continuum::validate(at);
          } catch (const io::InputError& error) {
            std::ostringstream point;
            point << f << ":" << e;
            throw io::InputError("parameter", entry, point.str(),
                                 "points where the law holds: at e = " + text(e) + ", 'Plasticity/" + error.name() +
                                     "' = " + error.value() + " is outside " + error.allowed());
          }
        }
    }
    if (!(elasticity.coupling_modulus > 0.0))
      throw io::InputError("parameter", "Material/Coupling modulus", text(elasticity.coupling_modulus),
                           "allowed range (0, 1e50] when plasticity is enabled");
  }
  if (!rotation_fixed && !(elasticity.coupling_modulus > 0.0))
    throw io::InputError("parameter", "Material/Coupling modulus", text(elasticity.coupling_modulus),
                         "allowed range (0, 1e50] with 'Loading/Rotation at plates' = free, which otherwise leaves "
                         "omega undetermined");
  if (cells_x < 2)
    throw io::InputError("parameter", "Geometry/Cells x", std::to_string(cells_x),
                         "allowed range [2, 100000] (periodic faces of one cell are not supported)");

  // Ranges that depend on other entries. Every number the run forms stays far
  // from what a double holds: the entries within [1e-50, 1e50] and the strains
  // p0/G, c0/G, |delta|/H at most 1e6 (far beyond small strain) keep stresses and
  // displacements below 1e56, forces below 1e106 and the squares in KINSOL's norms
  // and the yield invariant below 1e230 (docs/continuum.md, section 9).
  const double G = elasticity.shear_modulus, p0 = normal_pressure, c0 = plasticity.cohesion;
  const double mu0 = plasticity.friction_coefficient, delta = std::abs(final_top_displacement);
  const Entry pressure{"Loading/Normal pressure", p0, defaults.normal_pressure},
      modulus{"Material/Shear modulus", G, defaults.elasticity.shear_modulus},
      cohesion{"Plasticity/Cohesion", c0, defaults.plasticity.cohesion},
      displacement{"Loading/Final top displacement", final_top_displacement, defaults.final_top_displacement},
      layer_height{"Geometry/Height", height, defaults.height};
  if (final_top_displacement != 0.0 && delta < min_scale)
    throw io::InputError("parameter", displacement.name, text(final_top_displacement),
                         "outside the allowed range: 0 or 1e-50 <= |value| <= 1e50 (a smaller displacement makes "
                         "the time of a load step, its increment / 'Loading/Top velocity', too small to divide by)");
  check_combined(displacement, -max_strain_scale * height, max_strain_scale * height, layer_height,
                 std::max(min_scale, delta / max_strain_scale), max_parameter_scale,
                 "the shear strain |Final top displacement| / H must be at most 1e6");
  check_combined(pressure, 0.0, std::min(max_parameter_scale, max_strain_scale * G), modulus,
                 std::max(min_scale, p0 / max_strain_scale), max_parameter_scale,
                 "the strain p0 / G must be at most 1e6");
  if (plasticity_enabled) {
    check_combined(cohesion, 0.0, std::min(max_parameter_scale, max_strain_scale * G), modulus,
                   std::max(min_scale, c0 / max_strain_scale), max_parameter_scale,
                   "the strain c0 / G must be at most 1e6");
    // The strength mu0 p0 + c0 must stand above the Newton tolerance of the
    // elastic trial force (relative 1e-9): measured on the shear layer (G =
    // 100, phi = 30 deg), strength/G = 5e-9 converged, 5e-11 exhausted the
    // step cuts; at p0 = 0 without cohesion nothing carries shear and the
    // displacement is undetermined.
    const double strength_needed = min_strength_ratio * G;
    const double p0_hi = std::min(max_parameter_scale, max_strain_scale * G);
    std::ostringstream why;
    why << "for a plastic layer the strength sin(phi) p0 + c0 = " << text(mu0 * p0 + c0) << " must be at least "
        << text(min_strength_ratio) << " G (raise p0 or 'Plasticity/Cohesion', or lower G)";
    if (!(mu0 * p0_hi + c0 >= strength_needed)) {
      // No pressure gives the strength: the friction angle (or the cohesion, at p0 = 0) is at fault.
      std::ostringstream os;
      if (p0 > 0.0 && (strength_needed - c0) / p0 <= 1.0) {
        const double lowest_degrees = std::asin((strength_needed - c0) / p0) * 180.0 / M_PI;
        os << "outside the allowed range [" << text(lowest_degrees)
           << ", 89] degrees with 'Loading/Normal pressure' = " << text(p0) << ", 'Plasticity/Cohesion' = " << text(c0)
           << " and 'Material/Shear modulus' = " << text(G) << ": " << why.str();
        throw io::InputError("parameter", "Plasticity/Friction angle", text(std::asin(mu0) * 180.0 / M_PI), os.str());
      }
      os << "outside the allowed range [" << text(strength_needed)
         << ", 1e50] with 'Loading/Normal pressure' = " << text(p0)
         << ", 'Plasticity/Friction angle' = " << text(std::asin(mu0) * 180.0 / M_PI)
         << " degrees and 'Material/Shear modulus' = " << text(G) << ": " << why.str();
      throw io::InputError("parameter", "Plasticity/Cohesion", text(c0), os.str());
    }
    const double lowest_p0 = std::max(0.0, (strength_needed - c0) / mu0);
    const double highest_G = std::min(max_parameter_scale, (mu0 * p0 + c0) / min_strength_ratio);
    check_combined(pressure, lowest_p0, p0_hi, modulus, std::max(min_scale, p0 / max_strain_scale), highest_G,
                   why.str());
  }

  // Memory, before anything is allocated (and deal.II's 32-bit DoF indices).
  const double need = memory_estimate(), have = io::physical_memory_bytes();
  const std::uint64_t dofs = n_dofs(solved_cells_x());
  if ((have > 0 && need > have) || dofs >= std::numeric_limits<std::uint32_t>::max()) {
    const bool records = record_bytes() > bytes_per_dof * double(dofs);
    const std::string name = records              ? "Loading/Load steps"
                             : refinements > 0    ? "Geometry/Global refinements"
                             : cells_y >= cells_x ? "Geometry/Cells y"
                                                  : "Geometry/Cells x";
    const unsigned int value = records ? load_steps : refinements > 0 ? refinements : std::max(cells_x, cells_y);
    std::ostringstream os;
    os << "the run would need an estimated " << gigabytes(need) << " of memory (" << dofs << " DoFs at "
       << text(bytes_per_dof / 1e3) << " kB each, " << gigabytes(record_bytes()) << " for " << load_steps + 1
       << " load-step records), beyond this machine's " << gigabytes(have)
       << "; the estimate combines 'Geometry/Cells x' (solved: " << solved_cells_x() << "), 'Geometry/Cells y', "
       << "'Geometry/Global refinements', the degrees of 'Finite element' and 'Loading/Load steps'";
    throw io::InputError("parameter", name, std::to_string(value), os.str());
  }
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

double ShearLayerParameters::initial_void_ratio(const double y) const {
  return initial_void_ratio_profile.empty() ? plasticity.critical_state.initial_void_ratio
                                            : void_ratio_at(initial_void_ratio_profile, y / height);
}

double ShearLayerParameters::imperfection_strength(const double y) const {
  if (imperfection_amplitude == 0.0) return 1.0;
  const double z = (y / height - imperfection_position) / imperfection_width;
  return 1.0 - imperfection_amplitude * std::exp(-z * z);
}
}  // namespace gouge::continuum
