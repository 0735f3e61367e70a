#pragma once
// Every parameter of a shear-cell scene, as plain data. The parameter file front
// end (scene_prm.cpp) declares the same entries with their ranges and documentation;
// validate() adds the checks that involve several parameters at once.
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "contact_law.hpp"
#include "rolling_resistance_law.hpp"
#include "io/input_error.hpp"

namespace gouge::dem {

// A parameter (or a combination) the scene cannot run with: the project's one input
// error (io/input_error.hpp), naming the parameter, its value and what is allowed.
using ParameterError = io::InputError;

struct CellParameters {
  int disk_count = 1600;           // free disks (the plates' disks come on top)
  double length = 80;              // L in units of R0
  double min_radius_factor = 0.5;  // radii uniform in [min, max] × R0
  double max_radius_factor = 1.5;
  double initial_solid_fraction = 0.4;  // of the loose random packing
  std::uint64_t seed = 1;
};

struct MaterialParameters {
  ContactParameters contact;            // kn, kt, γn, γt, μ, R0
  RollingResistanceParameters rolling;  // μ_r, β, η_r (rolling_resistance_law.hpp); μ_r = 0: none
  double body_viscosity = 1e-4;         // γ: force -γ m v, torque -γ m R² ω on free disks
  double density = 1.0;
  bool rotation = true;  // free disks may rotate
};

struct LoadingParameters {
  double pressure = 1e-3;        // p0; the top plate carries p0 L
  double shear_velocity = 1e-6;  // v0: top plate +v0, bottom plate -v0
  double plate_mass = 0;         // top plate's own mass; 0: the mass of its disks
};

struct IntegrationParameters {
  double time_step = 0.05;
  double verlet_skin = 0.1;  // δ, in units of R0 (docs/performance.md, "Verlet skin")
  // δ chosen at every rebuild for the least cost, within [minimum, maximum] (and within
  // what the cell's length allows); verlet_skin is then the first value. No trajectory
  // depends on δ (docs/physics.md, "Neighbour search").
  bool adaptive_skin = true;
  double minimum_skin = 0.005;
  double maximum_skin = 0.5;
  // With the adaptive skin: the few fastest free disks (rattlers) get a skin of their own
  // at each rebuild, so that they do not set the skin of all (docs/performance.md,
  // "A skin per disk"). Changes no trajectory either.
  bool skin_per_disk = true;
  // Experimental (docs/reproduction.md, "Dissipation budget"): every rebuild of the
  // Verlet list resets the tangential history of all pairs, as a code that keeps Δx_t in
  // the list without carrying it over would. Changes the trajectory and breaks the energy
  // audit; off by default.
  bool drop_history_on_rebuild = false;
};

struct ProtocolParameters {
  double compression_time = 2000;       // time under p0 before relaxation is tested
  double preparation_viscosity = 1e-4;  // body viscosity during compression and relaxation
  // Coulomb μ of the contacts during compression and relaxation; negative: the material's.
  // A frictionless preparation gives the densest packing (a peak of μ* in the shear).
  double preparation_friction = -1;
  double relaxation_kinetic_energy = 1e-10;  // per free disk, ends the relaxation
  double relaxation_max_time = 1e5;
  double shear_strain = 2.0;  // total shear strain of the shear stage
  // The elastic probe between relaxation and shear (docs/physics.md, "Elastic probe"):
  // G and M = λ + 2G of the prepared packing from small quasi-static steps. Off by default.
  bool elastic_probe = false;
  double probe_shear_strain = 3e-5;   // γ_p: the top plate is moved by γ_p × gap relative to the bottom one
  double probe_pressure_step = 0.02;  // δ: the load steps from p0 to p0 (1 + δ)
  double probe_time = 0;              // model time per ramp or hold; 0: automatic (probe_phase_time())
};

// The in-run fields (docs/homogenization.md, "In-run fields"): the kernel sums of gouge
// cg accumulated inside the shear stage every `interval` steps, written to fields.h5 at
// the end. The DEM only calls an observer at those steps (Protocol::set_shear_observer);
// the coarse-graining is homogenization's. The grid settings are cg's options (0: cg's
// automatic choice); the window is a fraction of 'Shear strain', cut in `batches`
// batches whose means give the errors.
struct InRunFieldParameters {
  bool enabled = false;
  int interval = 1000;  // steps between samples (chosen from the plate force's spectrum)
  std::string kernel = "gaussian";
  double width = 0;  // 0: mean radius of the free disks
  double gaussian_cutoff = 3;
  int nx = 0, ny = 0, profile_bins = 0;
  double start_fraction = 0.5, end_fraction = 1;  // of the shear strain
  int batches = 50;
  int grid_every = 10;  // the 2D grid takes every this many-th sample, the profile every one
};

struct OutputParameters {
  double samples_per_strain = 2000;         // time-series samples per unit shear strain
  double preparation_sample_interval = 50;  // model time between samples before shear
  double snapshots_per_strain = 10;
  bool vtk = true;
  bool contact_kinematics = true;            // rolling / dislocation / sliding decomposition
  bool dissipation_budget = false;           // the diagnostic accumulators of dissipation_budget.hpp
  double checkpoint_interval_seconds = 300;  // wall clock
  double progress_interval_seconds = 10;
  InRunFieldParameters in_run;
};

struct StabilityParameters {
  double max_overlap_fraction = 0.3;  // overlap / smaller radius that counts as unstable
  double max_speed = 0.5;             // any disk faster than this × R0 sqrt(kn/m0) is unstable
};

// The largest skin a cell of this length holds: 3 × (2 r_max + δ) <= L, so that the
// plates hold several disks and the periodic neighbour search sees each pair once.
inline double largest_skin(double length, double r_max) { return length / 3 - 2 * r_max; }

// The range every scale of a scene keeps to (docs/stability.md, "Representable
// scales"). A run multiplies a few scales together (an energy m v², a work p0 L times a
// distance, a variance the square of a stress), and within 1e±100 no such product
// leaves double precision. The entries that are scales are declared up to largest_scale.
inline constexpr double largest_scale = 1e100, smallest_scale = 1e-100;
// Steps of one stage at most: beyond, the step counters and sample intervals (int64)
// lose their meaning, and the run would outlast any machine (1e15 steps of 400 disks
// take about 300 years at 1e7 particle-steps per second).
inline constexpr double largest_stage_steps = 1e15;

struct SceneParameters {
  CellParameters cell;
  MaterialParameters material;
  LoadingParameters loading;
  IntegrationParameters integration;
  ProtocolParameters protocol;
  OutputParameters output;
  StabilityParameters stability;

  // Throws ParameterError for combinations that cannot run.
  void validate() const;
};

// What a run of the scene holds in memory at its largest, in bytes (docs/stability.md,
// "Memory"): the disks' state and neighbour list, the snapshots kept for run.h5 (twice:
// in memory and in the file's image), the time series, and the in-run fields' grid.
struct MemoryEstimate {
  double disks = 0, plate_disks = 0;  // free and plate disks, and the plates' alone
  double state_bytes = 0, series_bytes = 0, field_bytes = 0;
  double stage_snapshot_bytes = 0;  // the snapshots at the ends of the stages
  double snapshot_bytes = 0;        // those of 'Snapshots per unit strain'
  double total() const;
  // The entry that the largest part grows with, and that part's name.
  std::string parameter() const;
  std::string describe() const;  // "12.3 GiB (disks 0.2, snapshots 12.0, ...)"
};
MemoryEstimate estimate_memory(const SceneParameters& scene);

// Refuses (ParameterError naming the entry the largest part grows with) a scene whose
// estimate exceeds `available_bytes`, the machine's memory.
void check_memory(const SceneParameters& scene, double available_bytes);

// The duration t_n = π sqrt(m0 / (2 kn)) of a contact between two mean disks.
double contact_duration(const SceneParameters& scene);

// The model time of one phase (ramp or hold) of the elastic probe: the scene's 'Probe
// time', or with 0 automatically probe_contact_durations contact durations
// (docs/physics.md, "Elastic probe").
inline constexpr double probe_contact_durations = 400;
double probe_phase_time(const SceneParameters& scene);

}  // namespace gouge::dem
