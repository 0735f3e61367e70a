#include "io/run_identity.hpp"

#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <iomanip>
#include <random>
#include <sstream>

#include "io/input_error.hpp"

namespace gouge::io {

std::string new_run_id() {
  std::random_device entropy;
  // The entropy source alone may be a deterministic generator on some systems: the clock
  // and the pid keep two runs apart there too.
  const auto now = static_cast<std::uint64_t>(std::chrono::system_clock::now().time_since_epoch().count());
  std::seed_seq seed{entropy(), entropy(), entropy(), entropy(), static_cast<unsigned>(now),
                     static_cast<unsigned>(now >> 32), static_cast<unsigned>(getpid())};
  std::mt19937_64 draw(seed);
  std::ostringstream s;
  s << std::hex << std::setfill('0') << std::setw(16) << draw() << std::setw(16) << draw();
  return s.str();
}

std::string run_id_of(const Hdf5Object& file) {
  return file.has_attribute(run_id_attribute) ? file.attribute_string(run_id_attribute) : std::string();
}

void require_same_run(const RunInput& a, const RunInput& b, const bool require_ids, const std::string& how_to_allow) {
  const auto named = [](const RunInput& r) { return r.role + " " + r.path; };
  if (require_ids)
    for (const RunInput* r : {&a, &b})
      if (r->run_id.empty())
        throw InputError("file", r->role, r->path,
                         "a file that carries its run's id (attribute 'run_id'; files written before run ids "
                         "existed cannot be matched to " +
                             named(r == &a ? b : a) + ": remake it from the run)");
  if (a.run_id.empty() || b.run_id.empty() || a.run_id == b.run_id) return;
  std::string message = "the inputs come from different runs: " + named(a) + " is of run " + a.run_id + ", " +
                        named(b) + " of run " + b.run_id;
  if (!how_to_allow.empty()) message += " (" + how_to_allow + ")";
  throw InputError(message);
}

}  // namespace gouge::io
