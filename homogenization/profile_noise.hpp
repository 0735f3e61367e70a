#pragma once
// The statistical error of a time-averaged profile (docs/homogenization.md, "Noise of
// the profiles"). Snapshots of a sheared packing are correlated in time, so their
// scatter divided by √N understates the error of their mean. The error is estimated by
// a moving-block bootstrap over the window's snapshots (Künsch 1989, Ann. Stat. 17:1217):
// blocks of consecutive snapshots, longer than the profiles' correlation time, are drawn
// with replacement; each replicate averages the kernel sums of its snapshots and derives
// the fields as the mean itself is derived (ratios of averaged sums), so the error is
// that of the quantity written, bin by bin.
#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "field_sums.hpp"
#include "stats/correlated_series.hpp"
#include "fields.hpp"

namespace gouge::homogenization {

struct ProfileNoise {
  Fields standard_error;  // per field and bin: the standard deviation of the replicates (NaN where undefined)
  FieldSet fields;        // those with an error
  // Per field: the integrated autocorrelation time τ = 1 + 2 Σ_t ρ(t) of its bins' series,
  // in snapshots (median over the bins where it is defined; NaN where none is).
  std::array<double, field_count> correlation_time{};
  // Per field: the bootstrap's block, ⌈2 τ⌉ snapshots within [1, N/2].
  std::array<std::size_t, field_count> block_length{};
  std::size_t snapshots = 0, replicates = 0;
  std::uint64_t seed = 0;
  // How the error was estimated (fields.h5 /profile_error@method).
  std::string method = "moving-block bootstrap over the window's snapshots";
  // With k blocks in the window the error is itself uncertain by about 1/√(2k): more
  // than 22 % below this many, which the caller should say.
  static constexpr std::size_t few_blocks = 10;
  std::size_t blocks(Field f) const {
    const std::size_t b = block_length[static_cast<std::size_t>(f)];
    return b > 0 ? snapshots / b : 0;
  }
};

// `snapshot_sums[k]`: the profile sums of the window's k-th snapshot (time order). With
// `block_length` 0 each field's block is ⌈2 τ⌉ of its own correlation time τ (1 where τ
// is undefined), within [1, N/2]; otherwise that block for all. At least 2 snapshots.
// Only the fields in `fields` get an error (the others: empty, τ NaN, block 0); a
// field's error does not depend on which others are computed with it.
ProfileNoise profile_noise(const std::vector<FieldSums>& snapshot_sums, std::size_t replicates, std::uint64_t seed = 1,
                           std::size_t block_length = 0, const FieldSet& fields = all_fields());

// The error of the mean of consecutive batches (the in-run fields, in_run_fields.hpp):
// `batch_sums[k]` the mean profile sums of batch k, each batch longer than the
// correlation time, so that batch means are nearly independent. Per field and bin, the
// standard deviation of the batches' fields over √n (Flyvbjerg & Petersen 1989). In the
// result a batch is a "snapshot" and a block: block_length 1, replicates 0; the
// correlation time is that of the batch series (near 1 when the batches are long
// enough). At least 2 batches.
ProfileNoise batch_means_noise(const std::vector<FieldSums>& batch_sums, const FieldSet& fields = all_fields());

}  // namespace gouge::homogenization
