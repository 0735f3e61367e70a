#pragma once
// The machine's physical memory, the bound above which a stage refuses an input whose
// memory estimate exceeds it (a DEM scene, a coarse-graining grid, an FE mesh) instead
// of running into the system's out-of-memory killer. Header-only: the engines that use
// it link nothing for it.
#include <unistd.h>

namespace gouge::io {

// In bytes; 0 where the system does not say (then nothing is refused).
inline double physical_memory_bytes() {
  const long pages = ::sysconf(_SC_PHYS_PAGES), page = ::sysconf(_SC_PAGE_SIZE);
  return pages > 0 && page > 0 ? static_cast<double>(pages) * static_cast<double>(page) : 0.0;
}

}  // namespace gouge::io
