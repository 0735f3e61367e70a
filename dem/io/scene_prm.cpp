#include "scene_prm.hpp"
#include "io/machine_memory.hpp"

#include <deal.II/base/parameter_handler.h>

#include "io/parameter_binding.hpp"
#include "io/parameter_override.hpp"

#include <fstream>
#include <sstream>

namespace gouge::io {
namespace {

using dealii::ParameterHandler;
using dealii::Patterns::Bool;
using dealii::Patterns::Double;
using dealii::Patterns::Integer;
using io::ParameterBinder;

// Output/In-run field* (docs/homogenization.md, "In-run fields"): gouge cg's options.
void bind_in_run_fields(ParameterBinder& entry, dem::InRunFieldParameters& f) {
  entry("In-run fields", f.enabled, Bool(),
        "Accumulate the coarse-grained fields of gouge cg inside the shear stage, every 'In-run field "
        "interval' steps, and write them to fields.h5 beside run.h5 (time averages free of the "
        "snapshots' aliasing of the layer's ringing; the contact moments included).");
  entry("In-run field interval", f.interval, Integer(1, 100000000),
        "Steps between the in-run samples: a fraction of the period of the plates' ringing "
        "(docs/homogenization.md, 'In-run fields', measured spectrum).");
  entry("In-run field kernel", f.kernel, dealii::Patterns::Selection("gaussian|lucy|heaviside"),
        "Kernel of the in-run fields (gouge cg --kernel).");
  entry("In-run field width", f.width, Double(0, dem::largest_scale),
        "Kernel standard deviation w; 0: the mean radius of the free disks (gouge cg --width).");
  entry("In-run field cutoff", f.gaussian_cutoff, Double(2, 6), "Gaussian cut off at this many w (gouge cg --cutoff).");
  entry("In-run field grid nx", f.nx, Integer(0, 4096), "Grid nodes along x; 0: spacing <= w/2 (gouge cg --grid).");
  entry("In-run field grid ny", f.ny, Integer(0, 4096),
        "Grid nodes along y over the layer and a headroom of 10 % of its height for dilation; 0: "
        "spacing <= w/2.");
  entry("In-run field profile bins", f.profile_bins, Integer(0, 100000),
        "Bins of the profile across the layer; 0: bin <= w/4 (gouge cg --profile-bins).");
  entry("In-run field start fraction", f.start_fraction, Double(0, 1),
        "The window starts at this fraction of 'Shear strain' (gouge cg's default window, the critical "
        "state, is known only after the run).");
  entry("In-run field end fraction", f.end_fraction, Double(0, 1),
        "The window ends at this fraction of 'Shear strain'; above the start fraction.");
  entry("In-run field grid every", f.grid_every, Integer(1, 1000000),
        "The 2D grid takes every this many-th in-run sample, the profile every one: the grid's sums "
        "cost several times the profile's, and calibrate and compare read the profile.");
  entry("In-run field batches", f.batches, Integer(2, 10000),
        "Batches of equal strain over the window; the errors of fields.h5 /profile_error are those of "
        "their means.");
}

// Every entry, named once: with a declaring binder the members of `s` are the defaults,
// with a reading one they take the parsed values (io/parameter_binding.hpp).
void bind(ParameterBinder& entry, dem::SceneParameters& s) {
  entry.enter("Cell");
  entry("Number of disks", s.cell.disk_count, Integer(1, 100000000),
        "Free disks in the layer; the plates' disks come on top of these.");
  entry("Cell length", s.cell.length, Double(0, dem::largest_scale),
        "Length L of the periodic cell along x, in units of the mean radius R0.");
  entry("Minimum radius factor", s.cell.min_radius_factor, Double(0, dem::largest_scale),
        "Radii are uniform in [min, max] x R0.");
  entry("Maximum radius factor", s.cell.max_radius_factor, Double(0, dem::largest_scale),
        "Radii are uniform in [min, max] x R0.");
  entry("Initial solid fraction", s.cell.initial_solid_fraction, Double(0.01, 0.6),
        "Solid fraction of the loose random packing the compression starts from.");
  entry("Seed", s.cell.seed, Integer(0), "Seed of the random packing: five samples are five seeds.");
  entry.leave();

  entry.enter("Material");
  entry("Mean radius", s.material.contact.mean_radius, Double(0, dem::largest_scale),
        "R0, the unit of length; sets delta0 = overlap / R0 in the viscous force.");
  entry("Normal stiffness", s.material.contact.normal_stiffness, Double(0, dem::largest_scale), "kn");
  entry("Tangential stiffness", s.material.contact.tangential_stiffness, Double(0, dem::largest_scale), "kt");
  entry("Normal damping", s.material.contact.normal_damping, Double(0, dem::largest_scale),
        "gamma_n, also used by the plate coupling f_b = kn delta + gamma_n m v_n");
  entry("Tangential damping", s.material.contact.tangential_damping, Double(0, dem::largest_scale), "gamma_t");
  entry("Friction coefficient", s.material.contact.friction, Double(0, dem::largest_scale),
        "mu, the microscopic Coulomb friction coefficient");
  entry("Body viscosity", s.material.body_viscosity, Double(0, dem::largest_scale),
        "gamma: force -gamma m v and torque -gamma m R^2 omega on every free disk (shear stage)");
  entry("Density", s.material.density, Double(0, dem::largest_scale), "rho; disks have unit thickness");
  entry("Rotation", s.material.rotation, Bool(),
        "Whether free disks may rotate (false: the paper's non-rotating samples).");
  entry("Rolling friction", s.material.rolling.friction, Double(0, dem::largest_scale),
        "mu_r of the rolling resistance (Ai et al. 2011, elastic-plastic spring-dashpot, "
        "docs/contact-laws.md): the rolling moment is limited to mu_r R_r kn overlap, with "
        "R_r = R_i R_j / (R_i + R_j). 0: no rolling resistance (the paper's rotating disks, bit for "
        "bit). Needs Rotation = true.");
  entry("Rolling stiffness", s.material.rolling.stiffness_factor, Double(0, dem::largest_scale),
        "beta, dimensionless: the rolling stiffness is k_r = beta kt R_r^2 (moment per radian; "
        "Iwashita and Oda's k_r = kt R_r^2 at 1). Used only with Rolling friction > 0; must be > 0.");
  entry("Rolling damping ratio", s.material.rolling.damping_ratio, Double(0, dem::largest_scale),
        "eta_r: the rolling dashpot is eta_r times the critical 2 sqrt(I_r k_r), with "
        "I_r = (1/(I_i + m_i R_i^2) + 1/(I_j + m_j R_j^2))^-1; off while the moment is at its limit. "
        "Used only with Rolling friction > 0.");
  entry.leave();

  entry.enter("Loading");
  entry("Pressure", s.loading.pressure, Double(0, dem::largest_scale), "p0; the top plate carries p0 L");
  entry("Shear velocity", s.loading.shear_velocity, Double(0, dem::largest_scale),
        "v0: the top plate moves at +v0, the bottom plate at -v0");
  entry("Plate mass", s.loading.plate_mass, Double(0, dem::largest_scale),
        "Mass of the top wall in its vertical equation of motion; 0 takes the total mass of "
        "the top plate's disks.");
  entry.leave();

  entry.enter("Integration");
  entry("Time step", s.integration.time_step, Double(0, dem::largest_scale), "dt of velocity Verlet");
  entry("Verlet skin", s.integration.verlet_skin, Double(0, dem::largest_scale),
        "delta: pairs closer than R_i + R_j + delta are listed; the list is rebuilt when a "
        "disk has moved delta/2. With 'Adaptive skin', the first delta.");
  entry("Adaptive skin", s.integration.adaptive_skin, Bool(),
        "Choose delta again at every rebuild, for the least cost per step, from how fast the fastest "
        "disk moves and how many pairs the list gains per unit of skin (docs/performance.md, "
        "'Adaptive skin'). No trajectory depends on delta (the dissipation sums only to "
        "rounding).");
  entry("Skin per disk", s.integration.skin_per_disk, Bool(),
        "With 'Adaptive skin': the fastest free disks (1 in 256, such as rattlers in their cages) "
        "get a larger skin of their own at each rebuild, from how fast each moved, so that the list "
        "lasts as long as the other disks allow; a pair is listed when its gap is below the mean of "
        "its two disks' skins. No trajectory depends on it.");
  entry("Drop history on rebuild", s.integration.drop_history_on_rebuild, Bool(),
        "Experimental: reset the tangential history of every pair at each rebuild of the Verlet list, "
        "as a code that does not carry it over would (a test of the paper's mu_h, docs/reproduction.md). "
        "Changes the trajectory, makes it depend on the skin, and the energy audit counts the dropped "
        "spring energy as a residual.");
  entry("Minimum Verlet skin", s.integration.minimum_skin, Double(0, dem::largest_scale),
        "Smallest delta of 'Adaptive skin'.");
  entry("Maximum Verlet skin", s.integration.maximum_skin, Double(0, dem::largest_scale),
        "Largest delta of 'Adaptive skin' (also bounded by the cell: 3 (2 R_max + delta) <= L).");
  entry.leave();

  entry.enter("Protocol");
  entry("Compression time", s.protocol.compression_time, Double(0, dem::largest_scale),
        "Model time under p0 before the relaxation criterion is tested.");
  entry("Preparation viscosity", s.protocol.preparation_viscosity, Double(0, dem::largest_scale),
        "Body viscosity during compression and relaxation (the paper's value is the body "
        "viscosity itself; a larger value only shortens the preparation).");
  entry("Preparation friction", s.protocol.preparation_friction, Double(-1, dem::largest_scale),
        "Coulomb friction coefficient of the contacts during compression and relaxation; -1: the "
        "Material's 'Friction coefficient'. 0 packs the disks densest (a dense packing that "
        "dilates through a peak of mu* when sheared); the probe and the shear use the Material's.");
  entry("Relaxation kinetic energy", s.protocol.relaxation_kinetic_energy, Double(0, dem::largest_scale),
        "Kinetic energy per free disk below which the packing counts as relaxed.");
  entry("Relaxation maximum time", s.protocol.relaxation_max_time, Double(0, dem::largest_scale),
        "Longest relaxation; beyond it the shear starts anyway, with a warning.");
  entry("Shear strain", s.protocol.shear_strain, Double(0, dem::largest_scale),
        "Total shear strain of the shear stage (integral of 2 v0 / gap dt).");
  entry("Elastic probe", s.protocol.elastic_probe, Bool(),
        "Measure the shear modulus G and the constrained modulus M = lambda + 2G of the relaxed "
        "packing before the shear (docs/physics.md, 'Elastic probe'): the top plate is shifted by "
        "'Probe shear strain' x gap and back, then the load is stepped by 'Probe pressure step' and "
        "back, each as a smooth ramp followed by a hold; results in run.h5 /probe. Off: the run is "
        "the one without the probe, bit for bit.");
  entry("Probe shear strain", s.protocol.probe_shear_strain, Double(0, 0.01),
        "gamma_p of the elastic probe: the top plate's displacement relative to the bottom one is "
        "gamma_p x gap at the top of the ramp; in (0, 0.01].");
  entry("Probe pressure step", s.protocol.probe_pressure_step, Double(0, 0.5),
        "delta of the elastic probe: the load steps from p0 to p0 (1 + delta) and back; in (0, 0.5].");
  entry("Probe time", s.protocol.probe_time, Double(0, dem::largest_scale),
        "Model time of each ramp and each hold of the elastic probe (9 phases in all); 0: automatic, "
        "400 contact durations pi sqrt(m0 / (2 kn)) of two mean disks (1575 with the default "
        "material), slow enough that G changes by less than 1 % when it is doubled. Otherwise at "
        "least 128 time steps.");
  entry.leave();

  entry.enter("Output");
  entry("Samples per unit strain", s.output.samples_per_strain, Double(1, dem::largest_scale),
        "Time-series samples per unit shear strain in the shear stage.");
  entry("Preparation sample interval", s.output.preparation_sample_interval, Double(0, dem::largest_scale),
        "Model time between samples during compression and relaxation.");
  entry("Snapshots per unit strain", s.output.snapshots_per_strain, Double(0.001, dem::largest_scale),
        "Snapshots (HDF5 and VTK) per unit shear strain; one more at the end of each stage.");
  entry("VTK", s.output.vtk, Bool(), "Write .vtp snapshots and a .pvd index.");
  entry("Contact kinematics", s.output.contact_kinematics, Bool(),
        "Decompose every contact into rolling, dislocation, sliding and rigid-body motion "
        "(paper, 'Measure of rolling'): time series, summary and snapshot fields.");
  entry("Dissipation budget", s.output.dissipation_budget, Bool(),
        "Diagnostic accumulators of where the work goes (docs/data-format.md, 'Dissipation budget'): "
        "friction by contact class, the energy released when contacts open, the viscous work by term, "
        "the normal and tangential spring energy and the paper's sampled estimator of P, as budget_* "
        "columns of the time series. Changes no trajectory; costs one more pass over the pairs per step.");
  entry("Checkpoint interval", s.output.checkpoint_interval_seconds, Double(1, dem::largest_scale),
        "Wall-clock seconds between checkpoints (and rewrites of run.h5).");
  entry("Progress interval", s.output.progress_interval_seconds, Double(0, dem::largest_scale),
        "Wall-clock seconds between progress lines; 0 for none.");
  bind_in_run_fields(entry, s.output.in_run);
  entry.leave();

  entry.enter("Stability");
  entry("Maximum overlap fraction", s.stability.max_overlap_fraction, Double(0, 1),
        "An overlap beyond this fraction of the smaller radius stops the run as unstable.");
  entry("Maximum speed", s.stability.max_speed, Double(0, dem::largest_scale),
        "A free disk faster than this multiple of the wave speed R0 sqrt(kn/m0) stops the run "
        "as unstable (kinetic energy blowing up).");
  entry.leave();
}

void declare(ParameterHandler& prm) {
  dem::SceneParameters defaults;  // the defaults live in the plain structs
  ParameterBinder binder(prm, ParameterBinder::Mode::declare);
  bind(binder, defaults);
}

dem::SceneParameters parse(ParameterHandler& prm) {
  dem::SceneParameters s;
  ParameterBinder binder(prm, ParameterBinder::Mode::read);
  bind(binder, s);
  return s;
}

std::string print(const ParameterHandler& prm) {
  std::ostringstream out;
  prm.print_parameters(out,
                       ParameterHandler::OutputStyle(ParameterHandler::PRM | ParameterHandler::KeepDeclarationOrder));
  return out.str();
}

}  // namespace

std::string default_scene_text() {
  ParameterHandler prm;
  declare(prm);
  return print(prm);
}

ParsedScene read_scene_text(const std::string& text, const std::string& source_name,
                            const std::vector<Override>& overrides) {
  ParameterHandler prm;
  declare(prm);
  parse_parameters(prm, text, source_name);
  apply_overrides(prm, overrides);
  ParsedScene out;
  try {
    out.scene = parse(prm);  // a value the pattern passes but a double cannot hold is refused here
    out.scene.validate();
    if (const double memory = io::physical_memory_bytes(); memory > 0) dem::check_memory(out.scene, memory);
  } catch (const dem::ParameterError& e) {
    throw dem::ParameterError(source_name + ": " + e.what());
  }
  out.used_text = print(prm);
  return out;
}

ParsedScene read_scene(const std::filesystem::path& path, const std::vector<Override>& overrides) {
  return read_scene_text(read_parameter_file(path, "scene file"), path.string(), overrides);
}

}  // namespace gouge::io
