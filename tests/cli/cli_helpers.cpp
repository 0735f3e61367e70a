#include "cli_helpers.hpp"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cstdlib>
#include <fstream>

#include "apps/dem_command.hpp"

namespace gouge::testing {

CommandResult run_dem(const std::vector<std::string>& args) {
  std::vector<std::string> storage{"dem"};
  storage.insert(storage.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& s : storage) argv.push_back(s.data());
  argv.push_back(nullptr);
  ::testing::internal::CaptureStdout();
  ::testing::internal::CaptureStderr();
  const int code = apps::dem_main(static_cast<int>(storage.size()), argv.data());
  CommandResult r{code, ::testing::internal::GetCapturedStdout(), ::testing::internal::GetCapturedStderr()};
  return r;
}

namespace {
// Test folders are removed when the test process ends; GOUGE_KEEP_TEST_OUTPUT=1 keeps
// them for inspection.
struct TestFolders {
  std::vector<std::filesystem::path> made;
  ~TestFolders() {
    if (std::getenv("GOUGE_KEEP_TEST_OUTPUT")) return;
    std::error_code ignored;
    for (const auto& d : made) std::filesystem::remove_all(d, ignored);
  }
};
TestFolders folders;
}  // namespace

std::filesystem::path fresh_directory(const std::string& name) {
  // One folder per process: CTest runs test cases in parallel processes.
  const auto dir = std::filesystem::temp_directory_path() /
                   ("gouge_test_" + name + "_" + std::to_string(static_cast<long>(::getpid())));
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  folders.made.push_back(dir);
  return dir;
}

std::filesystem::path source_dir() {
  const char* s = std::getenv("GOUGE_SOURCE_DIR");
  return s ? std::filesystem::path(s) : std::filesystem::path(".");
}

std::vector<std::string> small_cell_arguments(const std::string& snapshots_per_unit_strain) {
  return {"--set", "Cell/Number of disks=150",
          "--set", "Cell/Cell length=24",
          "--set", "Protocol/Compression time=300",
          "--set", "Protocol/Relaxation maximum time=1500",
          "--set", "Protocol/Shear strain=0.05",
          "--set", "Output/Samples per unit strain=2000",
          "--set", "Output/Snapshots per unit strain=" + snapshots_per_unit_strain,
          "--set", "Output/Progress interval=0"};
}

std::filesystem::path write_scene(const std::filesystem::path& dir, const std::string& extra) {
  const auto path = dir / "scene.prm";
  std::ifstream in(source_dir() / "examples" / "shear_cell_quick.prm");
  std::ofstream out(path);
  out << in.rdbuf() << "\n" << extra << "\n";
  return path;
}

}  // namespace gouge::testing
