#include "fields_hdf5.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"

namespace gouge::homogenization {
namespace {

void write_fields(const io::Hdf5Object& group, const Fields& fields, std::size_t columns, const FieldSet& selected) {
  for (std::size_t f = 0; f < field_count; ++f)
    if (selected[f]) group.write(std::string(field_table[f].name), fields[f], columns);
}

// fields.h5 read trusting nothing (DESIGN.md, "A reader trusts nothing"; layout:
// docs/data-format-cg.md): every dataset's extents are checked against the root
// attributes nx, ny, profile_bins and the window's length before it is read, coordinates
// must be finite, fields finite or NaN (NaN marks an undefined value), never Inf. A file
// that does not hold together throws io::InputError naming the file, the dataset, its
// extents or first bad element, and what was expected.
class FieldsReader {
 public:
  explicit FieldsReader(const std::string& file) : file_(file) {}

  [[noreturn]] void refuse(const std::string& item, const std::string& what) const {
    throw io::InputError(file_ + ": " + item + " " + what);
  }

  // The dataset `name` of `group` (at `path`, "/grid"), of extents `expected`.
  template <class T>
  std::vector<T> read(const io::Hdf5Object& group, const std::string& path, const std::string& name,
                      const std::vector<std::size_t>& expected, const std::string& why) const {
    if (!group.exists(name)) refuse(path + "/" + name, "is missing");
    const std::vector<std::size_t> e = group.extents(name);
    if (e != expected)
      refuse(path + "/" + name,
             "has extents " + io::extents_text(e) + ", expected " + io::extents_text(expected) + " (" + why + ")");
    return group.read<T>(name);
  }

  // A double dataset whose values must be finite, or with `nan_allowed` finite or NaN.
  std::vector<double> numbers(const io::Hdf5Object& group, const std::string& path, const std::string& name,
                              const std::vector<std::size_t>& expected, const std::string& why,
                              bool nan_allowed) const {
    std::vector<double> v = read<double>(group, path, name, expected, why);
    const std::size_t columns = expected.size() == 2 ? expected[1] : 1;
    for (std::size_t k = 0; k < v.size(); ++k) {
      if (std::isfinite(v[k]) || (nan_allowed && std::isnan(v[k]))) continue;
      const std::string index =
          columns == 1 ? std::to_string(k) : std::to_string(k / columns) + ", " + std::to_string(k % columns);
      refuse(path + "/" + name + "[" + index + "]",
             "= " + io::message_number(v[k]) +
                 (nan_allowed ? ": expected a finite number or NaN (undefined)" : ": expected a finite number"));
    }
    return v;
  }

  // The length of a one-dimensional dataset.
  std::size_t length(const io::Hdf5Object& group, const std::string& path, const std::string& name) const {
    if (!group.exists(name)) refuse(path + "/" + name, "is missing");
    const std::vector<std::size_t> e = group.extents(name);
    if (e.size() != 1) refuse(path + "/" + name, "has extents " + io::extents_text(e) + ", expected one dimension");
    return e[0];
  }

  double attribute(const io::Hdf5Object& group, const std::string& path, const std::string& name, bool positive) const {
    if (!group.has_attribute(name)) refuse(path + "@" + name, "is missing");
    const double v = group.attribute_double(name);
    if (!std::isfinite(v) || (positive && !(v > 0)))
      refuse(path + "@" + name, "= " + io::message_number(v) +
                                    (positive ? ": expected a finite number > 0" : ": expected a finite number"));
    return v;
  }

  std::int64_t integer(const io::Hdf5Object& group, const std::string& path, const std::string& name, std::int64_t lo,
                       std::int64_t hi) const {
    if (!group.has_attribute(name)) refuse(path + "@" + name, "is missing");
    const std::int64_t v = group.attribute_int(name);
    if (v < lo || v > hi)
      refuse(path + "@" + name, "= " + std::to_string(v) + ": expected an integer in [" + std::to_string(lo) + ", " +
                                    std::to_string(hi) + "]");
    return v;
  }

  // The selected fields of `group`, each of extents `expected` (finite or NaN).
  Fields fields(const io::Hdf5Object& group, const std::string& path, const std::vector<std::size_t>& expected,
                const std::string& why, const FieldSet& selected) const {
    Fields out;
    for (std::size_t f = 0; f < field_count; ++f) {
      if (!selected[f]) continue;
      const std::string name(field_table[f].name);
      if (!group.exists(name))
        throw io::InputError(file_ + " has no field '" + name + "' in " + path +
                             ": it was written by another version of gouge cg, or is not a fields file");
      out[f] = numbers(group, path, name, expected, why, true);
    }
    return out;
  }

 private:
  const std::string& file_;
};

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

namespace {

FieldsFile read_checked(const std::filesystem::path& path, bool with_snapshots) {
  const std::string name = path.string();
  const FieldsReader r(name);
  const io::Hdf5Object file = io::open_file_read(path);
  if (!file.has_attribute("format"))
    throw io::InputError(name + " is not a Gouge fields file (no root attribute format = 'gouge-cg-fields 1')");
  if (const std::string format = file.attribute_string("format"); format != "gouge-cg-fields 1")
    throw io::InputError(name + ": format is '" + format +
                         "', expected 'gouge-cg-fields 1' (a fields file of gouge cg)");
  FieldsFile f;
  for (const char* a : {"source", "options", "kernel"})
    if (!file.has_attribute(a)) r.refuse(std::string("@") + a, "is missing");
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
  try {
    parse_kernel_type(f.kernel);
  } catch (const std::invalid_argument&) {
    r.refuse("@kernel", "= '" + f.kernel + "': expected gaussian, lucy or heaviside");
  }
  f.width = r.attribute(file, "", "width", true);
  f.gaussian_cutoff = r.attribute(file, "", "gaussian_cutoff", true);
  f.support_2d = r.attribute(file, "", "support_2d", true);
  f.support_1d = r.attribute(file, "", "support_1d", true);
  f.density = r.attribute(file, "", "density", true);
  f.mean_radius = r.attribute(file, "", "mean_radius", true);
  const double length = r.attribute(file, "", "cell_length", true);
  const double y_lo = r.attribute(file, "", "y_lo", false), y_hi = r.attribute(file, "", "y_hi", false);
  if (!(y_hi > y_lo) || !std::isfinite(y_hi - y_lo))
    r.refuse("@y_hi", "= " + io::message_number(y_hi) + ": expected above @y_lo = " + io::message_number(y_lo) +
                          " by a finite height");
  // The ranges of gouge cg --grid and --profile-bins, checked before they are cast.
  const auto nx = static_cast<int>(r.integer(file, "", "nx", 1, 4096));
  const auto ny = static_cast<int>(r.integer(file, "", "ny", 1, 4096));
  const auto bins = static_cast<int>(r.integer(file, "", "profile_bins", 1, 100000));
  f.grid = Grid2D{length, y_lo, y_hi, nx, ny};
  f.profile = Profile{length, y_lo, y_hi, bins};
  const std::size_t unx = static_cast<std::size_t>(nx), uny = static_cast<std::size_t>(ny);
  const std::size_t ubins = static_cast<std::size_t>(bins);
  // A grid of one column is written as a one-dimensional dataset.
  const std::vector<std::size_t> grid_extents =
      nx > 1 ? std::vector<std::size_t>{uny, unx} : std::vector<std::size_t>{uny};
  const std::string grid_why = "ny x nx of the root attributes, " + std::to_string(ny) + " x " + std::to_string(nx);
  const std::string bins_why = "the root attribute profile_bins, " + std::to_string(bins);

  if (!file.exists("grid")) r.refuse("/grid", "is missing");
  const io::Hdf5Object grid = file.open_group("grid");
  f.x = r.numbers(grid, "/grid", "x", {unx}, "the root attribute nx, " + std::to_string(nx), false);
  f.y = r.numbers(grid, "/grid", "y", {uny}, "the root attribute ny, " + std::to_string(ny), false);

  if (!file.exists("window")) r.refuse("/window", "is missing");
  const io::Hdf5Object window = file.open_group("window");
  const std::size_t w = r.length(window, "/window", "source_index");
  if (w == 0) r.refuse("/window/source_index", "is empty: expected the window's snapshots, at least one");
  const std::string window_why = "one per snapshot of /window/source_index, " + std::to_string(w);
  const auto index = r.read<std::int64_t>(window, "/window", "source_index", {w}, window_why);
  const auto step = r.read<std::int64_t>(window, "/window", "step", {w}, window_why);
  const auto time = r.numbers(window, "/window", "time", {w}, window_why, false);
  const auto strain = r.numbers(window, "/window", "shear_strain", {w}, window_why, false);
  for (std::size_t k = 0; k < w; ++k) {
    if (index[k] < 0)
      r.refuse("/window/source_index[" + std::to_string(k) + "]", "= " + std::to_string(index[k]) + ": expected >= 0");
    f.window.push_back(
        SnapshotInfo{static_cast<std::size_t>(index[k]), static_cast<long long>(step[k]), time[k], strain[k], 0});
  }

  if (!file.exists("mean")) r.refuse("/mean", "is missing");
  f.grid_mean = r.fields(file.open_group("mean"), "/mean", grid_extents, grid_why, f.fields);
  if (!file.exists("profile")) r.refuse("/profile", "is missing");
  const io::Hdf5Object profile = file.open_group("profile");
  f.profile_y = r.numbers(profile, "/profile", "y", {ubins}, bins_why, false);
  f.profile_mean = r.fields(profile, "/profile", {ubins}, bins_why, f.fields);
  if (file.exists("profile_error")) {
    const io::Hdf5Object error = file.open_group("profile_error");
    ProfileNoise& noise = f.profile_noise;
    noise.fields = f.fields;
    noise.standard_error = r.fields(error, "/profile_error", {ubins}, bins_why, f.fields);
    const std::string per_field = "one per field of the field table, " + std::to_string(field_count);
    const std::vector<double> tau =
        r.numbers(error, "/profile_error", "correlation_time", {field_count}, per_field, true);
    std::copy(tau.begin(), tau.end(), noise.correlation_time.begin());
    constexpr std::int64_t most = std::int64_t{1} << 52;
    noise.snapshots = static_cast<std::size_t>(r.integer(error, "/profile_error", "snapshots", 0, most));
    const std::vector<std::int64_t> blocks =
        r.read<std::int64_t>(error, "/profile_error", "block_length", {field_count}, per_field);
    for (std::size_t k = 0; k < field_count; ++k) {
      if (blocks[k] < 0)
        r.refuse("/profile_error/block_length[" + std::to_string(k) + "]",
                 "= " + std::to_string(blocks[k]) + ": expected >= 0 snapshots");
      noise.block_length[k] = static_cast<std::size_t>(blocks[k]);
    }
    noise.replicates = static_cast<std::size_t>(r.integer(error, "/profile_error", "replicates", 0, most));
    if (!error.has_attribute("seed")) r.refuse("/profile_error@seed", "is missing");
    noise.seed = static_cast<std::uint64_t>(error.attribute_int("seed"));
    if (error.has_attribute("method")) noise.method = error.attribute_string("method");
    f.has_profile_noise = true;
  }
  if (with_snapshots && file.exists("snapshots")) {
    const io::Hdf5Object snapshots = file.open_group("snapshots");
    const std::vector<std::string> children = snapshots.children();
    if (children.size() != w)
      r.refuse("/snapshots", "has " + std::to_string(children.size()) + " groups: expected one per snapshot of " +
                                 "/window/source_index, " + std::to_string(w));
    for (const std::string& child : children) {
      const std::string where = "/snapshots/" + child;
      const io::Hdf5Object g = snapshots.open_group(child);
      // A group with the profile alone (in-run batches) leaves grid_snapshots empty.
      bool grid_fields = false;
      for (std::size_t k = 0; k < field_count && !grid_fields; ++k)
        grid_fields = f.fields[k] && g.exists(std::string(field_table[k].name));
      if (grid_fields) f.grid_snapshots.push_back(r.fields(g, where, grid_extents, grid_why, f.fields));
      if (!g.exists("profile")) r.refuse(where + "/profile", "is missing");
      f.profile_snapshots.push_back(r.fields(g.open_group("profile"), where + "/profile", {ubins}, bins_why, f.fields));
    }
    if (!f.grid_snapshots.empty() && f.grid_snapshots.size() != w)
      r.refuse("/snapshots", "holds 2D fields in " + std::to_string(f.grid_snapshots.size()) +
                                 " of its groups: expected in all " + std::to_string(w) + " or none");
  }
  return f;
}

}  // namespace

FieldsFile read_fields_file(const std::filesystem::path& path, bool with_snapshots) {
  if (!std::filesystem::exists(path)) throw io::InputError("no such file: " + path.string());
  // Whatever HDF5 cannot read in it (not an HDF5 file, an attribute of another type)
  // makes the file bad input too.
  try {
    return read_checked(path, with_snapshots);
  } catch (const io::InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw io::InputError(path.string() + " cannot be read as a Gouge fields file: " + e.what());
  }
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
