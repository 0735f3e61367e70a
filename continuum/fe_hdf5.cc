#include "continuum/fe_hdf5.hpp"

#include "io/hdf5_file.hpp"

namespace gouge::continuum
{
void write_fe_file(const std::string &path, const FeFileContent &c)
{
  // A temporary file renamed over fe.h5: a run killed while writing keeps the
  // last complete file.
  io::write_atomically(path, [&](const std::filesystem::path &temporary) {
    const io::Hdf5Object file = io::create_file(temporary);
    file.set_attribute("format", std::string("gouge-fe"));
    file.set_attribute("version", 1.0);
    file.set_attribute("status", c.status);
    file.set_attribute("completed", c.completed ? 1.0 : 0.0);
    file.set_attribute("length", c.length);
    file.set_attribute("height", c.height);
    file.set_attribute("normal_pressure", c.normal_pressure);
    file.write_string("parameters", c.parameters);

    const io::Hdf5Object steps  = file.create_group("load_steps");
    auto                 column = [&](const std::string &name, auto get) {
      std::vector<double> v;
      for (const auto &r : c.steps)
        v.push_back(get(r));
      steps.write(name, v);
    };
    column("step", [](const LoadStepRecord &r) { return double(r.step); });
    column("time", [](const LoadStepRecord &r) { return r.time; });
    column("top_displacement_x", [](const LoadStepRecord &r) { return r.top_displacement; });
    column("top_displacement_y", [](const LoadStepRecord &r) { return r.top_displacement_y; });
    column("force_x", [](const LoadStepRecord &r) { return r.force_x; });
    column("force_y", [](const LoadStepRecord &r) { return r.force_y; });
    column("friction", [](const LoadStepRecord &r) { return r.force_y != 0.0 ? -r.force_x / r.force_y : 0.0; });
    column("newton_iterations", [](const LoadStepRecord &r) { return double(r.newton_iterations); });
    column("cuts", [](const LoadStepRecord &r) { return double(r.cuts); });
    column("band_width", [](const LoadStepRecord &r) { return r.band_width; });

    const io::Hdf5Object profiles = file.create_group("profiles");
    if (!c.profiles.empty())
      {
        const auto &first = c.profiles.front();
        profiles.write("y", first.y);
        for (std::size_t f = 0; f < first.fields.size(); ++f)
          {
            // One row per step: [n_steps][n_y].
            std::vector<double> table;
            table.reserve(c.profiles.size() * first.y.size());
            for (const auto &p : c.profiles)
              table.insert(table.end(), p.fields[f].second.begin(), p.fields[f].second.end());
            profiles.write(first.fields[f].first, table, first.y.size());
          }
      }
  });
}

std::vector<std::vector<double>> read_fe_profile(const std::string &path, const std::string &name)
{
  const io::Hdf5Object file   = io::open_file_read(path);
  const std::string    set    = "profiles/" + name;
  const auto           values = file.read<double>(set);
  const auto           dims   = file.extents(set);
  const std::size_t    ny     = dims.size() == 2 ? dims[1] : 1;
  std::vector<std::vector<double>> table(ny > 0 ? values.size() / ny : 0);
  for (std::size_t i = 0; i < table.size(); ++i)
    table[i].assign(values.begin() + i * ny, values.begin() + (i + 1) * ny);
  return table;
}

std::vector<double> read_fe_load_steps(const std::string &path, const std::string &name)
{
  return io::open_file_read(path).read<double>("load_steps/" + name);
}

std::string read_fe_status(const std::string &path)
{
  return io::open_file_read(path).attribute_string("status");
}
} // namespace gouge::continuum
