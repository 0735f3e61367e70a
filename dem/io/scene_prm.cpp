#include "scene_prm.hpp"

#include <deal.II/base/parameter_handler.h>

#include <charconv>
#include <fstream>
#include <sstream>

namespace gouge::io {
namespace {

using dealii::ParameterHandler;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;

// Shortest text that reads back as the same double.
std::string str(double v) {
  char buffer[32];
  const auto end = std::to_chars(buffer, buffer + sizeof buffer, v).ptr;
  return std::string(buffer, end);
}

// Every entry's documentation ends with its allowed values, so that the printed
// parameter file is the parameter reference.
struct Declarer {
  ParameterHandler& prm;
  void operator()(const std::string& name, const std::string& value, const dealii::Patterns::PatternBase& pattern,
                  const std::string& doc) const {
    prm.declare_entry(name, value, pattern,
                      doc + " Allowed: " + pattern.description(dealii::Patterns::PatternBase::Text) + ".");
  }
};

void declare(ParameterHandler& handler) {
  const dem::SceneParameters d;  // the defaults live in the plain structs
  Declarer entry{handler};
  ParameterHandler& prm = handler;
  prm.enter_subsection("Cell");
  entry("Number of disks", std::to_string(d.cell.disk_count), Integer(1, 100000000),
                    "Free disks in the layer; the plates' disks come on top of these.");
  entry("Cell length", str(d.cell.length), Double(0),
                    "Length L of the periodic cell along x, in units of the mean radius R0.");
  entry("Minimum radius factor", str(d.cell.min_radius_factor), Double(0),
                    "Radii are uniform in [min, max] x R0.");
  entry("Maximum radius factor", str(d.cell.max_radius_factor), Double(0),
                    "Radii are uniform in [min, max] x R0.");
  entry("Initial solid fraction", str(d.cell.initial_solid_fraction), Double(0.01, 0.6),
                    "Solid fraction of the loose random packing the compression starts from.");
  entry("Seed", std::to_string(d.cell.seed), Integer(0),
                    "Seed of the random packing: five samples are five seeds.");
  prm.leave_subsection();

  prm.enter_subsection("Material");
  entry("Mean radius", str(d.material.contact.mean_radius), Double(0),
                    "R0, the unit of length; sets delta0 = overlap / R0 in the viscous force.");
  entry("Normal stiffness", str(d.material.contact.normal_stiffness), Double(0), "kn");
  entry("Tangential stiffness", str(d.material.contact.tangential_stiffness), Double(0), "kt");
  entry("Normal damping", str(d.material.contact.normal_damping), Double(0),
                    "gamma_n, also used by the plate coupling f_b = kn delta + gamma_n m v_n");
  entry("Tangential damping", str(d.material.contact.tangential_damping), Double(0), "gamma_t");
  entry("Friction coefficient", str(d.material.contact.friction), Double(0),
                    "mu, the microscopic Coulomb friction coefficient");
  entry("Body viscosity", str(d.material.body_viscosity), Double(0),
                    "gamma: force -gamma m v and torque -gamma m R^2 omega on every free disk (shear stage)");
  entry("Density", str(d.material.density), Double(0), "rho; disks have unit thickness");
  entry("Rotation", d.material.rotation ? "true" : "false", Bool(),
                    "Whether free disks may rotate (false: the paper's non-rotating samples).");
  prm.leave_subsection();

  prm.enter_subsection("Loading");
  entry("Pressure", str(d.loading.pressure), Double(0), "p0; the top plate carries p0 L");
  entry("Shear velocity", str(d.loading.shear_velocity), Double(0),
                    "v0: the top plate moves at +v0, the bottom plate at -v0");
  entry("Plate mass", str(d.loading.plate_mass), Double(0),
                    "Mass of the top wall in its vertical equation of motion; 0 takes the total mass of "
                    "the top plate's disks.");
  prm.leave_subsection();

  prm.enter_subsection("Integration");
  entry("Time step", str(d.integration.time_step), Double(0), "dt of velocity Verlet");
  entry("Verlet skin", str(d.integration.verlet_skin), Double(0),
                    "delta: pairs closer than R_i + R_j + delta are listed; the list is rebuilt when a "
                    "disk has moved delta/2. With 'Adaptive skin', the first delta.");
  entry("Adaptive skin", d.integration.adaptive_skin ? "true" : "false", Bool(),
        "Choose delta again at every rebuild, for the least cost per step, from how fast the fastest "
        "disk moves and how many pairs the list gains per unit of skin (docs/performance.md, "
        "'Adaptive skin'). No trajectory depends on delta (the dissipation sums only to "
        "rounding).");
  entry("Skin per disk", d.integration.skin_per_disk ? "true" : "false", Bool(),
        "With 'Adaptive skin': the fastest free disks (1 in 256, such as rattlers in their cages) "
        "get a larger skin of their own at each rebuild, from how fast each moved, so that the list "
        "lasts as long as the other disks allow; a pair is listed when its gap is below the mean of "
        "its two disks' skins. No trajectory depends on it.");
  entry("Minimum Verlet skin", str(d.integration.minimum_skin), Double(0), "Smallest delta of 'Adaptive skin'.");
  entry("Maximum Verlet skin", str(d.integration.maximum_skin), Double(0),
        "Largest delta of 'Adaptive skin' (also bounded by the cell: 3 (2 R_max + delta) <= L).");
  prm.leave_subsection();

  prm.enter_subsection("Protocol");
  entry("Compression time", str(d.protocol.compression_time), Double(0),
                    "Model time under p0 before the relaxation criterion is tested.");
  entry("Preparation viscosity", str(d.protocol.preparation_viscosity), Double(0),
                    "Body viscosity during compression and relaxation (the paper's value is the body "
                    "viscosity itself; a larger value only shortens the preparation).");
  entry("Relaxation kinetic energy", str(d.protocol.relaxation_kinetic_energy), Double(0),
                    "Kinetic energy per free disk below which the packing counts as relaxed.");
  entry("Relaxation maximum time", str(d.protocol.relaxation_max_time), Double(0),
                    "Longest relaxation; beyond it the shear starts anyway, with a warning.");
  entry("Shear strain", str(d.protocol.shear_strain), Double(0),
                    "Total shear strain of the shear stage (integral of 2 v0 / gap dt).");
  prm.leave_subsection();

  prm.enter_subsection("Output");
  entry("Samples per unit strain", str(d.output.samples_per_strain), Double(1),
                    "Time-series samples per unit shear strain in the shear stage.");
  entry("Preparation sample interval", str(d.output.preparation_sample_interval), Double(0),
                    "Model time between samples during compression and relaxation.");
  entry("Snapshots per unit strain", str(d.output.snapshots_per_strain), Double(0.001),
                    "Snapshots (HDF5 and VTK) per unit shear strain; one more at the end of each stage.");
  entry("VTK", d.output.vtk ? "true" : "false", Bool(), "Write .vtp snapshots and a .pvd index.");
  entry("Contact kinematics", d.output.contact_kinematics ? "true" : "false", Bool(),
        "Decompose every contact into rolling, dislocation, sliding and rigid-body motion "
        "(paper, 'Measure of rolling'): time series, summary and snapshot fields.");
  entry("Checkpoint interval", str(d.output.checkpoint_interval_seconds), Double(1),
                    "Wall-clock seconds between checkpoints (and rewrites of run.h5).");
  entry("Progress interval", str(d.output.progress_interval_seconds), Double(0),
                    "Wall-clock seconds between progress lines; 0 for none.");
  prm.leave_subsection();

  prm.enter_subsection("Stability");
  entry("Maximum overlap fraction", str(d.stability.max_overlap_fraction), Double(0, 1),
                    "An overlap beyond this fraction of the smaller radius stops the run as unstable.");
  entry("Maximum speed", str(d.stability.max_speed), Double(0),
                    "A free disk faster than this multiple of the wave speed R0 sqrt(kn/m0) stops the run "
                    "as unstable (kinetic energy blowing up).");
  prm.leave_subsection();
}

dem::SceneParameters parse(ParameterHandler& prm) {
  dem::SceneParameters s;
  prm.enter_subsection("Cell");
  s.cell.disk_count = prm.get_integer("Number of disks");
  s.cell.length = prm.get_double("Cell length");
  s.cell.min_radius_factor = prm.get_double("Minimum radius factor");
  s.cell.max_radius_factor = prm.get_double("Maximum radius factor");
  s.cell.initial_solid_fraction = prm.get_double("Initial solid fraction");
  s.cell.seed = static_cast<std::uint64_t>(prm.get_integer("Seed"));
  prm.leave_subsection();
  prm.enter_subsection("Material");
  s.material.contact.mean_radius = prm.get_double("Mean radius");
  s.material.contact.normal_stiffness = prm.get_double("Normal stiffness");
  s.material.contact.tangential_stiffness = prm.get_double("Tangential stiffness");
  s.material.contact.normal_damping = prm.get_double("Normal damping");
  s.material.contact.tangential_damping = prm.get_double("Tangential damping");
  s.material.contact.friction = prm.get_double("Friction coefficient");
  s.material.body_viscosity = prm.get_double("Body viscosity");
  s.material.density = prm.get_double("Density");
  s.material.rotation = prm.get_bool("Rotation");
  prm.leave_subsection();
  prm.enter_subsection("Loading");
  s.loading.pressure = prm.get_double("Pressure");
  s.loading.shear_velocity = prm.get_double("Shear velocity");
  s.loading.plate_mass = prm.get_double("Plate mass");
  prm.leave_subsection();
  prm.enter_subsection("Integration");
  s.integration.time_step = prm.get_double("Time step");
  s.integration.verlet_skin = prm.get_double("Verlet skin");
  s.integration.adaptive_skin = prm.get_bool("Adaptive skin");
  s.integration.skin_per_disk = prm.get_bool("Skin per disk");
  s.integration.minimum_skin = prm.get_double("Minimum Verlet skin");
  s.integration.maximum_skin = prm.get_double("Maximum Verlet skin");
  prm.leave_subsection();
  prm.enter_subsection("Protocol");
  s.protocol.compression_time = prm.get_double("Compression time");
  s.protocol.preparation_viscosity = prm.get_double("Preparation viscosity");
  s.protocol.relaxation_kinetic_energy = prm.get_double("Relaxation kinetic energy");
  s.protocol.relaxation_max_time = prm.get_double("Relaxation maximum time");
  s.protocol.shear_strain = prm.get_double("Shear strain");
  prm.leave_subsection();
  prm.enter_subsection("Output");
  s.output.samples_per_strain = prm.get_double("Samples per unit strain");
  s.output.preparation_sample_interval = prm.get_double("Preparation sample interval");
  s.output.snapshots_per_strain = prm.get_double("Snapshots per unit strain");
  s.output.vtk = prm.get_bool("VTK");
  s.output.contact_kinematics = prm.get_bool("Contact kinematics");
  s.output.checkpoint_interval_seconds = prm.get_double("Checkpoint interval");
  s.output.progress_interval_seconds = prm.get_double("Progress interval");
  prm.leave_subsection();
  prm.enter_subsection("Stability");
  s.stability.max_overlap_fraction = prm.get_double("Maximum overlap fraction");
  s.stability.max_speed = prm.get_double("Maximum speed");
  prm.leave_subsection();
  return s;
}

// deal.II's exception text carries a stack banner; keep the part for the user.
std::string user_message(const std::exception& e) {
  std::string what = e.what();
  const std::string marker = "Additional information:";
  const std::size_t at = what.find(marker);
  if (at != std::string::npos) what = what.substr(at + marker.size());
  const std::size_t stack = what.find("Stacktrace:");
  if (stack != std::string::npos) what = what.substr(0, stack);
  std::string out;
  bool space = false;
  for (char c : what) {
    const bool blank = c == ' ' || c == '\n' || c == '\t';
    if (blank) {
      space = !out.empty();
    } else {
      if (space) out += ' ';
      out += c;
      space = false;
    }
  }
  while (!out.empty() && (out.back() == '-' || out.back() == ' ')) out.pop_back();
  return out;
}

std::string print(const ParameterHandler& prm) {
  std::ostringstream out;
  prm.print_parameters(out, ParameterHandler::OutputStyle(ParameterHandler::PRM | ParameterHandler::KeepDeclarationOrder));
  return out.str();
}

}  // namespace

std::string default_scene_text() {
  ParameterHandler prm;
  declare(prm);
  return print(prm);
}

Override parse_override(const std::string& text) {
  const std::size_t eq = text.find('=');
  const std::size_t slash = text.rfind('/', eq);
  if (eq == std::string::npos || slash == std::string::npos || slash == 0 || slash + 1 >= eq)
    throw dem::ParameterError("--set '" + text + "': expected 'Section/Entry name=value', e.g. 'Protocol/Shear strain=0.5'");
  return {text.substr(0, eq), text.substr(eq + 1)};
}

ParsedScene read_scene_text(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides) {
  ParameterHandler prm;
  declare(prm);
  try {
    std::istringstream in(text);
    prm.parse_input(in, source_name);
  } catch (const std::exception& e) {
    throw dem::ParameterError(user_message(e));
  }
  for (const Override& o : overrides) {
    // Written as a parameter file so that deal.II checks it like one.
    std::string body = "set " + o.path.substr(o.path.rfind('/') + 1) + " = " + o.value + "\n";
    std::string sections = o.path.substr(0, o.path.rfind('/'));
    std::string open, close;
    std::size_t start = 0;
    while (start <= sections.size()) {
      const std::size_t slash = sections.find('/', start);
      open += "subsection " + sections.substr(start, slash - start) + "\n";
      close += "end\n";
      if (slash == std::string::npos) break;
      start = slash + 1;
    }
    try {
      std::istringstream in(open + body + close);
      prm.parse_input(in, "--set '" + o.path + "=" + o.value + "'");
    } catch (const std::exception& e) {
      throw dem::ParameterError(user_message(e));
    }
  }
  ParsedScene out;
  out.scene = parse(prm);
  try {
    out.scene.validate();
  } catch (const dem::ParameterError& e) {
    throw dem::ParameterError(source_name + ": " + e.what());
  }
  out.used_text = print(prm);
  return out;
}

ParsedScene read_scene(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  std::ifstream in(path);
  if (!in) throw dem::ParameterError("cannot read the scene file " + path.string());
  std::ostringstream text;
  text << in.rdbuf();
  return read_scene_text(text.str(), path.string(), overrides);
}

}  // namespace gouge::io
