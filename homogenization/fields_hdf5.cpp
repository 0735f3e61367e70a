#include "fields_hdf5.hpp"

#include <cstdio>

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"

namespace gouge::homogenization {
namespace {

void write_fields(const io::Hdf5Object& group, const Fields& fields, std::size_t columns, const FieldSet& selected) {
  for (std::size_t f = 0; f < field_count; ++f)
    if (selected[f]) group.write(std::string(field_table[f].name), fields[f], columns);
}

Fields read_fields(const io::Hdf5Object& group, std::size_t size, const std::string& file, const FieldSet& selected) {
  Fields out;
  for (std::size_t f = 0; f < field_count; ++f) {
    if (!selected[f]) continue;
    const std::string name(field_table[f].name);
    if (!group.exists(name))
      throw io::InputError(file + " has no field '" + name + "' in " + group.where() +
                           ": it was written by another version of gouge cg, or is not a fields file");
    out[f] = group.read<double>(name);
    if (out[f].size() != size)
      throw io::InputError(file + ": field '" + name + "' in " + group.where() + " has " +
                           std::to_string(out[f].size()) + " values, the grid " + std::to_string(size));
  }
  return out;
}

}  // namespace

void write_fields_file(const std::filesystem::path& path, const CoarseGrainResult& r, const std::string& source,
                       const std::string& run_id, const std::string& options_text) {
  io::write_hdf5_atomically(path, "gouge-cg-fields 1", [&](const io::Hdf5Object& file) {
    file.set_attribute("source", source);
    file.set_attribute(io::run_id_attribute, run_id);
    file.set_attribute("options", options_text);
    file.set_attribute("fields", field_list(r.fields));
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
    write_fields(file.create_group("mean"), r.grid_mean, columns, r.fields);
    const io::Hdf5Object profile = file.create_group("profile");
    std::vector<double> py(r.profile.size());
    for (int k = 0; k < r.profile.n; ++k) py[static_cast<std::size_t>(k)] = r.profile.y(k);
    profile.write("y", py);
    write_fields(profile, r.profile_mean, 1, r.fields);
    if (r.has_profile_noise) {
      const ProfileNoise& noise = r.profile_noise;
      const io::Hdf5Object error = file.create_group("profile_error");
      write_fields(error, noise.standard_error, 1, r.fields);
      error.write("correlation_time",
                  std::vector<double>(noise.correlation_time.begin(), noise.correlation_time.end()));
      error.set_attribute("method", noise.method);
      error.set_attribute("snapshots", static_cast<std::int64_t>(noise.snapshots));
      std::vector<std::int64_t> blocks(noise.block_length.begin(), noise.block_length.end());
      error.write("block_length", blocks);
      error.set_attribute("replicates", static_cast<std::int64_t>(noise.replicates));
      error.set_attribute("seed", static_cast<std::int64_t>(noise.seed));
    }

    // The in-run fields keep the profile of each batch, not its 2D fields.
    for (std::size_t k = 0; k < r.profile_snapshots.size(); ++k) {
      char name[32];
      std::snprintf(name, sizeof name, "snapshots/%06zu", k);
      const io::Hdf5Object g = file.create_group(name);
      const SnapshotInfo& s = r.window[k];
      g.set_attribute("source_index", static_cast<std::int64_t>(s.source_index));
      g.set_attribute("step", static_cast<std::int64_t>(s.step));
      g.set_attribute("time", s.time);
      g.set_attribute("shear_strain", s.shear_strain);
      if (k < r.grid_snapshots.size()) write_fields(g, r.grid_snapshots[k], columns, r.fields);
      write_fields(g.create_group("profile"), r.profile_snapshots[k], 1, r.fields);
    }
  });
}

FieldsFile read_fields_file(const std::filesystem::path& path, bool with_snapshots) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw io::InputError("no such file: " + name);
  const io::Hdf5Object file = io::open_file_read(path);
  if (!file.has_attribute("format") || file.attribute_string("format").rfind("gouge-cg-fields", 0) != 0)
    throw io::InputError(name + " is not a Gouge fields file (no root attribute format = 'gouge-cg-fields 1')");
  FieldsFile f;
  f.source = file.attribute_string("source");
  f.run_id = io::run_id_of(file);
  f.options = file.attribute_string("options");
  // A file written before the selection was recorded holds every field.
  f.fields = all_fields();
  if (file.has_attribute("fields")) {
    try {
      f.fields = parse_field_list(file.attribute_string("fields"));
    } catch (const io::InputError& e) {
      throw io::InputError(name + ": root attribute fields: " + e.allowed());
    }
  }
  f.kernel = file.attribute_string("kernel");
  f.width = file.attribute_double("width");
  f.gaussian_cutoff = file.attribute_double("gaussian_cutoff");
  f.support_2d = file.attribute_double("support_2d");
  f.support_1d = file.attribute_double("support_1d");
  f.density = file.attribute_double("density");
  f.mean_radius = file.attribute_double("mean_radius");
  const double length = file.attribute_double("cell_length");
  const double y_lo = file.attribute_double("y_lo"), y_hi = file.attribute_double("y_hi");
  f.grid = Grid2D{length, y_lo, y_hi, static_cast<int>(file.attribute_int("nx")),
                  static_cast<int>(file.attribute_int("ny"))};
  f.profile = Profile{length, y_lo, y_hi, static_cast<int>(file.attribute_int("profile_bins"))};
  const io::Hdf5Object grid = file.open_group("grid");
  f.x = grid.read<double>("x");
  f.y = grid.read<double>("y");
  const io::Hdf5Object window = file.open_group("window");
  const auto index = window.read<std::int64_t>("source_index"), step = window.read<std::int64_t>("step");
  const auto time = window.read<double>("time"), strain = window.read<double>("shear_strain");
  for (std::size_t k = 0; k < index.size(); ++k)
    f.window.push_back(
        SnapshotInfo{static_cast<std::size_t>(index[k]), static_cast<long long>(step[k]), time[k], strain[k], 0});
  f.grid_mean = read_fields(file.open_group("mean"), f.grid.size(), name, f.fields);
  const io::Hdf5Object profile = file.open_group("profile");
  f.profile_y = profile.read<double>("y");
  f.profile_mean = read_fields(profile, f.profile.size(), name, f.fields);
  if (file.exists("profile_error")) {
    const io::Hdf5Object error = file.open_group("profile_error");
    ProfileNoise& noise = f.profile_noise;
    noise.fields = f.fields;
    noise.standard_error = read_fields(error, f.profile.size(), name, f.fields);
    const std::vector<double> tau = error.read<double>("correlation_time");
    if (tau.size() != field_count)
      throw io::InputError(name + ": /profile_error/correlation_time has " + std::to_string(tau.size()) +
                           " values, one per field (" + std::to_string(field_count) + ") expected");
    std::copy(tau.begin(), tau.end(), noise.correlation_time.begin());
    noise.snapshots = static_cast<std::size_t>(error.attribute_int("snapshots"));
    const std::vector<std::int64_t> blocks = error.read<std::int64_t>("block_length");
    if (blocks.size() != field_count) throw io::InputError(name + ": /profile_error/block_length has the wrong size");
    for (std::size_t f = 0; f < field_count; ++f) noise.block_length[f] = static_cast<std::size_t>(blocks[f]);
    noise.replicates = static_cast<std::size_t>(error.attribute_int("replicates"));
    noise.seed = static_cast<std::uint64_t>(error.attribute_int("seed"));
    if (error.has_attribute("method")) noise.method = error.attribute_string("method");
    f.has_profile_noise = true;
  }
  if (with_snapshots && file.exists("snapshots")) {
    const io::Hdf5Object snapshots = file.open_group("snapshots");
    for (const std::string& child : snapshots.children()) {
      const io::Hdf5Object g = snapshots.open_group(child);
      // A group with the profile alone (in-run batches) leaves grid_snapshots empty.
      bool grid_fields = false;
      for (std::size_t k = 0; k < field_count && !grid_fields; ++k)
        grid_fields = f.fields[k] && g.exists(std::string(field_table[k].name));
      if (grid_fields) f.grid_snapshots.push_back(read_fields(g, f.grid.size(), name, f.fields));
      f.profile_snapshots.push_back(read_fields(g.open_group("profile"), f.profile.size(), name, f.fields));
    }
  }
  return f;
}

void require_fields(const FieldsFile& file, const std::vector<Field>& needed, const std::string& path,
                    const std::string& reader) {
  FieldSet needed_set;
  for (const Field f : needed) needed_set.set(static_cast<std::size_t>(f));
  const FieldSet missing = needed_set & ~file.fields;
  if (missing.none()) return;
  throw io::InputError(path + " lacks the field" + (missing.count() > 1 ? "s " : " ") + field_list(missing) +
                       " (written by gouge cg --fields " + field_list(file.fields) + "): " + reader + " needs " +
                       field_list(needed_set) + "; rerun gouge cg with --fields " +
                       field_list(file.fields | needed_set) + " (or without --fields: all)");
}

}  // namespace gouge::homogenization
