#include "run_input.hpp"

#include <cstdint>
#include <stdexcept>

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"
#include "dem/io/run_file.hpp"

namespace gouge::homogenization {

RunInput read_run_input(const std::filesystem::path& run_file, bool contacts) {
  RunInput r;
  r.path = run_file;
  {
    const io::Hdf5Object file = io::open_file_read(run_file);
    if (!file.exists("timeseries") || !file.open_group("timeseries").has_attribute("cell_length"))
      throw io::InputError(run_file.string() + " is not a Gouge DEM run file (no /timeseries@cell_length)");
    const io::Hdf5Object ts = file.open_group("timeseries");
    r.cell_length = ts.attribute_double("cell_length");
    r.run_id = io::run_id_of(file);
    if (ts.has_attribute("pressure")) r.pressure = ts.attribute_double("pressure");
    if (ts.has_attribute("shear_velocity")) r.shear_velocity = ts.attribute_double("shear_velocity");
    r.density_recorded = ts.has_attribute("density");
    if (r.density_recorded) r.density = ts.attribute_double("density");
    if (file.exists("summary")) {
      const io::Hdf5Object s = file.open_group("summary");
      if (s.has_attribute("critical_state_samples") && s.attribute_int("critical_state_samples") > 0 &&
          s.has_attribute("critical_state_start_strain"))
        r.critical_state_start_strain = s.attribute_double("critical_state_start_strain");
    }
  }
  if (!(r.cell_length > 0)) throw io::InputError(run_file.string() + ": /timeseries@cell_length must be positive");
  if (!(r.density > 0)) throw io::InputError(run_file.string() + ": /timeseries@density must be positive");
  r.contacts_read = contacts;
  r.snapshots = io::read_snapshots(run_file, INT64_MAX, contacts ? io::SnapshotParts::all : io::SnapshotParts::disks);
  if (r.snapshots.empty())
    throw io::InputError(run_file.string() +
                         " has no snapshots (/snapshots is missing or empty): run gouge dem "
                         "with 'Output/Snapshots per unit strain' > 0");
  return r;
}

}  // namespace gouge::homogenization
