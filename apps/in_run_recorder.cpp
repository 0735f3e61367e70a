#include "in_run_recorder.hpp"

#include <cstdio>
#include <stdexcept>
#include <utility>

#include "homogenization/in_run_fields_hdf5.hpp"
#include "io/input_error.hpp"
#include "homogenization/profile_csv.hpp"
#ifdef GOUGE_WITH_VTK
#include "homogenization/fields_vtk.hpp"
#endif

namespace gouge::apps {

namespace fs = std::filesystem;
using namespace homogenization;

std::unique_ptr<InRunRecorder> InRunRecorder::attach(dem::Protocol& run, const fs::path* checkpoint) {
  const dem::SceneParameters& scene = run.scene();
  if (!scene.output.in_run.enabled) return nullptr;
  const InRunFieldOptions options = in_run_field_options(scene);
  const double length = scene.cell.length, density = scene.material.density;
  std::unique_ptr<InRunRecorder> r;
  if (checkpoint != nullptr && fs::exists(*checkpoint)) {
    const io::Hdf5Object file = io::open_file_read(*checkpoint);
    if (file.exists(in_run_state_group)) {
      // A state HDF5 cannot read (a dataset missing) is a corrupt checkpoint too (exit 2).
      InRunFieldState state;
      try {
        state = read_in_run_state(file.open_group(in_run_state_group));
      } catch (const io::InputError&) {
        throw;
      } catch (const std::runtime_error& e) {
        throw io::InputError("cannot resume the in-run fields from " + checkpoint->string() + ": " + e.what());
      }
      r.reset(new InRunRecorder(InRunFields(options, length, density, std::move(state))));
    } else if (run.stage() == dem::Stage::finished ||
               (run.stage() == dem::Stage::shear && run.cell().state().totals.shear_strain > options.strain_from))
      std::printf(
          "gouge dem: warning: %s holds no in-run field state (written without 'In-run fields'); the in-run fields "
          "start now, inside their window\n",
          checkpoint->c_str());
  }
  if (!r) r.reset(new InRunRecorder(InRunFields(options, length, density)));
  InRunFields* fields = &r->fields_;
  run.set_shear_observer(
      scene.output.in_run.interval, [fields](const dem::Snapshot& s) { fields->add(s); }, options.strain_from,
      options.strain_to);
  return r;
}

void InRunRecorder::write_state(const io::Hdf5Object& checkpoint_file) const {
  write_in_run_state(checkpoint_file.create_group(in_run_state_group), fields_.state());
}

bool InRunRecorder::write_fields(const fs::path& dir, const fs::path& run_file, const std::string& run_id) const {
  if (fields_.samples() == 0) return false;
  const CoarseGrainResult r = fields_.result();  // once: fields.h5, profiles.csv and the VTK files
  write_in_run_fields(dir / "fields.h5", fields_, r, fs::absolute(run_file).string(), run_id);
  write_profile_csv(dir / "profiles.csv", r.profile, r.profile_mean, r.fields);
#ifdef GOUGE_WITH_VTK
  write_vtk_series(dir, r);  // the time average only: the batches have no 2D fields
#endif
  return true;
}

}  // namespace gouge::apps
