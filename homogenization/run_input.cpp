#include "run_input.hpp"

#include <cstdint>
#include <sstream>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "dem/io/run_file.hpp"

namespace gouge::homogenization {

bool density_from_parameter_text(const std::string& text, double& density) {
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> sections;
  while (std::getline(in, line)) {
    const auto hash = line.find('#');
    if (hash != std::string::npos) line.resize(hash);
    std::istringstream words(line);
    std::string first;
    if (!(words >> first)) continue;
    if (first == "subsection") {
      std::string rest, word;
      while (words >> word) {
        if (!rest.empty()) rest += ' ';
        rest += word;
      }
      sections.push_back(rest);
    } else if (first == "end") {
      if (!sections.empty()) sections.pop_back();
    } else if (first == "set" && sections.size() == 1 && sections[0] == "Material") {
      const auto eq = line.find('=');
      if (eq == std::string::npos) continue;
      std::string name = line.substr(line.find("set") + 3, eq - line.find("set") - 3);
      name.erase(0, name.find_first_not_of(" \t"));
      name.erase(name.find_last_not_of(" \t") + 1);
      if (name == "Density") {
        density = std::stod(line.substr(eq + 1));
        return true;
      }
    }
  }
  return false;
}

RunInput read_run_input(const std::filesystem::path& run_file) {
  RunInput r;
  r.path = run_file;
  {
    const io::Hdf5Object file = io::open_file_read(run_file);
    if (!file.exists("timeseries") || !file.open_group("timeseries").has_attribute("cell_length"))
      throw std::runtime_error(run_file.string() + " is not a Gouge DEM run file (no /timeseries@cell_length)");
    const io::Hdf5Object ts = file.open_group("timeseries");
    r.cell_length = ts.attribute_double("cell_length");
    if (ts.has_attribute("pressure")) r.pressure = ts.attribute_double("pressure");
    if (ts.has_attribute("shear_velocity")) r.shear_velocity = ts.attribute_double("shear_velocity");
    if (file.has_attribute("parameters"))
      r.density_from_parameters = density_from_parameter_text(file.attribute_string("parameters"), r.density);
    if (file.exists("summary")) {
      const io::Hdf5Object s = file.open_group("summary");
      if (s.has_attribute("critical_state_samples") && s.attribute_int("critical_state_samples") > 0 &&
          s.has_attribute("critical_state_start_strain"))
        r.critical_state_start_strain = s.attribute_double("critical_state_start_strain");
    }
  }
  if (!(r.cell_length > 0)) throw std::runtime_error(run_file.string() + ": cell_length must be positive");
  if (!(r.density > 0)) throw std::runtime_error(run_file.string() + ": Material/Density must be positive");
  r.snapshots = io::read_snapshots(run_file, INT64_MAX);
  if (r.snapshots.empty())
    throw std::runtime_error(run_file.string() + " has no snapshots (/snapshots is missing or empty): run gouge dem "
                             "with 'Output/Snapshots per unit strain' > 0");
  return r;
}

}  // namespace gouge::homogenization
