#pragma once
// The in-run fields' files: their state in checkpoint.h5 (group /in_run_fields, so that a
// resumed run continues the accumulation bit for bit; docs/data-format.md) and their
// fields in fields.h5 (the layout of gouge cg, docs/data-format-cg.md).
#include <filesystem>
#include <string>

#include "in_run_fields.hpp"
#include "io/hdf5_file.hpp"

namespace gouge::homogenization {

inline constexpr const char* in_run_state_group = "in_run_fields";

// Writes the state into `group` (created by the caller in the checkpoint being written).
void write_in_run_state(const io::Hdf5Object& group, const InRunFieldState& state);

// Reads the state from `group`. Throws io::InputError naming the dataset for sizes that
// do not match each other.
InRunFieldState read_in_run_state(const io::Hdf5Object& group);

// fields.h5 of the samples so far (`result`, InRunFields::result of `fields`), with `source` (run.h5), the
// run's id and a description of the settings as the root attributes of gouge cg's files.
void write_in_run_fields(const std::filesystem::path& path, const InRunFields& fields, const CoarseGrainResult& result,
                         const std::string& source, const std::string& run_id);

}  // namespace gouge::homogenization
