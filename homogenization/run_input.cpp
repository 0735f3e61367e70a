#include "run_input.hpp"

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"
#include "dem/io/run_file.hpp"

namespace gouge::homogenization {
namespace {

// An attribute of /timeseries or /summary that must be a finite number above `lo`.
double positive_attribute(const io::Hdf5Object& g, const std::string& where, const std::string& name,
                          const std::string& file) {
  const double v = g.attribute_double(name);
  if (!(v > 0) || !std::isfinite(v))
    throw io::InputError(file + ": " + where + "@" + name + " = " + io::message_number(v) +
                         ": expected a finite number > 0");
  return v;
}

// What the coarse-graining assumes of the disks beyond read_snapshots' checks
// (docs/data-format.md, "/snapshots/NNNNNN"): x wrapped into [0, L), radii below L/2
// (a disk that wraps onto itself has no minimum image).
void check_against_cell(const RunInput& r, const std::string& file) {
  for (std::size_t k = 0; k < r.snapshots.size(); ++k) {
    const dem::Snapshot& s = r.snapshots[k];
    const std::string where = file + ": /snapshots/" + io::snapshot_name(k) + "/particles/";
    for (std::size_t p = 0; p < s.x.size(); ++p) {
      if (!(s.x[p] >= 0 && s.x[p] < r.cell_length))
        throw io::InputError(where + "position[" + std::to_string(p) + ", 0] = " + io::message_number(s.x[p]) +
                             ": expected x in [0, " + io::message_number(r.cell_length) +
                             ") (wrapped into the cell, L = " + "/timeseries@cell_length)");
      if (!(s.radius[p] < 0.5 * r.cell_length))
        throw io::InputError(where + "radius[" + std::to_string(p) + "] = " + io::message_number(s.radius[p]) +
                             ": expected below half the cell length, " + io::message_number(0.5 * r.cell_length));
    }
  }
}

RunInput read_checked(const std::filesystem::path& run_file, bool contacts) {
  RunInput r;
  r.path = run_file;
  const std::string name = run_file.string();
  {
    const io::Hdf5Object file = io::open_file_read(run_file);
    if (!file.has_attribute("format"))
      throw io::InputError(name +
                           " is not a Gouge DEM run file (no root attribute format; expected 'gouge-dem-run 1')");
    if (const std::string format = file.attribute_string("format"); format != "gouge-dem-run 1")
      throw io::InputError(name + ": format is '" + format + "', expected 'gouge-dem-run 1' (a run file of gouge dem)");
    if (!file.exists("timeseries") || !file.open_group("timeseries").has_attribute("cell_length"))
      throw io::InputError(name + " is not a Gouge DEM run file (no /timeseries@cell_length)");
    const io::Hdf5Object ts = file.open_group("timeseries");
    r.cell_length = positive_attribute(ts, "/timeseries", "cell_length", name);
    r.run_id = io::run_id_of(file);
    if (ts.has_attribute("pressure")) r.pressure = ts.attribute_double("pressure");
    if (ts.has_attribute("shear_velocity")) r.shear_velocity = ts.attribute_double("shear_velocity");
    r.density_recorded = ts.has_attribute("density");
    if (r.density_recorded) r.density = positive_attribute(ts, "/timeseries", "density", name);
    if (file.exists("summary")) {
      const io::Hdf5Object s = file.open_group("summary");
      if (s.has_attribute("critical_state_samples") && s.attribute_int("critical_state_samples") > 0 &&
          s.has_attribute("critical_state_start_strain")) {
        r.critical_state_start_strain = s.attribute_double("critical_state_start_strain");
        if (!std::isfinite(r.critical_state_start_strain))
          throw io::InputError(name + ": /summary@critical_state_start_strain = " +
                               io::message_number(r.critical_state_start_strain) + ": expected a finite number");
      }
    }
  }
  r.contacts_read = contacts;
  r.snapshots = io::read_snapshots(run_file, INT64_MAX, contacts ? io::SnapshotParts::all : io::SnapshotParts::disks);
  if (r.snapshots.empty())
    throw io::InputError(name +
                         " has no snapshots (/snapshots is missing or empty): run gouge dem "
                         "with 'Output/Snapshots per unit strain' > 0");
  check_against_cell(r, name);
  return r;
}

}  // namespace

RunInput read_run_input(const std::filesystem::path& run_file, bool contacts) {
  // Whatever HDF5 cannot read in it (not an HDF5 file, an attribute of another type)
  // makes the file bad input too (exit 2).
  try {
    return read_checked(run_file, contacts);
  } catch (const io::InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw io::InputError(run_file.string() + " cannot be read as a Gouge DEM run file: " + e.what());
  }
}

}  // namespace gouge::homogenization
