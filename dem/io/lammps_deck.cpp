#include "dem/io/lammps_deck.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <map>
#include <numbers>
#include <sstream>
#include <type_traits>

#include "dem/disk.hpp"
#include "io/input_error.hpp"
#include "io/version.hpp"

namespace gouge::io {
namespace {

// Every number in the deck round-trips to the same double.
std::string g(double v) {
  char buffer[32];
  const auto r = std::to_chars(buffer, buffer + sizeof buffer, v);
  return std::string(buffer, r.ptr);
}

int lammps_type(dem::DiskKind k) { return static_cast<int>(k) + 1; }  // 1 free, 2 bottom, 3 top

// The header: every place where the deck's physics differs from Gouge's engine
// (docs/lammps.md, "What differs", with the measured effect of each).
std::string header(const dem::SceneParameters& s, const LammpsExport& e, double damping) {
  const auto& c = s.material.contact;
  std::ostringstream h;
  h << "# LAMMPS deck of a Gouge scene, written by gouge export-lammps " << e.gouge_version << ".\n"
    << "# For LAMMPS 29 Sep 2021 (Debian 12's lammps 20220106), packages GRANULAR and RIGID.\n"
    << "# Run:  lmp -in " << lammps_input_file << "   or   mpirun -np N lmp -in " << lammps_input_file << "\n"
    << "# Then: gouge import-lammps THIS_FOLDER --output RUN_FOLDER (writes RUN_FOLDER/run.h5)\n"
    << "#\n"
    << "# The packing is Gouge's, at the start of its shear stage (after compression and\n"
    << "# relaxation); " << e.free_count << " free disks, " << e.bottom_count << " + " << e.top_count
    << " plate disks, L = " << g(e.length) << ", gap " << g(e.initial_gap) << ".\n"
    << "# Units: Gouge's (lengths in R0, kn = " << g(c.normal_stiffness) << ", density " << g(s.material.density)
    << "): units lj, no conversion.\n"
    << "#\n"
    << "# Where this deck differs from Gouge's engine (docs/lammps.md, with the measured effect):\n"
    << "# 1. Normal damping. Gouge: delta0 m gamma_n v_n, delta0 = overlap/R0 (grows with the\n"
    << "#    overlap). Here damping mass_velocity: gamma' m v_n with gamma' = gamma_n <overlap>/R0\n"
    << "#    = " << g(damping) << " from the mean overlap " << g(e.mean_overlap) << " of the start's contacts.\n"
    << "# 2. Tangential damping. Gouge: delta0 m gamma_t v_t. Here xgammat = gamma_t/gamma_n = "
    << g(c.tangential_damping / c.normal_damping) << " of the\n"
    << "#    normal damping, so the same ratio and the same mapping as 1.\n"
    << "# 3. Coulomb cap. Gouge caps the elastic tangential force, |kt dx_t| <= mu kn dx_n, and\n"
    << "#    adds the viscous part on top. LAMMPS caps the total tangential force at mu |f_n|\n"
    << "#    (f_n with its damping) and rescales the history to it.\n"
    << "#    Measured effect of 1-3 (400 disks, docs/lammps.md): no damping, or ten times\n"
    << "#    this one, moves mu_s by at most 1.5 sigma (2 % of mu_s), the scatter between two\n"
    << "#    trajectories; with no damping the two caps are the same.\n"
    << "# 4. History. Gouge's dx_t is a scalar along t that turns with the contact; LAMMPS\n"
    << "#    projects a 3-vector onto the tangent plane each step and rescales it (the same in\n"
    << "#    2D up to rounding). The contacts' dx_t at the start are not carried over: LAMMPS\n"
    << "#    starts every contact with none: a transient the critical state excludes.\n"
    << "# 5. Plates. Gouge couples each plate disk to its wall with a spring kn and a damper;\n"
    << "#    here the bottom plate's disks move rigidly (fix move) and the top plate is one\n"
    << "#    rigid body of mass " << g(e.top_plate_mass) << " (Gouge's wall plus its disks) under the load p0 L\n"
    << "#    spread over its disks, free in y only. Measured effect of 4 and 5, with all\n"
    << "#    the others: Gouge's and this deck's mu_s agree within 1.4 sigma (2-5 %).\n"
    << "# 6. Body viscosity, exact: two fix langevin at T = 0 give the force -gamma m v and the\n"
    << "#    torque -gamma m R^2 omega (fix langevin's torque is -(4/3) m R^2 omega / damp).\n"
    << "# 7. Integration. Both are velocity Verlet with half-step velocities in the forces;\n"
    << "#    the run is " << e.steps << " steps, chosen for shear strain " << g(e.shear_strain)
    << " at the start's gap (Gouge stops at the strain).\n";
  return h.str();
}

}  // namespace

LammpsDeck lammps_deck(const dem::SceneParameters& scene, const dem::CellState& state,
                       const std::vector<double>& contact_forces, std::int64_t steps) {
  const auto& mat = scene.material;
  const auto& c = mat.contact;
  if (mat.rolling.friction > 0)
    throw InputError("parameter", "Material/Rolling friction", g(mat.rolling.friction),
                     "0 for export-lammps (Gouge's rolling resistance, k_r = beta kt R_r^2 per pair, has no "
                     "counterpart in pair granular's rolling sds of one stiffness per type pair)");
  if (!(c.normal_damping > 0))
    throw InputError("parameter", "Material/Normal damping", g(c.normal_damping),
                     "> 0 for export-lammps (LAMMPS's tangential damping is a multiple of the normal one)");
  const dem::Particles& p = state.particles;
  const dem::Walls& w = state.walls;
  LammpsDeck deck;
  LammpsExport& e = deck.info;
  e.free_count = p.free_count;
  e.bottom_count = p.bottom_count;
  e.top_count = p.size() - p.top_begin();
  if (e.top_count < 2 || e.bottom_count < 1)
    throw InputError("parameter", "Cell/Cell length", g(scene.cell.length),
                     "a cell whose plates hold 2 disks or more (a rigid body in LAMMPS needs 2 atoms)");
  e.length = scene.cell.length;
  e.time_step = scene.integration.time_step;
  e.shear_velocity = scene.loading.shear_velocity;
  e.pressure = scene.loading.pressure;
  e.start_time = state.totals.time;
  e.start_step = state.totals.steps;
  e.bottom_wall_y = w.bottom_y;
  e.initial_gap = w.gap();
  e.rotation = mat.rotation;
  e.gouge_version = gouge::version;
  double top_y_sum = 0, top_disk_mass = 0, top_area = 0;
  for (std::size_t k = 0; k < p.size(); ++k) e.solid_area += std::numbers::pi * p.radius[k] * p.radius[k];
  for (std::size_t k = p.top_begin(); k < p.size(); ++k) {
    top_y_sum += p.mass[k] * p.y[k];
    top_disk_mass += p.mass[k];
    top_area += std::numbers::pi * p.radius[k] * p.radius[k];
  }
  e.top_wall_offset = w.top_y - top_y_sum / top_disk_mass;
  e.top_plate_mass = w.top_mass + top_disk_mass;
  double overlap_sum = 0;
  for (const double f : contact_forces) overlap_sum += std::max(0.0, f) / c.normal_stiffness;
  e.mean_overlap = contact_forces.empty() ? 0 : overlap_sum / static_cast<double>(contact_forces.size());
  const double damping = c.normal_damping * e.mean_overlap / c.mean_radius;

  // The same sampling as Gouge's shear stage (Protocol::begin_stage).
  const double strain_per_step = 2 * e.shear_velocity * e.time_step / e.initial_gap;
  e.sample_interval =
      std::max<std::int64_t>(1, std::llround(1.0 / (scene.output.samples_per_strain * strain_per_step)));
  const std::int64_t samples_per_snapshot =
      std::max<std::int64_t>(1, std::llround(scene.output.samples_per_strain / scene.output.snapshots_per_strain));
  e.snapshot_interval = e.sample_interval * samples_per_snapshot;
  e.shear_strain = scene.protocol.shear_strain;
  const auto wanted = static_cast<std::int64_t>(std::ceil(e.shear_strain / strain_per_step));
  e.steps = (wanted + e.snapshot_interval - 1) / e.snapshot_interval * e.snapshot_interval;
  if (steps > 0) {
    e.sample_interval = std::max<std::int64_t>(1, steps / 100);
    e.snapshot_interval = 50 * e.sample_interval;
    e.steps = 100 * e.sample_interval;
    e.shear_strain = static_cast<double>(e.steps) * strain_per_step;
  }

  double r_max = 0, y_lo = 1e300, y_hi = -1e300;
  for (std::size_t k = 0; k < p.size(); ++k) {
    r_max = std::max(r_max, p.radius[k]);
    y_lo = std::min(y_lo, p.y[k] - p.radius[k]);
    y_hi = std::max(y_hi, p.y[k] + p.radius[k]);
  }

  // The data file: atoms in Gouge's order (id = index + 1), so that the importer keeps
  // the order of run.h5 (free disks, bottom plate, top plate).
  std::ostringstream d;
  d << "LAMMPS data file of a Gouge packing (gouge export-lammps " << e.gouge_version << ")\n\n"
    << p.size() << " atoms\n3 atom types\n\n"
    << "0 " << g(e.length) << " xlo xhi\n"
    << g(y_lo - r_max) << " " << g(y_hi + 0.5 * e.initial_gap) << " ylo yhi\n"
    << "-0.5 0.5 zlo zhi\n\nAtoms # sphere\n\n";
  // The density column is replaced by `set ... density/disc` in the input (LAMMPS's
  // read_data makes spheres: m = 4/3 pi r^3 rho).
  for (std::size_t k = 0; k < p.size(); ++k)
    d << k + 1 << " " << lammps_type(p.kind[k]) << " " << g(2 * p.radius[k]) << " " << g(mat.density) << " "
      << g(p.x[k]) << " " << g(p.y[k]) << " 0\n";
  d << "\nVelocities\n\n";
  for (std::size_t k = 0; k < p.size(); ++k) {
    const bool free = p.kind[k] == dem::DiskKind::free;
    d << k + 1 << " " << g(free ? p.vx[k] : 0.0) << " " << g(free ? p.vy[k] : 0.0) << " 0 0 0 "
      << g(free && mat.rotation ? p.spin[k] : 0.0) << "\n";
  }
  deck.data = d.str();

  const double v0 = e.shear_velocity, gamma = mat.body_viscosity;
  const double load_per_disk = e.pressure * e.length / static_cast<double>(e.top_count);
  std::ostringstream in;
  in << header(scene, e, damping) << "\n"
     << "units lj\ndimension 2\natom_style sphere\natom_modify map array\n"
     << "boundary p fm p\ncomm_modify vel yes\n"
     << "read_data " << lammps_data_file << "\n\n"
     << "group free type 1\ngroup bottom type 2\ngroup top type 3\n"
     << "# 2D disks: m = rho pi r^2; the top plate's disks carry the plate's mass.\n"
     << "set group free density/disc " << g(mat.density) << "\n"
     << "set group bottom density/disc " << g(mat.density) << "\n"
     << "set group top density/disc " << g(e.top_plate_mass / top_area) << "\n\n"
     << "neighbor " << g(scene.integration.verlet_skin * c.mean_radius) << " bin\n"
     << "neigh_modify delay 0 every 1 check yes exclude type 2 2 exclude type 3 3 exclude type 2 3\n"
     << "pair_style granular\n"
     << "pair_coeff * * hooke " << g(c.normal_stiffness) << " " << g(damping) << " tangential linear_history "
     << g(c.tangential_stiffness) << " " << g(c.tangential_damping / c.normal_damping) << " " << g(c.friction)
     << " damping mass_velocity\n"
     << "timestep " << g(e.time_step) << "\n\n"
     << "# The load first: its vector is the gouge's force on the top plate, before the load.\n"
     << "fix load top addforce 0.0 " << g(-load_per_disk) << " 0.0\n"
     << "velocity top set " << g(v0) << " 0.0 0.0\n"
     << "velocity bottom set " << g(-v0) << " 0.0 0.0\n"
     << "fix top_plate top rigid/nve single force * off on off torque * off off off\n"
     << "fix bottom_plate bottom move linear " << g(-v0) << " 0.0 0.0\n";
  if (mat.rotation)
    in << "fix integrate free nve/sphere disc\n";
  else
    in << "# Non-rotating disks: translation only, omega stays 0.\nfix integrate free nve\n";
  if (gamma > 0) {
    if (mat.rotation)
      in << "fix drag_spin free langevin 0.0 0.0 " << g(4.0 / (3.0 * gamma)) << " 1 omega yes\n"
         << "fix drag free langevin 0.0 0.0 " << g(4.0 / gamma) << " 2\n";
    else
      in << "fix drag free langevin 0.0 0.0 " << g(1.0 / gamma) << " 2\n";
  }
  in << "fix plane all enforce2d\n\n"
     << "# The series (gouge import-lammps): interval means of the forces on the plates, and\n"
     << "# the state at each sample.\n"
     << "compute bottom_force bottom reduce sum fx fy\n"
     << "compute spin free property/atom omegaz radius\n"
     << "variable spin_energy atom 0.25*mass*c_spin[2]*c_spin[2]*c_spin[1]*c_spin[1]\n"
     << "compute rotational all reduce sum v_spin_energy\n"
     << "compute translational all ke\n"
     << "compute touching free contact/atom\n"
     << "compute contacts free reduce sum c_touching\n"
     << "variable top_y equal xcm(top,y)\n"
     << "fix forces all ave/time 1 " << e.sample_interval << " " << e.sample_interval
     << " f_load[1] f_load[2] c_bottom_force[1] file " << lammps_forces_file << " format \" %.17g\"\n"
     << "fix state all ave/time " << e.sample_interval << " 1 " << e.sample_interval
     << " v_top_y c_translational c_rotational c_contacts f_load[1] f_load[2] file " << lammps_state_file
     << " format \" %.17g\"\n\n"
     << "# Snapshots: the disks, and the contacts with their forces (p1 p2: the tangential force\n"
     << "# on the first atom; p10 p11: its position minus the second's).\n"
     << "compute pair_force all pair/local dist force p1 p2 p10 p11\n"
     << "compute pair_atoms all property/local patom1 patom2\n"
     << "dump particles all custom " << e.snapshot_interval << " " << lammps_particles_prefix
     << "*.dump id type x y xu yu vx vy omegaz radius\n"
     << "dump_modify particles sort id format float %.17g\n"
     << "dump contacts all local " << e.snapshot_interval << " " << lammps_contacts_prefix
     << "*.dump c_pair_atoms[1] c_pair_atoms[2] c_pair_force[1] c_pair_force[2] c_pair_force[3] c_pair_force[4] "
        "c_pair_force[5] c_pair_force[6]\n"
     << "dump_modify contacts format float %.17g\n\n"
     << "thermo " << e.snapshot_interval << "\n"
     << "thermo_style custom step time cpu f_load[1] f_load[2] v_top_y\n"
     << "thermo_modify norm no\n"
     << "run " << e.steps << "\n";
  deck.input = in.str();
  deck.metadata = lammps_metadata_text(e);
  return deck;
}

std::string lammps_metadata_text(const LammpsExport& e) {
  std::ostringstream m;
  m << "format = " << lammps_export_format << "\n"
    << "gouge_version = " << e.gouge_version << "\n"
    << "free_count = " << e.free_count << "\nbottom_count = " << e.bottom_count << "\ntop_count = " << e.top_count
    << "\nlength = " << g(e.length) << "\ntime_step = " << g(e.time_step)
    << "\nshear_velocity = " << g(e.shear_velocity) << "\npressure = " << g(e.pressure)
    << "\nstart_time = " << g(e.start_time) << "\nstart_step = " << e.start_step
    << "\nbottom_wall_y = " << g(e.bottom_wall_y) << "\ntop_wall_offset = " << g(e.top_wall_offset)
    << "\ninitial_gap = " << g(e.initial_gap) << "\nsolid_area = " << g(e.solid_area)
    << "\nmean_overlap = " << g(e.mean_overlap) << "\ntop_plate_mass = " << g(e.top_plate_mass)
    << "\nshear_strain = " << g(e.shear_strain) << "\nsteps = " << e.steps
    << "\nsample_interval = " << e.sample_interval << "\nsnapshot_interval = " << e.snapshot_interval
    << "\nrotation = " << (e.rotation ? 1 : 0) << "\n";
  return m.str();
}

LammpsExport parse_lammps_metadata(const std::string& text, const std::string& file) {
  std::map<std::string, std::string> kv;
  std::istringstream lines(text);
  std::string line;
  while (std::getline(lines, line)) {
    const auto eq = line.find(" = ");
    if (line.empty() || eq == std::string::npos) continue;
    kv[line.substr(0, eq)] = line.substr(eq + 3);
  }
  const auto text_of = [&](const std::string& key) {
    const auto it = kv.find(key);
    if (it == kv.end())
      throw InputError(file + ": no entry '" + key + "' (a " + lammps_metadata_file + " of gouge export-lammps)");
    return it->second;
  };
  if (const std::string f = text_of("format"); f != lammps_export_format)
    throw InputError(file + ": format is '" + f + "', expected '" + lammps_export_format + "'");
  // A whole-text number of type T in [lo, hi] (and finite).
  const auto value = [&]<class T>(const std::string& key, T lo, T hi) {
    const std::string t = text_of(key);
    T v{};
    const auto r = std::from_chars(t.data(), t.data() + t.size(), v);
    bool ok = r.ec == std::errc() && r.ptr == t.data() + t.size() && v >= lo && v <= hi;
    if constexpr (std::is_floating_point_v<T>) ok = ok && std::isfinite(v);
    if (!ok)
      throw InputError(file + ": " + key + " = '" + t + "': expected " +
                       (std::is_floating_point_v<T> ? "a finite number" : "an integer") + " in [" +
                       g(static_cast<double>(lo)) + ", " + g(static_cast<double>(hi)) + "]");
    return v;
  };
  const auto number = [&](const std::string& key, double lo) { return value(key, lo, dem::largest_scale); };
  // Counts and steps within what a scene may have (scene.hpp), so that no sum of them overflows.
  const auto integer = [&](const std::string& key, std::int64_t lo) {
    return value(key, lo, static_cast<std::int64_t>(dem::largest_stage_steps));
  };
  LammpsExport e;
  e.gouge_version = text_of("gouge_version");
  e.free_count = static_cast<std::size_t>(integer("free_count", 1));
  e.bottom_count = static_cast<std::size_t>(integer("bottom_count", 1));
  e.top_count = static_cast<std::size_t>(integer("top_count", 2));
  e.length = number("length", 0);
  e.time_step = number("time_step", 0);
  e.shear_velocity = number("shear_velocity", 0);
  e.pressure = number("pressure", 0);
  e.start_time = number("start_time", 0);
  e.start_step = integer("start_step", 0);
  e.bottom_wall_y = number("bottom_wall_y", -1e300);
  e.top_wall_offset = number("top_wall_offset", -1e300);
  e.initial_gap = number("initial_gap", 0);
  e.solid_area = number("solid_area", 0);
  e.mean_overlap = number("mean_overlap", 0);
  e.top_plate_mass = number("top_plate_mass", 0);
  e.shear_strain = number("shear_strain", 0);
  e.steps = integer("steps", 1);
  e.sample_interval = integer("sample_interval", 1);
  e.snapshot_interval = integer("snapshot_interval", 1);
  e.rotation = integer("rotation", 0) != 0;
  for (const char* positive : {"length", "time_step", "shear_velocity", "pressure", "initial_gap", "solid_area"})
    if (!(number(positive, 0) > 0))
      throw InputError(file + ": " + positive + " = " + text_of(positive) + ": expected a number > 0");
  if (e.snapshot_interval % e.sample_interval != 0)
    throw InputError(file + ": snapshot_interval = " + std::to_string(e.snapshot_interval) +
                     ": expected a multiple of sample_interval = " + std::to_string(e.sample_interval));
  return e;
}

}  // namespace gouge::io
