#include "fields_hdf5.hpp"

#include <cstdio>

#include "io/hdf5_file.hpp"

namespace gouge::homogenization {
namespace {

void write_fields(const io::Hdf5Object& group, const Fields& fields, std::size_t columns) {
  for (std::size_t f = 0; f < field_count; ++f) group.write(std::string(field_table[f].name), fields[f], columns);
}

}  // namespace

void write_fields_file(const std::filesystem::path& path, const CoarseGrainResult& r, const std::string& source,
                       const std::string& options_text) {
  io::write_atomically(path, [&](const std::filesystem::path& tmp) {
    const io::Hdf5Object file = io::create_file(tmp);
    file.set_attribute("format", std::string("gouge-cg-fields 1"));
    file.set_attribute("source", source);
    file.set_attribute("options", options_text);
    file.set_attribute("kernel", std::string(kernel_name(r.kernel.type())));
    file.set_attribute("width", r.kernel.width());
    file.set_attribute("gaussian_cutoff", r.kernel.gaussian_cutoff());
    file.set_attribute("support_2d", r.kernel.support_2d());
    file.set_attribute("support_1d", r.kernel.support_1d());
    file.set_attribute("cell_length", r.grid.length);
    file.set_attribute("y_lo", r.grid.y_lo);
    file.set_attribute("y_hi", r.grid.y_hi);
    file.set_attribute("nx", static_cast<std::int64_t>(r.grid.nx));
    file.set_attribute("ny", static_cast<std::int64_t>(r.grid.ny));
    file.set_attribute("profile_bins", static_cast<std::int64_t>(r.profile.n));
    file.set_attribute("density", r.density);
    file.set_attribute("mean_radius", r.mean_radius);
    file.set_attribute("stress_sign", std::string("compression positive; sigma_ij: i face normal, j force"));
    file.set_attribute("rotation_sign", std::string("counter-clockwise positive"));

    const io::Hdf5Object grid = file.create_group("grid");
    std::vector<double> x(static_cast<std::size_t>(r.grid.nx)), y(static_cast<std::size_t>(r.grid.ny));
    for (int i = 0; i < r.grid.nx; ++i) x[static_cast<std::size_t>(i)] = r.grid.x(i);
    for (int i = 0; i < r.grid.ny; ++i) y[static_cast<std::size_t>(i)] = r.grid.y(i);
    grid.write("x", x);
    grid.write("y", y);

    const io::Hdf5Object window = file.create_group("window");
    std::vector<std::int64_t> index, step;
    std::vector<double> time, strain;
    for (const SnapshotInfo& s : r.window) {
      index.push_back(static_cast<std::int64_t>(s.source_index));
      step.push_back(s.step);
      time.push_back(s.time);
      strain.push_back(s.shear_strain);
    }
    window.write("source_index", index);
    window.write("step", step);
    window.write("time", time);
    window.write("shear_strain", strain);

    const std::size_t columns = static_cast<std::size_t>(r.grid.nx);
    write_fields(file.create_group("mean"), r.grid_mean, columns);
    const io::Hdf5Object profile = file.create_group("profile");
    std::vector<double> py(r.profile.size());
    for (int k = 0; k < r.profile.n; ++k) py[static_cast<std::size_t>(k)] = r.profile.y(k);
    profile.write("y", py);
    write_fields(profile, r.profile_mean, 1);

    for (std::size_t k = 0; k < r.grid_snapshots.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "snapshots/%06zu", k);
      const io::Hdf5Object g = file.create_group(name);
      const SnapshotInfo& s = r.window[k];
      g.set_attribute("source_index", static_cast<std::int64_t>(s.source_index));
      g.set_attribute("step", static_cast<std::int64_t>(s.step));
      g.set_attribute("time", s.time);
      g.set_attribute("shear_strain", s.shear_strain);
      write_fields(g, r.grid_snapshots[k], columns);
      write_fields(g.create_group("profile"), r.profile_snapshots[k], 1);
    }
  });
}

}  // namespace gouge::homogenization
