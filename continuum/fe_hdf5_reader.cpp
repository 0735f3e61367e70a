// Reading fe.h5 back (docs/data-format-fe.md): the inverse of write_fe_file. The file is
// trusted no more than a checkpoint (DESIGN.md, "A reader trusts nothing"): the format
// and version, every load-step column of one length, every profile [steps][levels] of
// profiles/y's levels (checked before it is read), every number finite (fe.h5 marks
// nothing with NaN), counts non-negative integers before they are cast, the levels
// ascending. A file that does not hold together throws io::InputError naming the file,
// the dataset and its extents or first bad element.
#include "continuum/fe_hdf5.hpp"

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

namespace gouge::continuum {
namespace {

[[noreturn]] void refuse(const std::string& path, const std::string& item, const std::string& what) {
  throw io::InputError(path + ": " + item + " " + what);
}

// The dataset `set` of extents `expected`, every value finite.
std::vector<double> finite(const io::Hdf5Object& file, const std::string& path, const std::string& set,
                           const std::vector<std::size_t>& expected, const std::string& why) {
  if (!file.exists(set)) refuse(path, "/" + set, "is missing");
  const std::vector<std::size_t> e = file.extents(set);
  if (e != expected)
    refuse(path, "/" + set,
           "has extents " + io::extents_text(e) + ", expected " + io::extents_text(expected) + " (" + why + ")");
  std::vector<double> v = file.read<double>(set);
  const std::size_t columns = expected.size() == 2 ? expected[1] : 1;
  for (std::size_t k = 0; k < v.size(); ++k)
    if (!std::isfinite(v[k]))
      refuse(path,
             "/" + set + "[" +
                 (columns == 1 ? std::to_string(k) : std::to_string(k / columns) + ", " + std::to_string(k % columns)) +
                 "]",
             "= " + io::message_number(v[k]) + ": expected a finite number");
  return v;
}

enum class Sign { any, non_negative, positive };

// A root attribute: a finite number of the sign given.
double attribute(const io::Hdf5Object& file, const std::string& path, const std::string& name, Sign sign,
                 const char* expected) {
  if (!file.has_attribute(name)) refuse(path, "@" + name, "is missing");
  const double v = file.attribute_double(name);
  const bool signed_right = sign == Sign::any || (sign == Sign::positive ? v > 0 : v >= 0);
  if (!std::isfinite(v) || !signed_right)
    refuse(path, "@" + name, "= " + io::message_number(v) + ": expected " + expected);
  return v;
}

// A count stored as a double (step, Newton iterations, cuts): a non-negative integer an
// unsigned int holds.
unsigned int count(double v, const std::string& path, const std::string& set, std::size_t k) {
  if (!(v >= 0 && v <= std::numeric_limits<unsigned int>::max() && v == std::floor(v)))
    refuse(path, "/" + set + "[" + std::to_string(k) + "]",
           "= " + io::message_number(v) + ": expected a non-negative integer below 2^32");
  return static_cast<unsigned int>(v);
}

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

FeFileContent read_checked(const std::string& path) {
  const io::Hdf5Object file = io::open_file_read(path);
  const std::string format = file.has_attribute("format") ? file.attribute_string("format") : "";
  if (format != "gouge-fe")
    throw io::InputError(path + ": format is '" + format + "', expected 'gouge-fe' (not a gouge-fe file of gouge fe)");
  if (const double version = attribute(file, path, "version", Sign::any, "1"); version != 1.0)
    throw io::InputError(path + ": fe.h5 version " + io::message_number(version) + ", this code reads version 1");

  FeFileContent c;
  if (!file.has_attribute("status")) refuse(path, "@status", "is missing");
  c.status = file.attribute_string("status");
  const double completed = attribute(file, path, "completed", Sign::any, "0 or 1");
  if (completed != 0.0 && completed != 1.0)
    refuse(path, "@completed", "= " + io::message_number(completed) + ": expected 0 or 1");
  c.completed = completed != 0.0;
  c.length = attribute(file, path, "length", Sign::positive, "a finite number > 0");
  c.height = attribute(file, path, "height", Sign::positive, "a finite number > 0");
  c.normal_pressure = attribute(file, path, "normal_pressure", Sign::non_negative, "a finite number >= 0");
  c.run_id = io::run_id_of(file);
  if (!file.exists("parameters")) refuse(path, "/parameters", "is missing");
  c.parameters = file.read_string("parameters");

  // Every column as long as load_steps/step.
  if (!file.exists("load_steps/step")) refuse(path, "/load_steps/step", "is missing");
  const std::vector<std::size_t> step_extents = file.extents("load_steps/step");
  if (step_extents.size() != 1)
    refuse(path, "/load_steps/step",
           "has extents " + io::extents_text(step_extents) + ", expected one value per load step");
  const std::size_t n = step_extents[0];
  const std::string per_step = "one per load step of /load_steps/step, " + std::to_string(n);
  auto column = [&](const std::string& name) { return finite(file, path, "load_steps/" + name, {n}, per_step); };
  const auto step = column("step"), time = column("time"), ux = column("top_displacement_x"),
             uy = column("top_displacement_y"), fx = column("force_x"), fy = column("force_y"),
             newton = column("newton_iterations"), cuts = column("cuts"), band = column("band_width");
  c.steps.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    auto& r = c.steps[k];
    r.step = count(step[k], path, "load_steps/step", k);
    r.time = time[k];
    r.top_displacement = ux[k];
    r.top_displacement_y = uy[k];
    r.force_x = fx[k];
    r.force_y = fy[k];
    r.newton_iterations = count(newton[k], path, "load_steps/newton_iterations", k);
    r.cuts = count(cuts[k], path, "load_steps/cuts", k);
    r.band_width = band[k];
  }

  // The writer leaves `profiles` empty when no step converged.
  if (!file.exists("profiles/y")) return c;
  const std::vector<std::size_t> y_extents = file.extents("profiles/y");
  if (y_extents.size() != 1)
    refuse(path, "/profiles/y", "has extents " + io::extents_text(y_extents) + ", expected one value per level");
  const std::size_t levels = y_extents[0];
  if (levels == 0) refuse(path, "/profiles/y", "is empty: expected the profiles' levels");
  const auto y = finite(file, path, "profiles/y", {levels}, "one value per level");
  for (std::size_t k = 1; k < levels; ++k)
    if (!(y[k] > y[k - 1]))
      refuse(path, "/profiles/y[" + std::to_string(k) + "]",
             "= " + io::message_number(y[k]) + ": expected above the level before, " + io::message_number(y[k - 1]) +
                 " (levels ascending)");
  c.profiles.assign(c.steps.size(), Profiles{});
  for (auto& p : c.profiles) p.y = y;
  // A profile of one level is written as a one-dimensional dataset.
  const std::vector<std::size_t> expected =
      levels > 1 ? std::vector<std::size_t>{n, levels} : std::vector<std::size_t>{n};
  const std::string why =
      "steps x levels: /load_steps/step, " + std::to_string(n) + ", x /profiles/y, " + std::to_string(levels);
  for (const auto& info : profile_table) {
    const std::string set = "profiles/" + std::string(info.name);
    if (info.optional && !file.exists(set)) continue;
    const std::vector<double> values = finite(file, path, set, expected, why);
    for (std::size_t k = 0; k < n; ++k)
      c.profiles[k][info.id].assign(values.begin() + static_cast<std::ptrdiff_t>(k * levels),
                                    values.begin() + static_cast<std::ptrdiff_t>((k + 1) * levels));
  }
  return c;
}

}  // namespace

FeFileContent read_fe_file(const std::string& path) {
  // Whatever HDF5 cannot read in it (not an HDF5 file, an attribute of another type)
  // makes the file bad input too.
  try {
    return read_checked(path);
  } catch (const io::InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw io::InputError(path + " cannot be read as fe.h5: " + e.what());
  }
}

std::vector<std::vector<double>> read_fe_profile(const std::string& path, const std::string& name) {
  return read_rows(io::open_file_read(path), "profiles/" + name);
}

std::vector<double> read_fe_load_steps(const std::string& path, const std::string& name) {
  return io::open_file_read(path).read<double>("load_steps/" + name);
}

std::string read_fe_status(const std::string& path) { return io::open_file_read(path).attribute_string("status"); }
}  // namespace gouge::continuum
