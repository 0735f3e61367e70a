#pragma once
// The DEM's packing before shear as the continuum's initial state (docs/coupling.md, "The
// packing's own initial state"): the void ratio across the layer from the solid fraction
// of the run's last snapshot before the shear stage (the relaxed packing, or the probe's
// restored one), coarse-grained as `gouge cg` does. The critical-state laws start each
// level of the column and each point of `gouge fe` there.
#include <cstddef>
#include <filesystem>
#include <string>

#include "continuum/void_ratio_profile.hpp"
#include "coupling/dem_run.hpp"

namespace gouge::coupling {

struct InitialState {
  continuum::VoidRatioProfile profile;  // (y/h, e) at the shear's start, h the gap
  double kernel_width = 0;              // of the Gaussian coarse-graining
  double boundary_layer = 0;            // held at its inner edge's value beside each plate
  double shift = 0;                     // added so that the profile's mean is the series' e0
  std::size_t snapshot = 0;             // the snapshot used (/snapshots/NNNNNN)
  std::string source;                   // what was done, for calibration.h5 and the printout
};

// e(y/h) at `points` evenly spaced levels of the gap at the shear's start (run.bottom_y[0],
// run.gap[0]), e = 1/φ − 1 from the solid fraction φ coarse-grained with a Gaussian of width
// one grain diameter (2 R0). Within the kernel's support and a radius of a plate's line
// (7 R0) the profile is held at the value there: the kernel sees the empty space beyond
// the plates, and the plates' glued disks layer the packing beside them, features of the
// wall that the continuum's boundary condition carries, not a state of the gouge. The
// profile is shifted so that its mean is the run's e0 (/timeseries/void_ratio, the
// gap-based e the calibration's e0 and e_c are). Throws io::InputError naming the file
// when the run has no snapshot before its shear or no void-ratio series.
InitialState initial_state(const std::filesystem::path& run_file, const DemRun& run, std::size_t points = 41);

}  // namespace gouge::coupling
