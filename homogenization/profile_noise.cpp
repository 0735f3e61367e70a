#include "profile_noise.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

namespace gouge::homogenization {

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return std::numeric_limits<double>::quiet_NaN();
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace

ProfileNoise profile_noise(const std::vector<FieldSums>& sums, std::size_t replicates, std::uint64_t seed,
                           std::size_t block_length, const FieldSet& fields) {
  const std::size_t n = sums.size();
  if (n < 2) throw std::invalid_argument("profile_noise: needs at least 2 snapshots");
  if (replicates < 2) throw std::invalid_argument("profile_noise: needs at least 2 replicates");
  const std::size_t bins = sums.front().nodes;
  ProfileNoise out;
  out.snapshots = n;
  out.replicates = replicates;
  out.seed = seed;
  out.fields = fields;
  out.correlation_time.fill(std::numeric_limits<double>::quiet_NaN());

  // Correlation times from each bin's series of per-snapshot fields.
  std::vector<Fields> per_snapshot;
  per_snapshot.reserve(n);
  for (const FieldSums& s : sums) per_snapshot.push_back(derive_fields(s, true, fields));
  for (std::size_t f = 0; f < field_count; ++f) {
    if (!fields[f]) continue;
    std::vector<double> taus;
    for (std::size_t b = 0; b < bins; ++b) {
      std::vector<double> series(n);
      bool defined = true;
      for (std::size_t k = 0; k < n && defined; ++k) {
        series[k] = per_snapshot[k][f][b];
        defined = std::isfinite(series[k]);
      }
      if (!defined) continue;
      const double tau = stats::integrated_correlation_time(series);
      if (std::isfinite(tau)) taus.push_back(tau);
    }
    out.correlation_time[f] = median(taus);
  }
  // Each field gets blocks of ⌈2 τ⌉ of its own: a slowly drifting field (the solid
  // fraction of a compacting layer) must not force long blocks, hence few, on the others.
  const std::size_t longest = std::max<std::size_t>(1, n / 2);
  for (std::size_t f = 0; f < field_count; ++f) {
    if (!fields[f]) continue;
    const double tau = out.correlation_time[f];
    const std::size_t own =
        block_length > 0 ? block_length : static_cast<std::size_t>(std::ceil(2 * (std::isfinite(tau) ? tau : 1.0)));
    out.block_length[f] = std::clamp<std::size_t>(own, 1, longest);
  }

  // Deviations are summed from the window's own mean, which keeps the variance free of
  // cancellation where a field's error is tiny against its value (the density).
  const double weight = 1.0 / static_cast<double>(n);
  FieldSums all(bins);
  for (const FieldSums& s : sums) all.add(s, weight);
  const Fields reference = derive_fields(all, true, fields);
  for (std::size_t f = 0; f < field_count; ++f)
    if (fields[f]) out.standard_error[f].assign(bins, std::numeric_limits<double>::quiet_NaN());

  // One moving-block bootstrap per block length in use: ⌈n/b⌉ blocks per replicate,
  // the last one cut to n snapshots; the same seed for each, so results do not depend
  // on which fields share a length.
  std::vector<std::size_t> lengths;
  for (std::size_t f = 0; f < field_count; ++f)
    if (fields[f]) lengths.push_back(out.block_length[f]);
  std::sort(lengths.begin(), lengths.end());
  lengths.erase(std::unique(lengths.begin(), lengths.end()), lengths.end());
  FieldSums replicate(bins);
  for (const std::size_t length : lengths) {
    stats::MovingBlockBootstrap bootstrap(n, length, seed);
    std::vector<std::vector<double>> sum(field_count, std::vector<double>(bins, 0.0)), square = sum;
    std::vector<std::vector<std::size_t>> count(field_count, std::vector<std::size_t>(bins, 0));
    for (std::size_t r = 0; r < replicates; ++r) {
      std::fill(replicate.value.begin(), replicate.value.end(), 0.0);
      replicate.sliding_velocity_known = true;  // add() keeps it only if every snapshot knows it
      for (const std::size_t k : bootstrap.next()) replicate.add(sums[k], weight);
      const Fields values = derive_fields(replicate, true, fields);
      for (std::size_t f = 0; f < field_count; ++f) {
        if (!fields[f] || out.block_length[f] != length) continue;
        for (std::size_t b = 0; b < bins; ++b)
          if (std::isfinite(values[f][b])) {
            const double d = values[f][b] - (std::isfinite(reference[f][b]) ? reference[f][b] : 0.0);
            sum[f][b] += d;
            square[f][b] += d * d;
            ++count[f][b];
          }
      }
    }
    for (std::size_t f = 0; f < field_count; ++f) {
      if (!fields[f] || out.block_length[f] != length) continue;
      for (std::size_t b = 0; b < bins; ++b) {
        if (count[f][b] < 2) continue;
        const double m = static_cast<double>(count[f][b]), mean = sum[f][b] / m;
        out.standard_error[f][b] = std::sqrt(std::max(0.0, (square[f][b] / m - mean * mean) * m / (m - 1)));
      }
    }
  }
  return out;
}

ProfileNoise batch_means_noise(const std::vector<FieldSums>& sums, const FieldSet& fields) {
  const std::size_t n = sums.size();
  if (n < 2) throw std::invalid_argument("batch_means_noise: needs at least 2 batches");
  const std::size_t bins = sums.front().nodes;
  const double nan = std::numeric_limits<double>::quiet_NaN();
  ProfileNoise out;
  out.snapshots = n;
  out.fields = fields;
  out.method = "batch means over " + std::to_string(n) + " batches of the in-run samples";
  out.correlation_time.fill(nan);
  std::vector<Fields> batches;
  batches.reserve(n);
  for (const FieldSums& s : sums) batches.push_back(derive_fields(s, true, fields));
  for (std::size_t f = 0; f < field_count; ++f) {
    if (!fields[f]) continue;
    out.block_length[f] = 1;
    out.standard_error[f].assign(bins, nan);
    std::vector<double> taus;
    for (std::size_t b = 0; b < bins; ++b) {
      std::vector<double> series(n);
      bool defined = true;
      double mean = 0;
      for (std::size_t k = 0; k < n && defined; ++k) {
        series[k] = batches[k][f][b];
        defined = std::isfinite(series[k]);
        mean += series[k];
      }
      if (!defined) continue;
      mean /= static_cast<double>(n);
      double square = 0;
      for (const double v : series) square += (v - mean) * (v - mean);
      out.standard_error[f][b] = std::sqrt(square / (static_cast<double>(n) * static_cast<double>(n - 1)));
      const double tau = stats::integrated_correlation_time(series);
      if (std::isfinite(tau)) taus.push_back(tau);
    }
    out.correlation_time[f] = median(taus);
  }
  return out;
}

}  // namespace gouge::homogenization
