#pragma once
// The identity of a DEM run: an id drawn once by `gouge dem` when a run starts (kept
// through --resume), written as the root attribute `run_id` of run.h5 and checkpoint.h5,
// and copied by every stage that derives a file from the run (cg's fields.h5,
// calibrate's calibration.h5 and calibrated.prm, fe's fe.h5 of a calibrated scene,
// compare's compare.h5). A stage that takes several inputs checks that they carry one
// id, so that files of different runs are never combined by mistake
// (docs/data-format.md, "Run identity").
#include <string>

#include "io/hdf5_file.hpp"

namespace gouge::io {

inline constexpr const char* run_id_attribute = "run_id";

// 32 hexadecimal digits from the system's entropy source, the clock and the process id:
// two runs started at once on one machine or on two differ.
std::string new_run_id();

// The id a file carries; empty when it has none (a file of an older version, or an FE
// scene that was not calibrated from a run).
std::string run_id_of(const Hdf5Object& file);

// One input of a stage, by its role on the command line (RUN, FIELDS, FE).
struct RunInput {
  std::string role, path, run_id;
};

// Throws InputError (exit 2) naming both files when two inputs carry different ids, or
// when `require` is set and one carries none. The message says how to combine files of
// different runs on purpose where the stage allows it (`how_to_allow`, empty if not).
void require_same_run(const RunInput& a, const RunInput& b, bool require_ids, const std::string& how_to_allow = "");

}  // namespace gouge::io
