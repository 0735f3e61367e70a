#pragma once
// The statistics of correlated series, one implementation for the project: the DEM's
// critical-state errors (dem/critical_state.hpp), the profiles' bootstrap errors
// (homogenization/profile_noise.hpp) and the comparison's intervals and noise model
// (coupling/compare.hpp, coupling/dem_run.hpp). Python's copy of block_average is
// python/gouge/stats.py, tested against this one on a run's /summary.
#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace gouge::stats {

struct MeanWithError {
  double mean = 0;
  double error = 0;        // standard error of the mean, corrected for correlation
  std::size_t blocks = 0;  // number of blocks at the level the error was taken from
};

// Standard error of the mean by block averaging (Flyvbjerg & Petersen, J. Chem. Phys.
// 91, 461 (1989)): blocks of 1, 2, 4, ... samples; the error estimate grows with the
// block size until the blocks are uncorrelated. Returns the largest estimate among
// the levels that still have at least `min_blocks` blocks (conservative plateau).
MeanWithError block_average(const std::vector<double>& x, std::size_t min_blocks = 16);

// The integrated autocorrelation time τ = 1 + 2 Σ_t ρ(t) of one series, in steps, with
// Sokal's automatic window (the smallest M with M >= 5 τ(M)); 1 for an uncorrelated
// series. NaN for fewer than 3 values or a constant series.
double integrated_correlation_time(const std::vector<double>& series);

// The moving-block bootstrap (Künsch, Ann. Stat. 17, 1217 (1989)) of n items in time
// order: each replicate is ⌈n/b⌉ blocks of b consecutive indices, each block's start
// drawn uniformly from [0, n − b] (std::mt19937_64 of `seed`), the last block cut so
// that a replicate holds n indices. The same seed gives the same replicates.
class MovingBlockBootstrap {
 public:
  // `block` is clamped to [1, n]; n must be at least 1.
  MovingBlockBootstrap(std::size_t n, std::size_t block, std::uint64_t seed);
  // The next replicate's indices (valid until the next call).
  const std::vector<std::size_t>& next();
  std::size_t block() const { return block_; }

 private:
  std::size_t n_, block_;
  std::mt19937_64 random_;
  std::uniform_int_distribution<std::size_t> start_;
  std::vector<std::size_t> chosen_;
};

}  // namespace gouge::stats
