#include "neighbor_list.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

namespace gouge::dem {

void NeighborList::build(const Particles& p, const PeriodicCell& cell) {
  start_build(p, cell);
  build_rows(p, cell);
  finish_build(p);
}

void NeighborList::start_build(const Particles& p, const PeriodicCell& cell) {
  const std::size_t n = p.size();
  double y_min = 0, y_max = 0, r_max = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!std::isfinite(p.x[i]) || !std::isfinite(p.y[i]))
      throw std::runtime_error("disk " + std::to_string(i) + " has a non-finite position (x = " +
                               std::to_string(p.x[i]) + ", y = " + std::to_string(p.y[i]) + ")");
    if ((p.kind[i] == DiskKind::free) != (i < p.free_count))
      throw std::logic_error("disk " + std::to_string(i) + " is out of order: free disks come first (free_count " +
                             std::to_string(p.free_count) + ")");
    y_min = i == 0 ? p.y[i] : std::min(y_min, p.y[i]);
    y_max = i == 0 ? p.y[i] : std::max(y_max, p.y[i]);
    r_max = std::max(r_max, p.radius[i]);
  }
  if (extra_skin.size() < n) extra_skin.resize(n, 0.0);
  largest_extra_skin = 0;
  for (std::size_t i = 0; i < n; ++i) {
    if (!(extra_skin[i] >= 0))
      throw std::logic_error("disk " + std::to_string(i) + " has a negative or non-finite extra skin");
    largest_extra_skin = std::max(largest_extra_skin, extra_skin[i]);
  }
  const double cell_size = 2 * r_max + skin + largest_extra_skin;
  // A valid packing needs at most about 80 cells per disk (the loosest start, solid
  // fraction 0.01, with the widest radii); disks spread much further apart than that
  // have been thrown out by a blow-up, and the grid over their spread would not fit in
  // memory (or an int): stop here, before allocating it.
  const double cells = std::floor(cell.length / cell_size) * std::floor((y_max - y_min) / cell_size);
  if (!(cells <= max_cells_per_disk * static_cast<double>(n) + 4096)) {
    std::ostringstream msg;
    msg << "the disks are spread over y from " << y_min << " to " << y_max << ", " << cells / static_cast<double>(n)
        << " cells of the neighbour grid per disk, beyond the " << max_cells_per_disk << " of the loosest packing";
    throw std::runtime_error(msg.str());
  }
  grid_.build(p.x, p.y, n, cell.length, y_min, y_max, cell_size);
  blocks_.resize((n + row_block - 1) / row_block);
}

void NeighborList::build_rows(const Particles& p, const PeriodicCell& cell) {
  const std::size_t blocks = blocks_.size();
#pragma omp for schedule(static)
  for (std::size_t b = 0; b < blocks; ++b) build_block(b, p, cell);
}

// The rows of the block's disks, with the history of the pairs the old list held: both
// rows are sorted by partner, so a merge finds them. The candidates of a disk (about 20,
// from the cells around it) are copied into one array and tested in a loop without
// branches, which vectorises; the row is then compacted from the flags.
void NeighborList::build_block(std::size_t block, const Particles& p, const PeriodicCell& cell) {
  const std::size_t n = p.size();
  const bool have_old = offsets.size() == n + 1 && history.size() == partner.size() * history_size;
  RowBlock& out = blocks_[block];
  out.row_end.clear();
  out.partner.clear();
  out.history.clear();
  std::uint64_t within_half_skin = 0;
  const double* x = p.x.data();
  const double* y = p.y.data();
  const double* radius = p.radius.data();
  const double* extra = extra_skin.data();
  const std::size_t free = p.free_count;
  const double half_skin = 0.5 * skin;
  if (out.near.size() < grid_.max_near()) {
    out.near.resize(grid_.max_near());
    out.keep.resize(grid_.max_near());
  }
  std::uint32_t* near = out.near.data();
  std::uint32_t* keep = out.keep.data();
  for (std::size_t i = block * row_block; i < std::min(n, (block + 1) * row_block); ++i) {
    std::size_t m = 0;
    grid_.for_each_near_cell(i, [&](const std::uint32_t* a, const std::uint32_t* b) {
      while (a != b) near[m++] = *a++;  // a few per cell: no call of memmove
    });
    // Pairs of two plate disks are not listed: as the plates' disks come after the free
    // ones (checked by start_build), a plate disk's row is empty.
    const std::uint32_t i_free = i < free;
    const auto self = static_cast<std::uint32_t>(i);
    const double xi = x[i], yi = y[i], ri = radius[i], ei = extra[i];
    std::uint64_t within = 0;
#pragma omp simd reduction(+ : within)
    for (std::size_t q = 0; q < m; ++q) {
      const std::uint32_t j = near[q];
      const double dx = cell.minimum_image(x[j] - xi);
      const double dy = y[j] - yi;
      const double contact = ri + radius[j], half = contact + half_skin;
      const double reach = contact + skin + 0.5 * (ei + extra[j]);
      const double r2 = dx * dx + dy * dy;
      const std::uint32_t eligible = (j > self) & i_free;
      keep[q] = eligible & (r2 < reach * reach);
      within += eligible & (r2 < half * half);
    }
    within_half_skin += within;
    std::size_t count = 0;
    for (std::size_t q = 0; q < m; ++q) {
      near[count] = near[q];
      count += keep[q];
    }
    std::sort(near, near + count);

    std::uint32_t k_old = have_old ? offsets[i] : 0;
    const std::uint32_t k_old_end = have_old ? offsets[i + 1] : 0;
    const std::size_t row_begin = out.partner.size(), h = history_size;
    out.partner.resize(row_begin + count);
    out.history.resize((row_begin + count) * h);
    for (std::size_t q = 0; q < count; ++q) {
      const std::uint32_t j = near[q];
      while (k_old < k_old_end && partner[k_old] < j) ++k_old;
      const bool kept = keep_history && k_old < k_old_end && partner[k_old] == j;
      out.partner[row_begin + q] = j;
      for (std::size_t c = 0; c < h; ++c) out.history[(row_begin + q) * h + c] = kept ? history[k_old * h + c] : 0.0;
    }
    out.row_end.push_back(static_cast<std::uint32_t>(out.partner.size()));
  }
  out.within_half_skin = within_half_skin;
}

void NeighborList::finish_build(const Particles& p) {
  const std::size_t n = p.size();
  std::size_t pairs = 0;
  pairs_within_half_skin = 0;
  for (const RowBlock& b : blocks_) {
    pairs += b.partner.size();
    pairs_within_half_skin += b.within_half_skin;
  }
  offsets.resize(n + 1);
  partner.resize(pairs);
  history.resize(pairs * history_size);
  offsets[0] = 0;
  std::size_t i = 0, k = 0;
  for (const RowBlock& b : blocks_) {
    for (const std::uint32_t end : b.row_end) offsets[++i] = static_cast<std::uint32_t>(k + end);
    std::copy(b.partner.begin(), b.partner.end(), partner.begin() + static_cast<std::ptrdiff_t>(k));
    std::copy(b.history.begin(), b.history.end(), history.begin() + static_cast<std::ptrdiff_t>(k * history_size));
    k += b.partner.size();
  }
  x_at_build = p.x;
  y_at_build = p.y;
  ++builds;
  index_pairs(p);
}

std::size_t NeighborList::scratch_bytes() const {
  std::size_t bytes = blocks_.capacity() * sizeof(RowBlock);
  for (const RowBlock& b : blocks_)
    bytes +=
        (b.row_end.capacity() + b.partner.capacity() + b.near.capacity() + b.keep.capacity()) * sizeof(std::uint32_t) +
        b.history.capacity() * sizeof(double);
  return bytes + grid_.bytes();
}

void NeighborList::index_pairs(const Particles& p) {
  const std::size_t n = offsets.size() - 1, pairs = partner.size();
  effective_mass.resize(pairs);
  first.resize(pairs);
  incoming_offsets.assign(n + 1, 0);
  for (std::uint32_t i = 0; i < n; ++i)
    for (std::uint32_t k = offsets[i]; k < offsets[i + 1]; ++k) {
      const double mi = p.mass[i], mj = p.mass[partner[k]];
      effective_mass[k] = mi * mj / (mi + mj);
      first[k] = i;
      ++incoming_offsets[partner[k] + 1];
    }
  for (std::size_t j = 0; j < n; ++j) incoming_offsets[j + 1] += incoming_offsets[j];
  // A counting sort by partner over ascending k leaves each disk's pairs ascending.
  incoming.resize(pairs);
  std::vector<std::uint32_t> fill(incoming_offsets.begin(), incoming_offsets.end() - 1);
  for (std::uint32_t k = 0; k < pairs; ++k) incoming[fill[partner[k]]++] = k;
}

bool NeighborList::needs_rebuild(const Particles& p, const PeriodicCell& cell) const {
  if (x_at_build.size() != p.size()) return true;
  for (std::size_t i = 0; i < p.size(); ++i)
    if (moved_beyond_own_skin(i, cell.minimum_image(p.x[i] - x_at_build[i]), p.y[i] - y_at_build[i])) return true;
  return false;
}

}  // namespace gouge::dem
