#pragma once
// One writer per output folder (DESIGN.md, "Files and processes"): a command that writes
// into a folder holds an advisory lock (flock) on DIR/gouge.lock for as long as it runs.
// The kernel releases it when the process ends, however it ends, so a lock is never
// stale; the file holds the holder's pid, so that the refusal can name it. The lock is
// not inherited by the processes a holder starts (its descriptor is close-on-exec).
#include <filesystem>

namespace gouge::io {

class OutputLock {
 public:
  // Creates `folder` if needed and takes its lock. Throws io::InputError naming the
  // folder and the holder's pid when another process holds it, std::runtime_error when
  // the lock file cannot be made.
  explicit OutputLock(const std::filesystem::path& folder);
  OutputLock(const OutputLock&) = delete;
  OutputLock& operator=(const OutputLock&) = delete;
  ~OutputLock();

  static constexpr const char* file_name = "gouge.lock";

 private:
  int fd_ = -1;
};

}  // namespace gouge::io
