#pragma once
// A LAMMPS deck of a Gouge scene (docs/lammps.md): the packing Gouge prepared, at the
// start of the shear stage, as a data file; the paper's contact law mapped onto the
// GRANULAR package of LAMMPS 29 Sep 2021 (Debian's 20220106); and the shear stage as an
// input script whose dumps `gouge import-lammps` turns into a run.h5. Plain text from
// plain data: the command writes the files.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "dem/scene.hpp"
#include "dem/shear_cell.hpp"

namespace gouge::io {

// The names of the files in an export folder, shared by the writer and the importer.
inline constexpr const char* lammps_data_file = "data.gouge";
inline constexpr const char* lammps_input_file = "in.gouge";
inline constexpr const char* lammps_metadata_file = "gouge_export.txt";
inline constexpr const char* lammps_scene_file = "scene.prm";
inline constexpr const char* lammps_forces_file = "series_forces.txt";
inline constexpr const char* lammps_state_file = "series_state.txt";
inline constexpr const char* lammps_particles_prefix = "particles.";  // particles.<step>.dump
inline constexpr const char* lammps_contacts_prefix = "contacts.";    // contacts.<step>.dump
inline constexpr const char* lammps_export_format = "gouge-lammps-export 1";

// What the importer needs of the export, beyond the scene: written as `key = value`
// lines to gouge_export.txt and read back by read_lammps_export().
struct LammpsExport {
  std::size_t free_count = 0, bottom_count = 0, top_count = 0;
  double length = 0;                   // L
  double time_step = 0;                // dt
  double shear_velocity = 0;           // v0
  double pressure = 0;                 // p0
  double start_time = 0;               // Gouge's model time at the start of the shear stage
  std::int64_t start_step = 0;         // and its step count
  double bottom_wall_y = 0;            // the bottom wall (fixed)
  double top_wall_offset = 0;          // top wall − centre of mass of the top plate's disks
  double initial_gap = 0;              // top wall − bottom wall at the start
  double solid_area = 0;               // Σ π r² of every disk (the void ratio's A_d)
  double mean_overlap = 0;             // ⟨Δx_n⟩ over the contacts at the start (the damping's δ0)
  double top_plate_mass = 0;           // the rigid top plate's mass in LAMMPS: wall + its disks
  double shear_strain = 0;             // the strain the steps were chosen for
  std::int64_t steps = 0;              // of the LAMMPS run
  std::int64_t sample_interval = 0;    // steps per row of the series files
  std::int64_t snapshot_interval = 0;  // steps per dump (a multiple of sample_interval)
  bool rotation = true;
  std::string gouge_version;
};

struct LammpsDeck {
  LammpsExport info;
  std::string data;      // data.gouge
  std::string input;     // in.gouge
  std::string metadata;  // gouge_export.txt
};

// The deck of `scene` from `state`, the cell at the start of its shear stage (Protocol at
// Stage::shear); `contact_forces` are f_n of the contacts then (for the
// mean overlap of the damping map). Throws InputError naming the parameter for what the
// deck cannot express (rolling resistance).
// `steps` > 0 runs that many steps instead (rounded to 100 samples, dumps at the start,
// the middle and the end): a fixed amount of work for timing.
LammpsDeck lammps_deck(const dem::SceneParameters& scene, const dem::CellState& state,
                       const std::vector<double>& contact_forces, std::int64_t steps = 0);

std::string lammps_metadata_text(const LammpsExport& e);
// Parses gouge_export.txt; throws InputError naming the file, the key and the value.
LammpsExport parse_lammps_metadata(const std::string& text, const std::string& file);

}  // namespace gouge::io
