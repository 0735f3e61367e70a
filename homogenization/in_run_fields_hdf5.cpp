#include "in_run_fields_hdf5.hpp"

#include <cmath>
#include <cstdint>
#include <limits>
#include <sstream>
#include <vector>

#include "fields_hdf5.hpp"
#include "dem/protocol.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

namespace gouge::homogenization {
namespace {

void write_sums(const io::Hdf5Object& g, const std::string& name, const FieldSums& s) {
  g.write(name, s.value, sum_count);
  g.set_attribute(name + "_sliding_velocity_known", static_cast<std::int64_t>(s.sliding_velocity_known));
}

FieldSums read_sums(const io::Hdf5Object& g, const std::string& name, std::size_t nodes) {
  FieldSums s;
  s.value = g.read<double>(name);
  s.nodes = nodes;
  if (s.value.size() != nodes * sum_count)
    throw io::InputError(g.where() + "/" + name + " has " + std::to_string(s.value.size()) + " values, " +
                         std::to_string(nodes) + " nodes x " + std::to_string(sum_count) + " sums expected");
  s.sliding_velocity_known = g.attribute_int(name + "_sliding_velocity_known") != 0;
  return s;
}

// A count of the state out of its range: a corrupt checkpoint (exit 2).
[[noreturn]] void bad(const std::string& where, std::int64_t value, const std::string& expected) {
  throw io::InputError(where + " = " + std::to_string(value) + ": expected " + expected);
}

std::int64_t count(const io::Hdf5Object& g, const std::string& name, std::int64_t lo, std::int64_t hi) {
  const std::int64_t v = g.attribute_int(name);
  if (v < lo || v > hi)
    bad(g.where() + "/" + name, v,
        hi == std::numeric_limits<std::int64_t>::max() ? ">= " + std::to_string(lo)
                                                       : "in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]");
  return v;
}

}  // namespace

void write_in_run_state(const io::Hdf5Object& g, const InRunFieldState& st) {
  g.set_attribute("started", static_cast<std::int64_t>(st.started));
  if (!st.started) return;
  g.set_attribute("width", st.width);
  g.set_attribute("mean_radius", st.mean_radius);
  g.set_attribute("y_lo", st.y_lo);
  g.set_attribute("y_hi", st.y_hi);
  g.set_attribute("nx", static_cast<std::int64_t>(st.nx));
  g.set_attribute("ny", static_cast<std::int64_t>(st.ny));
  g.set_attribute("profile_bins", static_cast<std::int64_t>(st.profile_bins));
  g.set_attribute("samples", st.samples);
  g.set_attribute("grid_samples", st.grid_samples);
  g.set_attribute("batch", st.batch);
  g.set_attribute("batch_samples", st.batch_samples);
  g.set_attribute("batch_step", st.batch_step);
  g.set_attribute("batch_time", st.batch_time);
  g.set_attribute("batch_strain", st.batch_strain);
  write_sums(g, "grid_total", st.grid_total);
  write_sums(g, "profile_total", st.profile_total);
  write_sums(g, "batch_profile", st.batch_profile);
  std::vector<double> closed;
  std::vector<std::int64_t> index, step;
  std::vector<double> time, strain;
  for (std::size_t b = 0; b < st.batch_profiles.size(); ++b) {
    closed.insert(closed.end(), st.batch_profiles[b].value.begin(), st.batch_profiles[b].value.end());
    index.push_back(static_cast<std::int64_t>(st.batch_info[b].source_index));
    step.push_back(st.batch_info[b].step);
    time.push_back(st.batch_info[b].time);
    strain.push_back(st.batch_info[b].shear_strain);
  }
  const io::Hdf5Object b = g.create_group("batches");
  b.write("profile_sums", closed, sum_count);
  b.write("count", st.batch_counts);
  b.write("index", index);
  b.write("step", step);
  b.write("time", time);
  b.write("shear_strain", strain);
  std::vector<std::int64_t> known;
  for (const FieldSums& s : st.batch_profiles) known.push_back(s.sliding_velocity_known);
  b.write("sliding_velocity_known", known);
}

InRunFieldState read_in_run_state(const io::Hdf5Object& g) {
  InRunFieldState st;
  st.started = g.attribute_int("started") != 0;
  if (!st.started) return st;
  // Counts range-checked before they are cast, lengths finite and ordered: a corrupt
  // checkpoint is bad input (exit 2), never a wrapped int or a Kernel that throws.
  const auto finite = [&](const char* name, bool positive) {
    const double v = g.attribute_double(name);
    if (!std::isfinite(v) || (positive && !(v > 0)))
      throw io::InputError(g.where() + "@" + name + " = " + io::message_number(v) + ": expected a finite number" +
                           (positive ? " > 0" : ""));
    return v;
  };
  st.width = finite("width", true);
  st.mean_radius = finite("mean_radius", true);
  st.y_lo = finite("y_lo", false);
  st.y_hi = finite("y_hi", false);
  if (!(st.y_hi > st.y_lo))
    throw io::InputError(g.where() + "@y_hi = " + io::message_number(st.y_hi) +
                         ": expected above @y_lo = " + io::message_number(st.y_lo));
  st.nx = static_cast<int>(count(g, "nx", 1, 4096));
  st.ny = static_cast<int>(count(g, "ny", 1, 4096));
  st.profile_bins = static_cast<int>(count(g, "profile_bins", 1, 100000));
  st.samples = count(g, "samples", 0, std::numeric_limits<std::int64_t>::max());
  st.grid_samples = count(g, "grid_samples", 0, st.samples);
  st.batch = count(g, "batch", -1, std::numeric_limits<std::int64_t>::max());
  st.batch_samples = count(g, "batch_samples", 0, st.samples);
  // result() divides the grid's sums by grid_samples: one sample of the grid every
  // grid_every, from the first, so it is 0 only with no sample at all.
  if ((st.samples > 0) != (st.grid_samples > 0))
    bad(g.where() + "/grid_samples", st.grid_samples, "> 0 when samples > 0, 0 otherwise");
  if (st.batch_samples > 0 && st.batch < 0) bad(g.where() + "/batch", st.batch, ">= 0 with batch_samples > 0");
  st.batch_step = g.attribute_double("batch_step");
  st.batch_time = g.attribute_double("batch_time");
  st.batch_strain = g.attribute_double("batch_strain");
  const std::size_t grid_nodes = static_cast<std::size_t>(st.nx) * static_cast<std::size_t>(st.ny);
  const std::size_t bins = static_cast<std::size_t>(st.profile_bins);
  st.grid_total = read_sums(g, "grid_total", grid_nodes);
  st.profile_total = read_sums(g, "profile_total", bins);
  st.batch_profile = read_sums(g, "batch_profile", bins);
  const io::Hdf5Object b = g.open_group("batches");
  const std::vector<double> closed = b.read<double>("profile_sums");
  st.batch_counts = b.read<std::int64_t>("count");
  const auto index = b.read<std::int64_t>("index"), step = b.read<std::int64_t>("step");
  const auto time = b.read<double>("time"), strain = b.read<double>("shear_strain");
  const auto known = b.read<std::int64_t>("sliding_velocity_known");
  const std::size_t n = st.batch_counts.size();
  if (closed.size() != n * bins * sum_count || index.size() != n || step.size() != n || time.size() != n ||
      strain.size() != n || known.size() != n)
    throw io::InputError(b.where() + ": the batches' datasets disagree in length (" + std::to_string(n) + " counts, " +
                         std::to_string(closed.size()) + " profile sums for " + std::to_string(bins) + " bins)");
  // Every sample is in one batch: the closed ones' counts and the open one's add up.
  std::int64_t in_batches = st.batch_samples;
  for (std::size_t k = 0; k < n; ++k) {
    if (st.batch_counts[k] < 1 || st.batch_counts[k] > st.samples)
      bad(b.where() + "/count[" + std::to_string(k) + "]", st.batch_counts[k],
          "in [1, samples = " + std::to_string(st.samples) + "]");
    if (index[k] < 0) bad(b.where() + "/index[" + std::to_string(k) + "]", index[k], ">= 0");
    in_batches += st.batch_counts[k];
  }
  if (in_batches != st.samples)
    bad(g.where() + "/samples", st.samples,
        "the samples of the batches, " + std::to_string(in_batches) + " (batches/count and batch_samples)");
  for (std::size_t k = 0; k < n; ++k) {
    FieldSums s(bins);
    std::copy(closed.begin() + static_cast<std::ptrdiff_t>(k * bins * sum_count),
              closed.begin() + static_cast<std::ptrdiff_t>((k + 1) * bins * sum_count), s.value.begin());
    s.sliding_velocity_known = known[k] != 0;
    st.batch_profiles.push_back(std::move(s));
    st.batch_info.push_back(SnapshotInfo{static_cast<std::size_t>(index[k]), static_cast<long long>(step[k]), time[k],
                                         strain[k], static_cast<int>(dem::Stage::shear)});
  }
  return st;
}

void write_in_run_fields(const std::filesystem::path& path, const InRunFields& fields, const CoarseGrainResult& result,
                         const std::string& source, const std::string& run_id) {
  const InRunFieldOptions& o = fields.options();
  std::ostringstream text;
  text << "gouge dem in-run fields: every " << o.interval << " steps of the shear stage, strain " << o.strain_from
       << " to " << o.strain_to << ", " << o.batches << " batches, " << fields.samples()
       << " samples (the 2D grid every " << o.grid_every << "th: " << fields.state().grid_samples << ")";
  write_fields_file(path, result, source, run_id, text.str());
}

}  // namespace gouge::homogenization
