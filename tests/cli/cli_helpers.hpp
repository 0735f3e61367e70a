#pragma once
// Running `gouge dem` in-process from a test, with its output captured.
#include <filesystem>
#include <string>
#include <vector>

namespace gouge::testing {

struct CommandResult {
  int code;
  std::string out, err;
};

// Runs dem_main with argv = {"dem", args...}.
CommandResult run_dem(const std::vector<std::string>& args);

// A fresh empty folder under the system's temporary directory.
std::filesystem::path fresh_directory(const std::string& name);

// The project's source folder (CTest passes GOUGE_SOURCE_DIR).
std::filesystem::path source_dir();

// `--set` arguments for the 150-disk cell (L = 24, shear strain 0.05) that the resume
// and extremes tests run, with this many snapshots per unit strain.
std::vector<std::string> small_cell_arguments(const std::string& snapshots_per_unit_strain);

// A small scene file for tests: the quick example with these overrides appended.
std::filesystem::path write_scene(const std::filesystem::path& dir, const std::string& extra);

}  // namespace gouge::testing
