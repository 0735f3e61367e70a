// How the threads of a step share the force passes (force_evaluation.cpp): each takes a
// contiguous run of fixed chunks of disks (thread_chunks), computes the pairs of its
// chunks' rows into the ring of pair slots (prepare_pair_arrays) and publishes each chunk
// with a flag (pair_done_); the gathers that need another run's rows wait on those flags
// (wait_for). docs/performance.md, "The force passes" and "Threads".
#include <algorithm>
#include <bit>
#include <thread>
#include <type_traits>

#include <omp.h>

#include "contact_laws.hpp"
#include "shear_cell.hpp"

namespace gouge::dem {

// The pair and gather passes, shared among the threads of an enclosing parallel region
// (alone on the calling thread outside one). Each thread takes a contiguous run of
// chunks, the same run as in its kick and drift. For each chunk it computes the pairs
// of the chunk's rows, publishes that (pair_done_), and then, where it can, gathers and
// kicks the chunk's disks at once, while the pair forces are still in its cache: it can
// when every pair of those disks lies in a row of its own run (first_row_chunk_). The
// first chunks of a run may need the previous run's last rows: they are gathered at the
// end, after waiting for those rows alone, and so that the wait is short every thread
// computes those rows of its run first. The bottom plate is gathered, coupled to its
// wall, kicked and drifted by the thread whose run starts at chunk 0 (bottom_plate()),
// because its pairs lie in that thread's rows and those rows read its positions. The
// plates' chunks (the last free disks and the top plate) need rows from everywhere: the
// last thread gathers them once every pair is done, and then runs finish_forces
// (advance()), which waits for the bottom plate's sums. No barrier is needed: a chunk's
// disks change only after every pair that reads them has been computed. A disk sums the
// same pairs in the same order whoever gathers it, so the result is that of one thread.
void ShearCell::force_passes(bool kick, bool next, std::uint64_t pass) {
  const auto& p = state_.particles;
  const std::size_t n = p.size();
  const bool rotation = scene_.material.rotation;
  // Whether the law keeps a history: once per evaluation, not per chunk.
  const bool history = contact_law_has_history(scene_.material);
  const std::uint32_t* offsets = state_.list.offsets.data();
  const double gamma = state_.body_viscosity;
  const std::size_t free = p.free_count;
  const std::size_t plates = free / disk_chunk;  // the first chunk with a plate disk
  const auto gather_and_kick = [&](std::size_t c) {
    const std::size_t begin = c * disk_chunk, end = std::min(n, begin + disk_chunk);
    const std::size_t split = std::clamp(free, begin, end);  // free disks feel the body viscosity
    // The plates' forces are always stored: finish_forces adds their wall coupling.
    double buffer[3][disk_chunk];
    const bool used_at_once = kick && next && c < plates;
    const ForceSpan forces = used_at_once ? ForceSpan{buffer[0], buffer[1], buffer[2], begin} : stored_forces(begin);
    const std::size_t top = std::clamp(p.top_begin(), split, end);  // [split, top): bottom_plate()'s
    if (rotation) {
      gather_pass<true, false>(begin, split, gamma, forces);
      gather_pass<true, true>(top, end, 0.0, stored_forces(top));
    } else {
      gather_pass<false, false>(begin, split, gamma, forces);
      gather_pass<false, true>(top, end, 0.0, stored_forces(top));
    }
    // The plates' chunks wait for finish_forces before their next kick and drift.
    if (used_at_once)
      sweep_chunk<true, true>(c, pass, forces);
    else if (kick)
      sweep_chunk<true, false>(c, pass, forces);
  };
  const auto pairs_of = [&](std::size_t c) {
    const std::size_t begin = offsets[c * disk_chunk], end = offsets[std::min(n, (c + 1) * disk_chunk)];
    pair_sums_[c] = with_contact_law(
        scene_.material, [&]<class Law>(std::type_identity<Law>) { return pairs_with<Law>(begin, end, history); });
    if (pair_sums_[c].overlap_exceeded) find_worst_overlap(c);  // before any disk it reads can move
    pair_done_[c].pass.store(pass, std::memory_order_release);
  };
  const ChunkRange run = thread_chunks(), ahead = thread_chunks(1);
  const auto own_rows = [&](std::size_t c) { return c < plates && first_row_chunk_[c] >= run.begin; };
  if (run.begin == run.end) return;
  // The rows the next run's first chunks need, [early, run.end), go first.
  std::size_t early = run.end;
  for (std::size_t c = ahead.begin; c < std::min(ahead.end, plates) && first_row_chunk_[c] < ahead.begin; ++c)
    early = std::min(early, std::max(first_row_chunk_[c], run.begin));
  for (std::size_t c = early; c < run.end; ++c) pairs_of(c);
  for (std::size_t c = run.begin; c < early; ++c) {
    pairs_of(c);
    if (own_rows(c)) gather_and_kick(c);
  }
  for (std::size_t c = early; c < run.end; ++c)
    if (own_rows(c)) gather_and_kick(c);
  for (std::size_t c = run.begin; c < std::min(run.end, plates); ++c)
    if (!own_rows(c)) {
      for (std::size_t r = first_row_chunk_[c]; r < run.begin; ++r) wait_for_pairs(r, pass);
      gather_and_kick(c);
    }
  if (bottom_owner()) {
    for (std::size_t r = run.end; r < bottom_rows_end_; ++r) wait_for_pairs(r, pass);
    bottom_plate(kick, next, pass);
  }
  if (run.end == chunk_count()) {
    for (std::size_t r = 0; r < chunk_count(); ++r) wait_for_pairs(r, pass);
    for (std::size_t c = plates; c < chunk_count(); ++c) gather_and_kick(c);
  }
}

bool ShearCell::bottom_owner() const {
  const ChunkRange run = thread_chunks();
  return run.begin == 0 && run.end > 0;
}

ShearCell::ChunkRange ShearCell::thread_chunks(int ahead) const {
  const std::size_t n = chunk_count();
  const auto t = static_cast<std::size_t>(omp_get_thread_num() + ahead);
  const auto threads = static_cast<std::size_t>(omp_get_num_threads());
  if (t >= threads) return {n, n};
  return {n * t / threads, n * (t + 1) / threads};
}

void ShearCell::wait_for_pairs(std::size_t chunk, std::uint64_t pass) const { wait_for(pair_done_[chunk], pass); }

void ShearCell::wait_for(const PairsDone& flag, std::uint64_t pass) {
  for (int spins = 0; flag.pass.load(std::memory_order_acquire) != pass; ++spins) {
#if defined(__x86_64__) || defined(__i386__)
    if (spins < 4096) {
      __builtin_ia32_pause();
      continue;
    }
#endif
    std::this_thread::yield();  // more threads than cores, or no pause instruction
  }
}

void ShearCell::prepare_pair_arrays() {
  const NeighborList& list = state_.list;
  const std::size_t pairs = list.pair_count();
  if (list.builds == prepared_for_build_ && prepared_pairs_ == pairs && prepared_threads_ == threads_) return;
  const std::size_t n = state_.particles.size(), free = state_.particles.free_count;
  first_row_chunk_.resize(chunk_count());
  bottom_rows_end_ = 0;  // past the last chunk of rows with a pair of a bottom plate disk
  for (std::size_t d = free; d < state_.particles.top_begin(); ++d)
    for (std::uint32_t q = list.incoming_offsets[d]; q < list.incoming_offsets[d + 1]; ++q)
      bottom_rows_end_ = std::max<std::size_t>(bottom_rows_end_, list.first[list.incoming[q]] / disk_chunk + 1);
  // On one thread chunk c is gathered right after the pairs of its rows (the plates'
  // chunks after every pair): the ring must hold the pairs from the first row its free
  // disks need up to the end of its own rows. Plate disks read the plate arrays.
  std::size_t window = 1;
  for (std::size_t c = 0; c < chunk_count(); ++c) {
    std::size_t lowest = c, lowest_free = c;
    for (std::size_t d = c * disk_chunk; d < std::min(n, (c + 1) * disk_chunk); ++d)
      for (std::uint32_t q = list.incoming_offsets[d]; q < list.incoming_offsets[d + 1]; ++q) {
        const std::size_t row_chunk = list.first[list.incoming[q]] / disk_chunk;
        lowest = std::min(lowest, row_chunk);
        if (d < free) lowest_free = std::min(lowest_free, row_chunk);
      }
    first_row_chunk_[c] = lowest;
    window = std::max<std::size_t>(
        window, list.offsets[std::min(n, (c + 1) * disk_chunk)] - list.offsets[lowest_free * disk_chunk]);
  }
  ring_size_ = std::bit_ceil(window);
  ring_mask_ = threads_ > 1 ? ~std::size_t{0} : ring_size_ - 1;
  const std::size_t ring = threads_ > 1 ? pairs : ring_size_;
  pair_fx_.resize(ring);
  pair_fy_.resize(ring);
  plate_fx_.resize(pairs);
  plate_fy_.resize(pairs);
  if (scene_.material.rotation) {
    pair_torque_i_.resize(ring);
    pair_torque_j_.resize(ring);
    plate_torque_.resize(pairs);
  }
  prepared_for_build_ = list.builds;
  prepared_pairs_ = pairs;
  prepared_threads_ = threads_;
}

}  // namespace gouge::dem
