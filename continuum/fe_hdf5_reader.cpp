// Reading fe.h5 back (docs/data-format-fe.md): the inverse of write_fe_file.
#include "continuum/fe_hdf5.hpp"

#include "io/hdf5_file.hpp"
#include "io/run_identity.hpp"

#include <stdexcept>

namespace gouge::continuum {
namespace {
// Rows of an [n_steps][n_y] dataset.
std::vector<std::vector<double>> read_rows(const io::Hdf5Object& file, const std::string& set) {
  const auto values = file.read<double>(set);
  const auto dims = file.extents(set);
  const std::size_t ny = dims.size() == 2 ? dims[1] : 1;
  std::vector<std::vector<double>> table(ny > 0 ? values.size() / ny : 0);
  for (std::size_t i = 0; i < table.size(); ++i)
    table[i].assign(values.begin() + i * ny, values.begin() + (i + 1) * ny);
  return table;
}
}  // namespace

FeFileContent read_fe_file(const std::string& path) {
  const io::Hdf5Object file = io::open_file_read(path);
  if (!file.has_attribute("format") || file.attribute_string("format") != "gouge-fe")
    throw std::runtime_error("'" + path + "' is not a gouge-fe file (root attribute 'format')");
  if (const double version = file.attribute_double("version"); version != 1.0)
    throw std::runtime_error("'" + path + "': fe.h5 version " + std::to_string(version) +
                             ", this code reads version 1");

  FeFileContent c;
  c.status = file.attribute_string("status");
  c.completed = file.attribute_double("completed") != 0.0;
  c.length = file.attribute_double("length");
  c.height = file.attribute_double("height");
  c.normal_pressure = file.attribute_double("normal_pressure");
  c.run_id = io::run_id_of(file);
  c.parameters = file.read_string("parameters");

  auto column = [&](const std::string& name) { return file.read<double>("load_steps/" + name); };
  const auto step = column("step"), time = column("time"), ux = column("top_displacement_x"),
             uy = column("top_displacement_y"), fx = column("force_x"), fy = column("force_y"),
             newton = column("newton_iterations"), cuts = column("cuts"), band = column("band_width");
  c.steps.resize(step.size());
  for (std::size_t k = 0; k < step.size(); ++k) {
    auto& r = c.steps[k];
    r.step = static_cast<unsigned int>(step.at(k));
    r.time = time.at(k);
    r.top_displacement = ux.at(k);
    r.top_displacement_y = uy.at(k);
    r.force_x = fx.at(k);
    r.force_y = fy.at(k);
    r.newton_iterations = static_cast<unsigned int>(newton.at(k));
    r.cuts = static_cast<unsigned int>(cuts.at(k));
    r.band_width = band.at(k);
  }

  // The writer leaves `profiles` empty when no step converged.
  if (!file.exists("profiles/y")) return c;
  const auto y = file.read<double>("profiles/y");
  c.profiles.assign(c.steps.size(), Profiles{});
  for (auto& p : c.profiles) p.y = y;
  for (const auto& info : profile_table) {
    const std::string set = "profiles/" + std::string(info.name);
    if (!file.exists(set))
      throw std::runtime_error("'" + path + "': profile '" + std::string(info.name) + "' is missing");
    auto rows = read_rows(file, set);
    if (rows.size() != c.steps.size())
      throw std::runtime_error("'" + path + "': profile '" + std::string(info.name) + "' has " +
                               std::to_string(rows.size()) + " steps, the load-step table " +
                               std::to_string(c.steps.size()));
    for (std::size_t k = 0; k < rows.size(); ++k) c.profiles[k][info.id] = std::move(rows[k]);
  }
  return c;
}

std::vector<std::vector<double>> read_fe_profile(const std::string& path, const std::string& name) {
  return read_rows(io::open_file_read(path), "profiles/" + name);
}

std::vector<double> read_fe_load_steps(const std::string& path, const std::string& name) {
  return io::open_file_read(path).read<double>("load_steps/" + name);
}

std::string read_fe_status(const std::string& path) { return io::open_file_read(path).attribute_string("status"); }
}  // namespace gouge::continuum
