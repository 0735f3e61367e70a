#pragma once
// The in-run fields of `gouge dem` (docs/homogenization.md, "In-run fields"): the glue
// between the DEM protocol's shear observer (dem/protocol.hpp) and homogenization's
// accumulator (homogenization/in_run_fields.hpp), which the DEM may not include.
#include <filesystem>
#include <memory>
#include <string>

#include "dem/protocol.hpp"
#include "homogenization/in_run_fields.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::apps {

class InRunRecorder {
 public:
  // When the scene asks for in-run fields: an accumulator observing `run` (which must
  // outlive it), continued from the state in `checkpoint` when that is given and holds one.
  // Otherwise null.
  static std::unique_ptr<InRunRecorder> attach(dem::Protocol& run, const std::filesystem::path* checkpoint);

  // Into the checkpoint being written (io::write_checkpoint's `extra`).
  void write_state(const io::Hdf5Object& checkpoint_file) const;
  // DIR/fields.h5 and DIR/profiles.csv (and DIR/fields_mean.vti with VTK), when there is
  // a sample; returns whether it wrote them.
  bool write_fields(const std::filesystem::path& dir, const std::filesystem::path& run_file,
                    const std::string& run_id) const;
  const homogenization::InRunFields& fields() const { return fields_; }

 private:
  explicit InRunRecorder(homogenization::InRunFields fields) : fields_(std::move(fields)) {}
  homogenization::InRunFields fields_;
};

}  // namespace gouge::apps
