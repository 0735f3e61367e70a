#pragma once
// Verlet neighbour list with skin δ (paper, section "Particle-Based Model"): the pairs
// with r_ij < R_i + R_j + δ, built with linked cells, rebuilt when the largest
// displacement since the last build exceeds δ/2. It is a half list in CSR form
// (pair k of disk i has partner[k] > i, rows sorted by partner), and it stores each
// pair's contact history beside it (history_size doubles, set by the scene's contact
// law: Δx_t, and the rolling rotation with rolling resistance) so that a rebuild carries
// the history of every surviving pair over by a merge of the sorted rows.
#include <cstdint>
#include <vector>

#include "linked_cells.hpp"
#include "particles.hpp"
#include "periodic_cell.hpp"

namespace gouge::dem {

struct NeighborList {
  std::vector<std::uint32_t> offsets;  // row i is [offsets[i], offsets[i+1])
  std::vector<std::uint32_t> partner;
  // Pair k's history is [k H, (k + 1) H) with H = history_size (the contact law's
  // Law::history_size; history[k H] is Δx_t); 0 while the pair is open.
  std::vector<double> history;
  std::size_t history_size = 1;
  // Whether a rebuild carries over the history of the pairs still listed (always, but
  // for the experimental Integration/Drop history on rebuild).
  bool keep_history = true;
  std::vector<double> effective_mass;  // m_i m_j / (m_i + m_j), fixed for the pair
  // Derived from offsets and partner by index_pairs(): the row of each pair, for loops
  // over pairs, and per disk j the pairs (i, j) in which it is the partner, ascending,
  // so that forces can be gathered per disk in the order of the pairs.
  std::vector<std::uint32_t> first;
  std::vector<std::uint32_t> incoming_offsets, incoming;
  std::vector<double> x_at_build, y_at_build;
  double skin = 0.1;
  // Per disk, a skin e_i >= 0 on top of δ (a skin per disk, set by the engine before a
  // build; empty or shorter than the disks: 0). Disk i's own skin is δ_i = δ + e_i: a pair
  // is listed when its gap is below (δ_i + δ_j)/2, and the list holds until some disk
  // moved more than its own δ_i/2 (then both disks of a pair moved at most half the gap
  // it was listed by). Not kept in checkpoints: a list read back is tested against δ
  // alone, which is stricter.
  std::vector<double> extra_skin;
  double largest_extra_skin = 0;  // of the last build
  std::uint64_t builds = 0;
  // For the adaptive skin (adaptive_skin.hpp), kept in checkpoints: the pairs whose gap
  // was below δ/2 at the build (counted by it), the step count (Totals::steps) at the
  // build (set by the engine; -1 when unknown), and the smoothed displacement rate of
  // the fastest disk (0 while unknown).
  std::uint64_t pairs_within_half_skin = 0;
  std::int64_t built_at_step = -1;
  double displacement_rate = 0;

  // The largest neighbour grid start_build() accepts, in cells per disk (plus 4096): a
  // packing of 'Initial solid fraction' 0.01 needs at most pi / (4 x 0.01) = 79.
  static constexpr double max_cells_per_disk = 128;

  std::size_t pair_count() const { return partner.size(); }
  // The pairs per disk with a gap in [δ/2, δ) at the build, per unit of skin: how many
  // pairs a larger skin adds (the slope s of adaptive_skin.hpp).
  double pairs_per_disk_slope() const {
    const double disks = static_cast<double>(offsets.size() - 1);
    return static_cast<double>(pair_count() - pairs_within_half_skin) / (disks * 0.5 * skin);
  }

  // Rebuilds from the current positions, keeping the history of pairs still listed.
  // Pairs of two plate disks are never listed. Throws std::runtime_error if a
  // position is not finite, or if the disks are spread too far apart for a packing
  // (max_cells_per_disk): a blow-up, whose grid would not fit in memory.
  void build(const Particles& p, const PeriodicCell& cell);
  // build() in three parts, so that the threads of a parallel region can share the
  // rows: start_build() and finish_build() on one thread, build_rows() on every thread
  // of the region (an orphaned `omp for`, which ends with a barrier). The list is the
  // same for every number of threads. start_build() throws like build().
  void start_build(const Particles& p, const PeriodicCell& cell);
  void build_rows(const Particles& p, const PeriodicCell& cell);
  void finish_build(const Particles& p);

  // Fills effective_mass, first and the incoming index from offsets, partner and the
  // masses (done by build(); needed again for a list read back without them).
  void index_pairs(const Particles& p);
  bool indexed() const {
    return effective_mass.size() == partner.size() && first.size() == partner.size() &&
           incoming_offsets.size() == offsets.size() && incoming.size() == partner.size();
  }

  // True when some disk moved more than δ/2 since the last build, or has a
  // non-finite position (so that the rebuild reports it).
  bool needs_rebuild(const Particles& p, const PeriodicCell& cell) const;

  // The rule for one disk displaced by (dx, dy) since the build: beyond δ/2, or not
  // finite. The engine applies it inside its drift loop; where it holds for a disk with
  // a skin of its own, the disk's own rule decides (moved_beyond_own_skin).
  bool moved_too_far(double dx, double dy) const { return !(dx * dx + dy * dy <= 0.25 * skin * skin); }
  bool moved_beyond_own_skin(std::size_t i, double dx, double dy) const {
    const double own = skin + (i < extra_skin.size() ? extra_skin[i] : 0.0);
    return !(dx * dx + dy * dy <= 0.25 * own * own);
  }

  std::size_t scratch_bytes() const;  // held by the build between builds

 private:
  // Rows are built in blocks of this many disks, each into its own buffers, which are
  // then joined in order.
  static constexpr std::size_t row_block = 64;
  struct RowBlock {
    std::vector<std::uint32_t> row_end;  // per disk of the block, its end in `partner`
    std::vector<std::uint32_t> partner;
    std::vector<double> history;
    std::vector<std::uint32_t> near;  // one row's candidates, then its pairs
    std::vector<std::uint32_t> keep;  // per candidate: 1 if listed
    std::uint64_t within_half_skin = 0;
  };
  void build_block(std::size_t block, const Particles& p, const PeriodicCell& cell);
  LinkedCells grid_;
  std::vector<RowBlock> blocks_;
};

}  // namespace gouge::dem
