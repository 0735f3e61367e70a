#include "time_window.hpp"

#include <sstream>
#include <stdexcept>

#include "dem/protocol.hpp"
#include "io/input_error.hpp"

namespace gouge::homogenization {

std::string TimeWindow::describe() const {
  std::ostringstream o;
  switch (kind) {
    case Kind::critical_state:
      o << "critical state (shear-stage snapshots after the critical-state start)";
      break;
    case Kind::indices:
      o << "snapshots " << first << ":" << last;
      break;
    case Kind::strain:
      o << "shear strain " << strain_lo << ":" << strain_hi;
      break;
  }
  return o.str();
}

std::vector<std::size_t> select_snapshots(const std::vector<dem::Snapshot>& snapshots, const TimeWindow& window,
                                          double critical_state_start_strain) {
  constexpr int shear_stage = static_cast<int>(dem::Stage::shear);
  const long n = static_cast<long>(snapshots.size());
  std::vector<std::size_t> out;
  switch (window.kind) {
    case TimeWindow::Kind::indices: {
      const long last = window.last < 0 ? n - 1 : window.last;
      if (window.first < 0 || window.first >= n || last >= n)
        throw io::InputError("option", "window", std::to_string(window.first) + ":" + std::to_string(window.last),
                             "outside the run's snapshots 0:" + std::to_string(n - 1));
      if (last < window.first)
        throw io::InputError("option", "window", std::to_string(window.first) + ":" + std::to_string(window.last),
                             "empty (FIRST must not exceed LAST)");
      for (long k = window.first; k <= last; ++k) out.push_back(static_cast<std::size_t>(k));
      break;
    }
    case TimeWindow::Kind::strain: {
      for (long k = 0; k < n; ++k) {
        const auto& s = snapshots[static_cast<std::size_t>(k)];
        if (s.stage == shear_stage && s.shear_strain >= window.strain_lo && s.shear_strain <= window.strain_hi)
          out.push_back(static_cast<std::size_t>(k));
      }
      if (out.empty()) {
        std::ostringstream value, o;
        value << window.strain_lo << ":" << window.strain_hi;
        o << "holds no shear-stage snapshot (the run's shear snapshots span strain ";
        double lo = 1e300, hi = -1e300;
        for (const auto& s : snapshots)
          if (s.stage == shear_stage) {
            lo = std::min(lo, s.shear_strain);
            hi = std::max(hi, s.shear_strain);
          }
        if (hi >= lo)
          o << lo << ":" << hi << ")";
        else
          o << "nothing: there are none)";
        throw io::InputError("option", "strain_window", value.str(), o.str());
      }
      break;
    }
    case TimeWindow::Kind::critical_state: {
      const double start = critical_state_start_strain >= 0 ? critical_state_start_strain : 0.0;
      for (long k = 0; k < n; ++k) {
        const auto& s = snapshots[static_cast<std::size_t>(k)];
        if (s.stage == shear_stage && s.shear_strain >= start) out.push_back(static_cast<std::size_t>(k));
      }
      if (out.empty())
        throw io::InputError("option", "window", "(default: the critical state)",
                             "the run has no shear-stage snapshots" +
                                 std::string(critical_state_start_strain >= 0 ? " in its critical state" : "") +
                                 " for the default window: choose snapshots by index");
      break;
    }
  }
  return out;
}

}  // namespace gouge::homogenization
