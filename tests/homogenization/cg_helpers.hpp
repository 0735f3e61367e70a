#pragma once
// Synthetic snapshots and a shared small DEM run for the coarse-graining tests.
#include <filesystem>
#include <string>
#include <vector>

#include "dem/snapshot.hpp"

namespace gouge::testing {

// A random sequential packing of `disks` free disks (radii uniform in [0.25, 0.75]) in
// [0, L) × [0, height], no overlap, at rest, no contacts.
dem::Snapshot random_packing(double length, double height, int disks, unsigned seed);

// Equal disks of radius R on a triangular lattice, touching (spacing 2R), rows from
// y = R up to `height`, periodic in x (L a multiple of 2R), at rest, no contacts.
dem::Snapshot triangular_lattice(double length, double height, double radius);

// Adds contacts for pairs closer than factor (R_i + R_j), with the given forces.
void add_neighbour_contacts(dem::Snapshot& s, double length, double factor, double normal_force,
                            double tangential_force);

// A run file with the layout of docs/data-format.md holding these snapshots (no summary),
// with /timeseries@density when `density` > 0 (without: a file older than that attribute).
void write_minimal_run_file(const std::filesystem::path& path, const std::vector<dem::Snapshot>& snapshots,
                            double length, const std::string& parameters, double density = 0);

// The shared DEM run: 400 disks, L = 40, the quick scene, shear strain 0.6, 40 snapshots
// per unit strain. Made once per build (about 15 s), then reused.
struct SharedRun {
  std::filesystem::path file;
  double pressure, shear_velocity, friction;
};
const SharedRun& shared_run();

std::filesystem::path fresh_directory(const std::string& name);

struct CommandResult {
  int code;
  std::string out, err;
};
CommandResult run_cg(const std::vector<std::string>& args);

}  // namespace gouge::testing
