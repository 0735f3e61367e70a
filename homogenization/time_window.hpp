#pragma once
// Which snapshots a time average runs over: a range of snapshot indices, a range of
// shear strain (shear-stage snapshots only), or the default: the shear-stage snapshots
// of the critical state (from /summary@critical_state_start_strain), all shear-stage
// snapshots when the run has no critical state.
#include <cstddef>
#include <string>
#include <vector>

#include "dem/snapshot.hpp"

namespace gouge::homogenization {

struct TimeWindow {
  enum class Kind { critical_state, indices, strain } kind = Kind::critical_state;
  long first = 0, last = -1;            // indices, inclusive (kind indices); last < 0: to the end
  double strain_lo = 0, strain_hi = 0;  // inclusive (kind strain)

  std::string describe() const;
};

// The indices of the selected snapshots, in time order. Throws io::InputError (fields
// "window", "strain_window") when the selection is empty or out of range.
std::vector<std::size_t> select_snapshots(const std::vector<dem::Snapshot>& snapshots, const TimeWindow& window,
                                          double critical_state_start_strain);

}  // namespace gouge::homogenization
