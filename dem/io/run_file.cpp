#include "run_file.hpp"

#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>
#include <utility>
#include <string>

#include "dem/contact_laws.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

namespace gouge::io {
namespace {

using dem::Sample;
using dem::series_fields;

// The kinematics columns only when measured, the rolling dissipation only with rolling
// resistance on (so that a scene without it writes the file it always wrote).
void write_series(const Hdf5Object& group, const dem::TimeSeries& series, bool kinematics, bool rolling, bool budget) {
  for (const auto& f : series_fields)
    if ((kinematics || !f.kinematics) && (rolling || !f.rolling) && (budget || !f.budget))
      group.write(std::string(f.name), dem::column(series, f.member));
  group.set_attribute("contact_kinematics", static_cast<std::int64_t>(kinematics));
}

dem::TimeSeries read_series(const Hdf5Object& group) {
  dem::TimeSeries series;
  bool first = true;
  for (const auto& f : series_fields) {
    if ((f.kinematics || f.rolling || f.budget) && !group.exists(std::string(f.name))) continue;
    const std::vector<double> c = group.read<double>(std::string(f.name));
    if (first) series.resize(c.size());
    first = false;
    if (c.size() != series.size()) throw std::runtime_error("time series columns differ in length in " + group.where());
    for (std::size_t i = 0; i < c.size(); ++i) series[i].*(f.member) = c[i];
  }
  return series;
}

template <class T>
std::vector<T> interleave(const std::vector<T>& a, const std::vector<T>& b) {
  std::vector<T> out(2 * a.size());
  for (std::size_t i = 0; i < a.size(); ++i) {
    out[2 * i] = a[i];
    out[2 * i + 1] = b[i];
  }
  return out;
}

template <class T>
void split(const std::vector<T>& in, std::vector<T>& a, std::vector<T>& b) {
  a.resize(in.size() / 2);
  b.resize(in.size() / 2);
  for (std::size_t i = 0; i < a.size(); ++i) {
    a[i] = in[2 * i];
    b[i] = in[2 * i + 1];
  }
}

// The elastic probe's result (docs/data-format.md, /probe), as attributes of `g`; the
// same names in run.h5 and in the checkpoint.
constexpr std::pair<const char*, double dem::ProbeResult::*> probe_attributes[] = {
    {"shear_modulus", &dem::ProbeResult::shear_modulus},
    {"shear_modulus_err", &dem::ProbeResult::shear_modulus_err},
    {"constrained_modulus", &dem::ProbeResult::constrained_modulus},
    {"constrained_modulus_err", &dem::ProbeResult::constrained_modulus_err},
    {"poisson_ratio", &dem::ProbeResult::poisson_ratio},
    {"poisson_ratio_err", &dem::ProbeResult::poisson_ratio_err},
    {"shear_strain", &dem::ProbeResult::shear_strain},
    {"pressure_step", &dem::ProbeResult::pressure_step},
    {"gap", &dem::ProbeResult::gap},
    {"pressure", &dem::ProbeResult::pressure},
    {"hysteresis", &dem::ProbeResult::hysteresis},
    {"void_ratio_change", &dem::ProbeResult::void_ratio_change},
    {"coordination_change", &dem::ProbeResult::coordination_change},
};

void write_probe(const Hdf5Object& g, const dem::ProbeResult& r) {
  for (const auto& [name, member] : probe_attributes) g.set_attribute(name, r.*member);
}

dem::ProbeResult read_probe(const Hdf5Object& g) {
  dem::ProbeResult r;
  r.measured = true;
  for (const auto& [name, member] : probe_attributes) r.*member = g.attribute_double(name);
  return r;
}

// The probe's holds in a checkpoint: one row per hold.
void write_probe_holds(const Hdf5Object& g, const std::array<dem::ProbeHold, dem::probe_hold_count>& holds) {
  std::vector<double> stress, stress_err, gap, gap_err, void_ratio, coordination;
  std::vector<std::int64_t> stress_blocks, gap_blocks;
  for (const dem::ProbeHold& h : holds) {
    stress.push_back(h.stress.mean);
    stress_err.push_back(h.stress.error);
    stress_blocks.push_back(static_cast<std::int64_t>(h.stress.blocks));
    gap.push_back(h.gap.mean);
    gap_err.push_back(h.gap.error);
    gap_blocks.push_back(static_cast<std::int64_t>(h.gap.blocks));
    void_ratio.push_back(h.void_ratio);
    coordination.push_back(h.coordination);
  }
  g.write("hold_stress", stress);
  g.write("hold_stress_err", stress_err);
  g.write("hold_stress_blocks", stress_blocks);
  g.write("hold_gap", gap);
  g.write("hold_gap_err", gap_err);
  g.write("hold_gap_blocks", gap_blocks);
  g.write("hold_void_ratio", void_ratio);
  g.write("hold_coordination", coordination);
}

// A checkpoint that does not hold together (DESIGN.md, "A reader trusts nothing"): exit 2,
// naming the file and the dataset or attribute ("FILE:cell/particles/free_count"), its
// value and what was expected.
[[noreturn]] void corrupt(const std::string& where, const std::string& value, const std::string& expected) {
  throw InputError("the checkpoint's " + where + " = " + value + ": expected " + expected);
}

std::string range_text(std::int64_t lo, std::int64_t hi) {
  if (hi == std::numeric_limits<std::int64_t>::max()) return ">= " + std::to_string(lo);
  return "an integer in [" + std::to_string(lo) + ", " + std::to_string(hi) + "]";
}

// An integer attribute, checked to lie in [lo, hi] before it is cast or used.
std::int64_t int_attribute(const Hdf5Object& g, const std::string& name, std::int64_t lo,
                           std::int64_t hi = std::numeric_limits<std::int64_t>::max(), const std::string& why = "") {
  const std::int64_t v = g.attribute_int(name);
  if (v < lo || v > hi) corrupt(g.where() + "/" + name, std::to_string(v), range_text(lo, hi) + why);
  return v;
}

void read_probe_holds(const Hdf5Object& g, std::array<dem::ProbeHold, dem::probe_hold_count>& holds) {
  const auto stress = g.read<double>("hold_stress"), stress_err = g.read<double>("hold_stress_err");
  const auto gap = g.read<double>("hold_gap"), gap_err = g.read<double>("hold_gap_err");
  const auto stress_blocks = g.read<std::int64_t>("hold_stress_blocks");
  const auto gap_blocks = g.read<std::int64_t>("hold_gap_blocks");
  const auto void_ratio = g.read<double>("hold_void_ratio"), coordination = g.read<double>("hold_coordination");
  const std::pair<const char*, std::size_t> lengths[] = {{"hold_stress", stress.size()},
                                                         {"hold_stress_err", stress_err.size()},
                                                         {"hold_gap", gap.size()},
                                                         {"hold_gap_err", gap_err.size()},
                                                         {"hold_stress_blocks", stress_blocks.size()},
                                                         {"hold_gap_blocks", gap_blocks.size()},
                                                         {"hold_void_ratio", void_ratio.size()},
                                                         {"hold_coordination", coordination.size()}};
  for (const auto& [name, size] : lengths)
    if (size != holds.size())
      corrupt(g.where() + "/" + name + " length", std::to_string(size),
              std::to_string(holds.size()) + " rows, one per hold of the elastic probe");
  for (std::size_t k = 0; k < holds.size(); ++k) {
    for (const auto& [name, value] :
         {std::pair{"hold_stress", stress[k]}, std::pair{"hold_stress_err", stress_err[k]},
          std::pair{"hold_gap", gap[k]}, std::pair{"hold_gap_err", gap_err[k]},
          std::pair{"hold_void_ratio", void_ratio[k]}, std::pair{"hold_coordination", coordination[k]}})
      if (!std::isfinite(value))
        corrupt(g.where() + "/" + name + "[" + std::to_string(k) + "]", message_number(value), "a finite number");
    for (const auto& [name, value] :
         {std::pair{"hold_stress_blocks", stress_blocks[k]}, std::pair{"hold_gap_blocks", gap_blocks[k]}})
      if (value < 0)
        corrupt(g.where() + "/" + name + "[" + std::to_string(k) + "]", std::to_string(value), ">= 0 blocks");
    holds[k].stress = {stress[k], stress_err[k], static_cast<std::size_t>(stress_blocks[k])};
    holds[k].gap = {gap[k], gap_err[k], static_cast<std::size_t>(gap_blocks[k])};
    holds[k].void_ratio = void_ratio[k];
    holds[k].coordination = coordination[k];
  }
}

}  // namespace

std::string snapshot_name(std::size_t index) {
  char name[32];
  std::snprintf(name, sizeof name, "%06zu", index);
  return name;
}

void write_snapshot(const Hdf5Object& g, const dem::Snapshot& s) {
  g.set_attribute("step", static_cast<std::int64_t>(s.step));
  g.set_attribute("time", s.time);
  g.set_attribute("shear_strain", s.shear_strain);
  g.set_attribute("stage", static_cast<std::int64_t>(s.stage));
  const Hdf5Object p = g.create_group("particles");
  p.write("position", interleave(s.x, s.y), 2);
  p.write("radius", s.radius);
  p.write("velocity", interleave(s.vx, s.vy), 2);
  p.write("spin", s.spin);
  p.write("displacement", interleave(s.displacement_x, s.displacement_y), 2);
  p.write("kind", s.kind);
  const Hdf5Object c = g.create_group("contacts");
  c.write("pair", interleave(s.contact_i, s.contact_j), 2);
  c.write("normal_force", s.normal_force);
  c.write("tangential_force", s.tangential_force);
  c.write("tangential_displacement", s.tangential_displacement);
  c.write("sliding", s.sliding);
  if (!s.contact_moment.empty()) c.write("moment", s.contact_moment);
  if (!s.cosserat_rotation.empty()) {
    p.write("cosserat_rotation", s.cosserat_rotation);
    c.write("objective_velocity", interleave(s.objective_i, s.objective_j), 2);
    c.write("rigid_body_velocity", s.rigid_body);
    c.write("branch_rotation", s.branch_rotation);
    c.write("cosserat_rotation", interleave(s.cosserat_i, s.cosserat_j), 2);
    c.write("rolling", s.rolling);
    c.write("dislocation", s.dislocation);
    c.write("sliding_velocity", s.sliding_velocity);
    c.write("antithetic", s.antithetic);
  }
}

namespace {

// run.h5's snapshots read trusting nothing (DESIGN.md, "A reader trusts nothing";
// layout: docs/data-format.md, "/snapshots/NNNNNN"): each dataset's extents are checked
// against the disk count N (the length of particles/radius) or the contact count C (of
// contacts/normal_force) before it is read, the numbers are checked finite, radii
// positive, kinds 0 to 2 and contact partners i < j < N. A file that does not hold
// together throws InputError naming the file, the dataset and what was expected (exit 2):
// "RUN.h5: /snapshots/000003/particles/position[5, 0] = nan: expected a finite number".

// One group of a snapshot ("particles", "contacts") and its datasets.
class SnapshotPart {
 public:
  SnapshotPart(const std::string& file, const Hdf5Object& snapshot, const std::string& path, const std::string& part)
      : file_(file), path_(path + "/" + part) {
    if (!snapshot.exists(part)) refuse("", "is missing");
    group_ = snapshot.open_group(part);
  }

  [[noreturn]] void refuse(const std::string& item, const std::string& what) const {
    throw InputError(file_ + ": " + path_ + (item.empty() ? "" : "/" + item) + " " + what);
  }
  bool has(const std::string& name) const { return group_.exists(name); }

  // The length of a one-dimensional dataset (a count for the others).
  std::size_t length(const std::string& name, const std::string& counted) const {
    const std::vector<std::size_t> e = extents(name);
    if (e.size() != 1) refuse(name, "has extents " + extents_text(e) + ", expected one value per " + counted);
    return e[0];
  }

  // `name`, checked to be rows × columns (columns 1: one-dimensional) before it is read;
  // `why` says where `rows` comes from.
  template <class T>
  std::vector<T> read(const std::string& name, std::size_t rows, std::size_t columns, const std::string& why) const {
    const std::vector<std::size_t> e = extents(name);
    const std::vector<std::size_t> expected =
        columns == 1 ? std::vector<std::size_t>{rows} : std::vector<std::size_t>{rows, columns};
    if (e != expected)
      refuse(name, "has extents " + extents_text(e) + ", expected " + extents_text(expected) + " (" + why + ")");
    return group_.read<T>(name);
  }

  // A double dataset read as above, every value finite.
  std::vector<double> finite(const std::string& name, std::size_t rows, std::size_t columns,
                             const std::string& why) const {
    std::vector<double> v = read<double>(name, rows, columns, why);
    for (std::size_t k = 0; k < v.size(); ++k)
      if (!std::isfinite(v[k]))
        refuse(element(name, k, columns), "= " + message_number(v[k]) + ": expected a finite number");
    return v;
  }

  // "position[5, 0]": element k of a dataset of `columns` columns.
  static std::string element(const std::string& name, std::size_t k, std::size_t columns) {
    return name + "[" +
           (columns == 1 ? std::to_string(k) : std::to_string(k / columns) + ", " + std::to_string(k % columns)) + "]";
  }

 private:
  std::vector<std::size_t> extents(const std::string& name) const {
    if (!group_.exists(name)) refuse(name, "is missing");
    return group_.extents(name);
  }
  const std::string& file_;
  std::string path_;
  Hdf5Object group_;
};

// `disks`: the disk count of the snapshots before (0 for the first).
dem::Snapshot read_snapshot(const std::string& file, const Hdf5Object& g, const std::string& path, SnapshotParts parts,
                            std::size_t disks) {
  const auto refuse = [&](const std::string& item, const std::string& what) {
    throw InputError(file + ": " + path + item + " " + what);
  };
  dem::Snapshot s;
  for (const char* a : {"step", "time", "shear_strain", "stage"})
    if (!g.has_attribute(a)) refuse(std::string("@") + a, "is missing");
  constexpr std::int64_t max_steps = std::int64_t{1} << 52;
  s.step = g.attribute_int("step");
  if (s.step < 0 || s.step > max_steps) refuse("@step", "= " + std::to_string(s.step) + ": expected in [0, 2^52]");
  s.time = g.attribute_double("time");
  if (!std::isfinite(s.time)) refuse("@time", "= " + message_number(s.time) + ": expected a finite number");
  s.shear_strain = g.attribute_double("shear_strain");
  if (!std::isfinite(s.shear_strain))
    refuse("@shear_strain", "= " + message_number(s.shear_strain) + ": expected a finite number");
  const std::int64_t stage = g.attribute_int("stage");
  if (stage < 0 || stage > static_cast<std::int64_t>(dem::Stage::probe))
    refuse("@stage",
           "= " + std::to_string(stage) + ": expected 0 compression, 1 relaxation, 2 shear, 3 finished or 4 probe");
  s.stage = static_cast<int>(stage);

  const SnapshotPart p(file, g, path, "particles");
  // The disks index with 32 bits (the contacts' pair).
  constexpr std::size_t max_disks = std::numeric_limits<std::uint32_t>::max() - 1;
  const std::size_t n = p.length("radius", "disk");
  if (n == 0 || n > max_disks)
    p.refuse("radius", "has " + std::to_string(n) + " values: expected 1 to " + std::to_string(max_disks) + " disks");
  if (disks > 0 && n != disks)
    p.refuse("radius", "has " + std::to_string(n) + " values: expected " + std::to_string(disks) +
                           " disks as in /snapshots/000000 (the same disks in every snapshot)");
  const std::string per_disk = "one row per disk of particles/radius, " + std::to_string(n);
  s.radius = p.finite("radius", n, 1, per_disk);
  for (std::size_t k = 0; k < n; ++k)
    if (!(s.radius[k] > 0))
      p.refuse(SnapshotPart::element("radius", k, 1), "= " + message_number(s.radius[k]) + ": expected a radius > 0");
  split(p.finite("position", n, 2, per_disk), s.x, s.y);
  split(p.finite("velocity", n, 2, per_disk), s.vx, s.vy);
  s.spin = p.finite("spin", n, 1, per_disk);
  s.kind = p.read<std::uint8_t>("kind", n, 1, per_disk);
  for (std::size_t k = 0; k < n; ++k)
    if (s.kind[k] > 2)
      p.refuse(SnapshotPart::element("kind", k, 1),
               "= " + std::to_string(s.kind[k]) + ": expected 0 (free), 1 (bottom plate) or 2 (top plate)");
  if (parts == SnapshotParts::disks) return s;

  split(p.finite("displacement", n, 2, per_disk), s.displacement_x, s.displacement_y);
  const SnapshotPart c(file, g, path, "contacts");
  const std::size_t m = c.length("normal_force", "contact");
  const std::string per_contact = "one row per contact of contacts/normal_force, " + std::to_string(m);
  split(c.read<std::uint32_t>("pair", m, 2, per_contact), s.contact_i, s.contact_j);
  for (std::size_t k = 0; k < m; ++k) {
    if (s.contact_j[k] >= n)
      c.refuse(SnapshotPart::element("pair", 2 * k + 1, 2),
               "= " + std::to_string(s.contact_j[k]) + ": expected a disk index below " + std::to_string(n));
    if (s.contact_i[k] >= s.contact_j[k])
      c.refuse(SnapshotPart::element("pair", 2 * k, 2), "= " + std::to_string(s.contact_i[k]) +
                                                            ": expected a disk index below its partner's, " +
                                                            std::to_string(s.contact_j[k]) + " (pairs i < j)");
  }
  s.normal_force = c.finite("normal_force", m, 1, per_contact);
  s.tangential_force = c.finite("tangential_force", m, 1, per_contact);
  s.tangential_displacement = c.finite("tangential_displacement", m, 1, per_contact);
  s.sliding = c.read<std::uint8_t>("sliding", m, 1, per_contact);
  if (c.has("moment")) s.contact_moment = c.finite("moment", m, 1, per_contact);
  if (p.has("cosserat_rotation")) {
    s.cosserat_rotation = p.finite("cosserat_rotation", n, 1, per_disk);
    split(c.finite("objective_velocity", m, 2, per_contact), s.objective_i, s.objective_j);
    s.rigid_body = c.finite("rigid_body_velocity", m, 1, per_contact);
    s.branch_rotation = c.finite("branch_rotation", m, 1, per_contact);
    split(c.finite("cosserat_rotation", m, 2, per_contact), s.cosserat_i, s.cosserat_j);
    s.rolling = c.finite("rolling", m, 1, per_contact);
    s.dislocation = c.finite("dislocation", m, 1, per_contact);
    s.sliding_velocity = c.finite("sliding_velocity", m, 1, per_contact);
    s.antithetic = c.read<std::uint8_t>("antithetic", m, 1, per_contact);
  }
  return s;
}

// The snapshots of a run file whose format has been checked: numbered from 000000 without
// gaps, in time order, every one with the disks of the first.
std::vector<dem::Snapshot> read_checked_snapshots(const std::string& name, const Hdf5Object& file,
                                                  std::int64_t up_to_step, SnapshotParts parts) {
  std::vector<dem::Snapshot> out;
  if (!file.exists("snapshots")) return out;
  const Hdf5Object snaps = file.open_group("snapshots");
  const std::vector<std::string> children = snaps.children();
  std::size_t disks = 0;
  std::int64_t last_step = -1;
  for (std::size_t k = 0; k < children.size(); ++k) {
    const std::string path = "/snapshots/" + children[k];
    if (children[k] != snapshot_name(k))
      throw InputError(name + ": " + path + " is not the snapshot expected next, /snapshots/" + snapshot_name(k) +
                       " (snapshots are numbered from 000000 without gaps)");
    dem::Snapshot s = read_snapshot(name, snaps.open_group(children[k]), path, parts, disks);
    disks = s.radius.size();
    if (s.step < last_step)
      throw InputError(name + ": " + path + "@step = " + std::to_string(s.step) +
                       ": expected >= the step of the snapshot before, " + std::to_string(last_step) +
                       " (snapshots in time order)");
    last_step = s.step;
    if (s.step <= up_to_step) out.push_back(std::move(s));
  }
  return out;
}

}  // namespace

RunSummary summarize(const dem::Protocol& run, std::string status) {
  RunSummary s;
  s.critical = dem::critical_state(run.series(), run.scene().loading.shear_velocity);
  s.status = std::move(status);
  // A finished run whose energy audit does not close is not trusted (docs/physics.md,
  // "Energy audit"): its figures stay in the file, its status says why not to use them.
  if (s.status == "finished") {
    const std::string failure =
        dem::energy_audit_failure(s.critical, run.scene().integration.time_step, dem::contact_duration(run.scene()));
    if (!failure.empty()) s.status = "unreliable: " + failure;
  }
  s.relaxed = run.state().relaxed;
  s.steps = run.cell().state().totals.steps;
  return s;
}

void write_run_file(const std::filesystem::path& path, const std::string& parameters_text, const dem::Protocol& run,
                    const RunSummary& summary, const std::vector<dem::Snapshot>& snapshots, const std::string& run_id) {
  const auto& p = run.cell().state().particles;
  const RunContents contents{run.scene(),
                             run.series(),
                             p.free_count,
                             p.size() - p.free_count,
                             run.state().probe.measured ? &run.state().probe : nullptr,
                             run.scene().output.contact_kinematics,
                             run.scene().output.dissipation_budget,
                             {},
                             {}};
  write_run_file(path, parameters_text, contents, summary, snapshots, run_id);
}

void write_run_file(const std::filesystem::path& path, const std::string& parameters_text, const RunContents& run,
                    const RunSummary& summary, const std::vector<dem::Snapshot>& snapshots, const std::string& run_id) {
  write_hdf5_atomically(
      path, "gouge-dem-run 1",
      [&](const Hdf5Object& file) {
        file.set_attribute(run_id_attribute, run_id);
        file.set_attribute("parameters", parameters_text);
        if (!run.engine.empty()) file.set_attribute("engine", run.engine);

        const auto& sc = run.scene;
        const double L = sc.cell.length, v0 = sc.loading.shear_velocity, p0 = sc.loading.pressure;
        const double t_c = L / v0;
        const Hdf5Object ts = file.create_group("timeseries");
        write_series(ts, run.series, run.series_kinematics, sc.material.rolling.friction > 0, run.series_budget);
        if (!run.unmeasured.empty()) {
          std::string list;
          for (const std::string& c : run.unmeasured) list += (list.empty() ? "" : " ") + c;
          ts.set_attribute("not_measured", list);
        }
        ts.set_attribute("t_c", t_c);
        ts.set_attribute("h0", L * p0 * v0 * t_c);
        ts.set_attribute("a0", L / (t_c * t_c));
        ts.set_attribute("cell_length", L);
        ts.set_attribute("pressure", p0);
        ts.set_attribute("shear_velocity", v0);
        // The material constants a reader needs without parsing the parameter text
        // (the coarse-graining's masses and moments of inertia).
        ts.set_attribute("density", sc.material.density);
        ts.set_attribute("mean_radius", sc.material.contact.mean_radius);
        ts.set_attribute("rotation", static_cast<std::int64_t>(sc.material.rotation));

        const Hdf5Object sum = file.create_group("summary");
        const auto& cs = summary.critical;
        sum.set_attribute("mu_s", cs.mu_s.mean);
        sum.set_attribute("mu_s_err", cs.mu_s.error);
        sum.set_attribute("mu_h", cs.mu_h.mean);
        sum.set_attribute("mu_h_err", cs.mu_h.error);
        sum.set_attribute("energy_residual", cs.energy_residual);
        sum.set_attribute("plate_work", cs.plate_work);
        sum.set_attribute("critical_state_start_strain", cs.start_strain);
        sum.set_attribute("critical_state_samples", static_cast<std::int64_t>(cs.samples));
        sum.set_attribute("mean_force_normal", cs.mean_force_normal);
        if (run.series_kinematics) {
          const std::pair<const char*, const dem::MeanWithError*> kin[] = {
              {"mean_abs_rolling", &cs.mean_abs_rolling},
              {"mean_abs_dislocation", &cs.mean_abs_dislocation},
              {"mean_abs_sliding", &cs.mean_abs_sliding},
              {"mean_abs_rigid_body", &cs.mean_abs_rigid_body},
              {"antithetic_fraction", &cs.antithetic_fraction}};
          for (const auto& [name, value] : kin) {
            sum.set_attribute(name, value->mean);
            sum.set_attribute(std::string(name) + "_err", value->error);
          }
        }
        sum.set_attribute("status", summary.status);
        sum.set_attribute("relaxed", static_cast<std::int64_t>(summary.relaxed));
        sum.set_attribute("steps", summary.steps);
        sum.set_attribute("disks", static_cast<std::int64_t>(run.free_disks));
        sum.set_attribute("plate_disks", static_cast<std::int64_t>(run.plate_disks));

        // Only when the probe has run (absent without it, so such a run writes the file it always wrote).
        if (run.probe) write_probe(file.create_group("probe"), *run.probe);

        const Hdf5Object snaps = file.create_group("snapshots");
        for (std::size_t k = 0; k < snapshots.size(); ++k)
          write_snapshot(snaps.create_group(snapshot_name(k)), snapshots[k]);
      },
      // An imported run's unmeasured columns are NaN by design; everything else is checked by its importer.
      run.unmeasured.empty() ? Finite::required : Finite::not_required);
}

RunRecord read_run_record(const std::filesystem::path& path) {
  const std::string name = path.string();
  if (!std::filesystem::exists(path)) throw InputError("no such run file: " + name);
  RunRecord r;
  r.path = std::filesystem::absolute(path).string();
  try {
    const Hdf5Object file = open_file_read(path);
    if (!file.has_attribute("format"))
      throw InputError(name + " is not a Gouge run file (no root attribute format = 'gouge-dem-run 1')");
    if (const std::string format = file.attribute_string("format"); format != "gouge-dem-run 1")
      throw InputError(name + ": format is '" + format + "', expected 'gouge-dem-run 1' (a run file of gouge dem)");
    if (!file.exists("timeseries")) throw InputError(name + " has no /timeseries");
    r.run_id = run_id_of(file);
    const Hdf5Object ts = file.open_group("timeseries");
    for (const char* a : {"shear_velocity", "pressure", "cell_length"}) {
      if (!ts.has_attribute(a))
        throw InputError(name + ": /timeseries has no attribute '" + a + "' (written by an older gouge dem)");
      if (const double v = ts.attribute_double(a); !std::isfinite(v) || !(v > 0))
        throw InputError(name + ": /timeseries@" + a + " = " + message_number(v) + ": expected a finite number > 0");
    }
    r.shear_velocity = ts.attribute_double("shear_velocity");
    r.pressure = ts.attribute_double("pressure");
    r.cell_length = ts.attribute_double("cell_length");
    // One value per sample in every column (the length of /timeseries/stage), each
    // finite; checked before the columns are read.
    std::size_t samples = 0;
    std::array<std::vector<double>, 5> columns;
    constexpr std::array<const char*, 5> names = {"stage", "shear_strain", "mu_eff", "plate_top_y", "plate_bottom_y"};
    for (std::size_t c = 0; c < names.size(); ++c) {
      const std::string d = names[c];
      if (!ts.exists(d)) throw InputError(name + ": /timeseries has no dataset '" + d + "'");
      const std::vector<std::size_t> e = ts.extents(d);
      if (c == 0 && e.size() == 1) samples = e[0];
      if (e != std::vector<std::size_t>{samples}) {
        std::string text;
        for (std::size_t k = 0; k < e.size(); ++k) text += (k > 0 ? " x " : "") + std::to_string(e[k]);
        throw InputError(name + ": /timeseries/" + d + " has extents " + (e.empty() ? "of a scalar" : text) +
                         ", expected " + std::to_string(samples) + " (one value per sample, as /timeseries/stage)");
      }
      columns[c] = ts.read<double>(d);
      for (std::size_t i = 0; i < samples; ++i)
        if (!std::isfinite(columns[c][i]))
          throw InputError(name + ": /timeseries/" + d + "[" + std::to_string(i) +
                           "] = " + message_number(columns[c][i]) + ": expected a finite number");
    }
    const auto& [stage, strain, mu, top, bottom] = columns;
    // The void ratio is optional (the critical-state calibration's e0 and e_c): checked as
    // the others where the file has it.
    std::vector<double> void_ratio;
    if (ts.exists("void_ratio")) {
      if (ts.extents("void_ratio") != std::vector<std::size_t>{samples})
        throw InputError(name + ": /timeseries/void_ratio does not have " + std::to_string(samples) +
                         " values (one per sample, as /timeseries/stage)");
      void_ratio = ts.read<double>("void_ratio");
      for (std::size_t i = 0; i < samples; ++i)
        if (!std::isfinite(void_ratio[i]) || !(void_ratio[i] > 0))
          throw InputError(name + ": /timeseries/void_ratio[" + std::to_string(i) +
                           "] = " + message_number(void_ratio[i]) + ": expected a finite number > 0");
    }
    for (std::size_t i = 0; i < samples; ++i) {
      if (stage[i] != dem::stage_value(dem::Stage::shear)) continue;
      r.shear_strain.push_back(strain[i]);
      r.mu_eff.push_back(mu[i]);
      r.plate_top_y.push_back(top[i]);
      r.plate_bottom_y.push_back(bottom[i]);
      if (!void_ratio.empty()) r.void_ratio.push_back(void_ratio[i]);
    }
    // The cell's material and the summary (files before the material attributes: R0 = 1, rotating).
    if (ts.has_attribute("mean_radius")) r.mean_radius = ts.attribute_double("mean_radius");
    if (ts.has_attribute("rotation")) r.rotation = ts.attribute_int("rotation") != 0;
    if (file.exists("summary")) {
      const Hdf5Object summary = file.open_group("summary");
      r.has_summary = true;
      r.status = summary.attribute_string("status");
      r.mu_s = summary.attribute_double("mu_s");
      r.mu_s_err = summary.attribute_double("mu_s_err");
      r.critical_state_start_strain = summary.attribute_double("critical_state_start_strain");
    }
    // The moduli the calibration holds (the first six attributes) are required; the probe's
    // other figures are read where present (a file may predate some of them).
    if (file.exists("probe")) {
      const Hdf5Object g = file.open_group("probe");
      dem::ProbeResult p;
      p.measured = true;
      for (std::size_t k = 0; k < std::size(probe_attributes); ++k) {
        const auto& [attribute, member] = probe_attributes[k];
        if (k < 6 || g.has_attribute(attribute)) p.*member = g.attribute_double(attribute);
      }
      r.probe = p;
    }
  } catch (const InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw InputError(name + ": cannot be read as a run file: " + e.what());
  }
  if (r.shear_strain.size() < 2) throw InputError(name + " has no shear stage (no /timeseries rows of stage 2)");
  return r;
}

std::vector<dem::Snapshot> read_snapshots(const std::filesystem::path& run_file, std::int64_t up_to_step,
                                          SnapshotParts parts) {
  const std::string name = run_file.string();
  // Whatever HDF5 cannot read in it (a group that is a dataset, a type that does not
  // convert) makes the file bad input too (exit 2), as for the checkpoint.
  try {
    const Hdf5Object file = open_file_read(run_file);
    const std::string format = file.has_attribute("format") ? file.attribute_string("format") : "";
    if (format != "gouge-dem-run 1")
      throw InputError(name + ": format is '" + format + "', expected 'gouge-dem-run 1' (a run file of gouge dem)");
    return read_checked_snapshots(name, file, up_to_step, parts);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError(name + ": the snapshots cannot be read: " + e.what());
  }
}

dem::TimeSeries read_time_series(const std::filesystem::path& run_file) {
  const Hdf5Object file = open_file_read(run_file);
  return read_series(file.open_group("timeseries"));
}

void write_checkpoint(const std::filesystem::path& path, const std::string& parameters_text, const dem::Protocol& run,
                      const std::string& run_id, const std::function<void(const Hdf5Object& file)>& extra) {
  write_hdf5_atomically(
      path, "gouge-dem-checkpoint 1",
      [&](const Hdf5Object& file) {
        file.set_attribute(run_id_attribute, run_id);
        file.set_attribute("parameters", parameters_text);
        const dem::CellState& st = run.cell().state();

        const Hdf5Object p = file.create_group("cell/particles");
        const dem::Particles& q = st.particles;
        p.write("x", q.x);
        p.write("y", q.y);
        p.write("vx", q.vx);
        p.write("vy", q.vy);
        p.write("spin", q.spin);
        p.write("fx", q.fx);
        p.write("fy", q.fy);
        p.write("torque", q.torque);
        p.write("radius", q.radius);
        p.write("mass", q.mass);
        p.write("inertia", q.inertia);
        p.write("rest_offset", q.rest_offset);
        p.write("image", q.image);
        std::vector<std::uint8_t> kind;
        for (auto k : q.kind) kind.push_back(static_cast<std::uint8_t>(k));
        p.write("kind", kind);
        p.set_attribute("free_count", static_cast<std::int64_t>(q.free_count));
        p.set_attribute("bottom_count", static_cast<std::int64_t>(q.bottom_count));

        const Hdf5Object w = file.create_group("cell/walls");
        w.set_attribute("bottom_y", st.walls.bottom_y);
        w.set_attribute("top_y", st.walls.top_y);
        w.set_attribute("top_velocity", st.walls.top_velocity);
        w.set_attribute("top_force", st.walls.top_force);
        w.set_attribute("top_mass", st.walls.top_mass);
        w.set_attribute("load", st.walls.load);
        w.set_attribute("drive_velocity", st.walls.drive_velocity);

        const Hdf5Object l = file.create_group("cell/list");
        l.write("offsets", st.list.offsets);
        l.write("partner", st.list.partner);
        // The contact law's history, H values per pair (H = history_size; H = 1 is Δx_t alone).
        l.write("history", st.list.history);
        l.set_attribute("history_size", static_cast<std::int64_t>(st.list.history_size));
        l.write("x_at_build", st.list.x_at_build);
        l.write("y_at_build", st.list.y_at_build);
        l.set_attribute("skin", st.list.skin);
        l.set_attribute("builds", static_cast<std::int64_t>(st.list.builds));
        l.set_attribute("pairs_within_half_skin", static_cast<std::int64_t>(st.list.pairs_within_half_skin));
        l.set_attribute("built_at_step", st.list.built_at_step);
        l.set_attribute("displacement_rate", st.list.displacement_rate);

        const Hdf5Object t = file.create_group("cell/totals");
        t.set_attribute("frictional_dissipation", st.totals.frictional_dissipation);
        t.set_attribute("rolling_dissipation", st.totals.rolling_dissipation);
        t.set_attribute("viscous_dissipation", st.totals.viscous_dissipation);
        t.set_attribute("drive_work", st.totals.drive_work);
        t.set_attribute("shear_strain", st.totals.shear_strain);
        t.set_attribute("plate_offset", st.totals.plate_offset);
        t.set_attribute("time", st.totals.time);
        t.set_attribute("steps", static_cast<std::int64_t>(st.totals.steps));
        t.set_attribute("body_viscosity", st.body_viscosity);
        t.set_attribute("sum_tangential", st.plate_sums.tangential);
        t.set_attribute("sum_normal", st.plate_sums.normal);
        t.set_attribute("sum_steps", static_cast<std::int64_t>(st.plate_sums.steps));
        const Hdf5Object budget = file.create_group("cell/budget");
        for (const auto& b : dem::budget_totals) budget.set_attribute(std::string(b.name), st.budget.*b.member);
        // The sampled estimator's memory, so that a resumed run differences over the same interval.
        if (std::isfinite(st.budget.previous_time)) {
          budget.set_attribute("previous_time", st.budget.previous_time);
          const std::vector<std::int64_t> keys(st.budget.previous_pairs.begin(), st.budget.previous_pairs.end());
          budget.write("previous_pairs", keys);
          budget.write("previous_displacement", st.budget.previous_displacement);
        }

        const dem::ProtocolState& ps = run.state();
        const Hdf5Object g = file.create_group("protocol");
        g.set_attribute("stage", static_cast<std::int64_t>(ps.stage));
        g.set_attribute("stage_start_time", ps.stage_start_time);
        g.set_attribute("next_sample_step", static_cast<std::int64_t>(ps.next_sample_step));
        g.set_attribute("sample_interval", static_cast<std::int64_t>(ps.sample_interval));
        g.set_attribute("samples_in_stage", static_cast<std::int64_t>(ps.samples_in_stage));
        g.set_attribute("samples_per_snapshot", static_cast<std::int64_t>(ps.samples_per_snapshot));
        g.set_attribute("record_contacts_next", static_cast<std::int64_t>(ps.record_contacts_next));
        g.set_attribute("initial_top_y", ps.initial_top_y);
        g.set_attribute("tracer", static_cast<std::int64_t>(ps.tracer));
        g.set_attribute("relaxed", static_cast<std::int64_t>(ps.relaxed));
        g.write("reference_x", ps.reference_x);
        g.write("reference_y", ps.reference_y);
        // The elastic probe, once it has started (a run without it writes the checkpoint it always wrote).
        if (ps.stage == dem::Stage::probe || ps.probe.measured) {
          const Hdf5Object probe = g.create_group("probe");
          probe.set_attribute("start_step", static_cast<std::int64_t>(ps.probe_start_step));
          probe.set_attribute("load", ps.probe_load);
          probe.set_attribute("measured", static_cast<std::int64_t>(ps.probe.measured));
          write_probe_holds(probe, ps.probe_holds);
          if (ps.probe.measured) write_probe(probe.create_group("result"), ps.probe);
        }

        write_series(file.create_group("timeseries"), run.series(), true, true, true);
        if (extra) extra(file);
      },
      Finite::required);
}

namespace {

// Every length, index, count and enum of a checkpoint against the others (the scene's
// part is validate_checkpoint's). `file` prefixes the names of the datasets.
void check_consistent(const Checkpoint& c, const std::string& file) {
  const auto name = [&file](const std::string& dataset) { return file + ":" + dataset; };
  const dem::CellState& st = c.cell;
  const dem::Particles& q = st.particles;
  const std::size_t n = q.size();
  const auto length_is = [&](const std::string& dataset, std::size_t size, std::size_t expected, const char* what) {
    if (size != expected)
      corrupt(name(dataset) + " length", std::to_string(size), std::to_string(expected) + " " + what);
  };
  const auto each = [&](const std::string& dataset, const std::vector<double>& v, bool positive) {
    for (std::size_t i = 0; i < v.size(); ++i)
      if (!std::isfinite(v[i]) || (positive && !(v[i] > 0)))
        corrupt(name(dataset) + "[" + std::to_string(i) + "]", message_number(v[i]),
                positive ? "a finite number > 0" : "a finite number");
  };
  const auto finite = [&](const std::string& attribute, double v) {
    if (!std::isfinite(v)) corrupt(name(attribute), message_number(v), "a finite number");
  };
  const auto positive = [&](const std::string& attribute, double v) {
    if (!(std::isfinite(v) && v > 0)) corrupt(name(attribute), message_number(v), "a finite number > 0");
  };

  // The disks: every per-disk array has the length of x, kinds in the order free, bottom, top.
  const std::pair<const char*, const std::vector<double>*> per_disk[] = {
      {"x", &q.x},           {"y", &q.y},       {"vx", &q.vx},           {"vy", &q.vy},
      {"spin", &q.spin},     {"fx", &q.fx},     {"fy", &q.fy},           {"torque", &q.torque},
      {"radius", &q.radius}, {"mass", &q.mass}, {"inertia", &q.inertia}, {"rest_offset", &q.rest_offset}};
  for (const auto& [dataset, v] : per_disk) {
    const std::string full = std::string("cell/particles/") + dataset;
    length_is(full, v->size(), n, "values, one per disk (the length of cell/particles/x)");
    const std::string d = dataset;
    each(full, *v, d == "radius" || d == "mass" || d == "inertia");
  }
  length_is("cell/particles/image", q.image.size(), n, "values, one per disk (the length of cell/particles/x)");
  length_is("cell/particles/kind", q.kind.size(), n, "values, one per disk (the length of cell/particles/x)");
  for (std::size_t i = 0; i < n; ++i) {
    const dem::DiskKind expected = i < q.bottom_begin() ? dem::DiskKind::free
                                   : i < q.top_begin()  ? dem::DiskKind::bottom_plate
                                                        : dem::DiskKind::top_plate;
    if (q.kind[i] != expected)
      corrupt(name("cell/particles/kind[" + std::to_string(i) + "]"), std::to_string(static_cast<int>(q.kind[i])),
              std::to_string(static_cast<int>(expected)) +
                  " (0 free below free_count = " + std::to_string(q.free_count) +
                  ", then 1 for bottom_count = " + std::to_string(q.bottom_count) + " bottom plate disks, then 2)");
  }

  // The neighbour list: CSR rows of a half list, partner > i, ascending within a row,
  // no pair of two plate disks (dem/neighbor_list.hpp).
  const dem::NeighborList& l = st.list;
  length_is("cell/list/offsets", l.offsets.size(), n + 1, "offsets, one per disk and one more");
  if (l.offsets[0] != 0) corrupt(name("cell/list/offsets[0]"), std::to_string(l.offsets[0]), "0");
  for (std::size_t i = 0; i < n; ++i)
    if (l.offsets[i + 1] < l.offsets[i] || l.offsets[i + 1] > l.partner.size())
      corrupt(name("cell/list/offsets[" + std::to_string(i + 1) + "]"), std::to_string(l.offsets[i + 1]),
              "offsets ascending from " + std::to_string(l.offsets[i]) + " to at most the " +
                  std::to_string(l.partner.size()) + " pairs of cell/list/partner");
  if (l.offsets[n] != l.partner.size())
    corrupt(name("cell/list/offsets[" + std::to_string(n) + "]"), std::to_string(l.offsets[n]),
            "the length of cell/list/partner, " + std::to_string(l.partner.size()));
  for (std::size_t i = 0; i < n; ++i)
    for (std::uint32_t k = l.offsets[i]; k < l.offsets[i + 1]; ++k) {
      const std::uint32_t j = l.partner[k];
      const std::uint32_t after = k > l.offsets[i] ? l.partner[k - 1] : static_cast<std::uint32_t>(i);
      if (j <= after || j >= n)
        corrupt(name("cell/list/partner[" + std::to_string(k) + "]"), std::to_string(j),
                "a disk index in (" + std::to_string(after) + ", " + std::to_string(n) + ") in the row of disk " +
                    std::to_string(i) + " (a half list, rows ascending)");
      if (q.kind[i] != dem::DiskKind::free && q.kind[j] != dem::DiskKind::free)
        corrupt(name("cell/list/partner[" + std::to_string(k) + "]"), std::to_string(j),
                "no pair of two plate disks (disk " + std::to_string(i) + " is a plate disk too)");
    }
  length_is("cell/list/history", l.history.size(), l.partner.size() * l.history_size,
            "values, history_size per pair of cell/list/partner");
  each("cell/list/history", l.history, false);
  length_is("cell/list/x_at_build", l.x_at_build.size(), n, "values, one per disk");
  length_is("cell/list/y_at_build", l.y_at_build.size(), n, "values, one per disk");
  each("cell/list/x_at_build", l.x_at_build, false);
  each("cell/list/y_at_build", l.y_at_build, false);
  positive("cell/list/skin", l.skin);
  if (!(std::isfinite(l.displacement_rate) && l.displacement_rate >= 0))
    corrupt(name("cell/list/displacement_rate"), message_number(l.displacement_rate), "a finite number >= 0");
  if (l.pairs_within_half_skin > l.partner.size())
    corrupt(name("cell/list/pairs_within_half_skin"), std::to_string(l.pairs_within_half_skin),
            "at most the " + std::to_string(l.partner.size()) + " pairs of cell/list/partner");
  if (l.built_at_step < -1 || l.built_at_step > st.totals.steps)
    corrupt(name("cell/list/built_at_step"), std::to_string(l.built_at_step),
            "-1 (unknown) to the step count cell/totals/steps = " + std::to_string(st.totals.steps));

  // The walls and the totals.
  const dem::Walls& w = st.walls;
  for (const auto& [attribute, v] :
       {std::pair{"bottom_y", w.bottom_y}, std::pair{"top_y", w.top_y}, std::pair{"top_velocity", w.top_velocity},
        std::pair{"top_force", w.top_force}, std::pair{"load", w.load}, std::pair{"drive_velocity", w.drive_velocity}})
    finite(std::string("cell/walls/") + attribute, v);
  positive("cell/walls/top_mass", w.top_mass);
  if (!(w.gap() > 0))
    corrupt(name("cell/walls/top_y"), message_number(w.top_y),
            "above cell/walls/bottom_y = " + message_number(w.bottom_y));
  const dem::Totals& t = st.totals;
  for (const auto& [attribute, v] :
       {std::pair{"frictional_dissipation", t.frictional_dissipation},
        std::pair{"rolling_dissipation", t.rolling_dissipation},
        std::pair{"viscous_dissipation", t.viscous_dissipation}, std::pair{"drive_work", t.drive_work},
        std::pair{"shear_strain", t.shear_strain}, std::pair{"plate_offset", t.plate_offset}, std::pair{"time", t.time},
        std::pair{"body_viscosity", st.body_viscosity}, std::pair{"sum_tangential", st.plate_sums.tangential},
        std::pair{"sum_normal", st.plate_sums.normal}})
    finite(std::string("cell/totals/") + attribute, v);
  for (const auto& b : dem::budget_totals) finite("cell/budget/" + std::string(b.name), st.budget.*b.member);
  const dem::DissipationBudget& memory = st.budget;
  if (!std::isnan(memory.previous_time)) {
    finite("cell/budget@previous_time", memory.previous_time);
    if (memory.previous_time > st.totals.time)
      corrupt(name("cell/budget@previous_time"), message_number(memory.previous_time),
              "at most cell/totals@time = " + message_number(st.totals.time));
    length_is("cell/budget/previous_displacement", memory.previous_displacement.size(), memory.previous_pairs.size(),
              "values, one per key of cell/budget/previous_pairs");
    each("cell/budget/previous_displacement", memory.previous_displacement, false);
    for (std::size_t k = 0; k < memory.previous_pairs.size(); ++k)
      if (memory.previous_pairs[k] >= static_cast<std::uint64_t>(n) * n ||
          (k > 0 && memory.previous_pairs[k] <= memory.previous_pairs[k - 1]))
        corrupt(name("cell/budget/previous_pairs[" + std::to_string(k) + "]"), std::to_string(memory.previous_pairs[k]),
                "keys i n + j below n^2, strictly increasing");
  }
  if (t.time < 0) corrupt(name("cell/totals/time"), message_number(t.time), ">= 0");
  if (st.body_viscosity < 0) corrupt(name("cell/totals/body_viscosity"), message_number(st.body_viscosity), ">= 0");

  // The protocol: the next sample lies within one interval after the step count (the
  // run samples at equality, so a step count past it would never sample again).
  const dem::ProtocolState& ps = c.protocol;
  finite("protocol/stage_start_time", ps.stage_start_time);
  if (ps.stage_start_time > t.time)
    corrupt(name("protocol/stage_start_time"), message_number(ps.stage_start_time),
            "at most cell/totals/time = " + message_number(t.time));
  finite("protocol/initial_top_y", ps.initial_top_y);
  if (ps.stage != dem::Stage::finished &&
      (ps.next_sample_step <= t.steps || ps.next_sample_step - t.steps > ps.sample_interval))
    corrupt(name("protocol/next_sample_step"), std::to_string(ps.next_sample_step),
            "in (" + std::to_string(t.steps) + ", " + std::to_string(t.steps) + " + sample_interval " +
                std::to_string(ps.sample_interval) + "]: cell/totals/steps = " + std::to_string(t.steps));
  if (c.series.empty()) corrupt(name("timeseries length"), "0", "at least the run's first sample");
  if (static_cast<std::uint64_t>(ps.samples_in_stage) >= c.series.size())
    corrupt(name("protocol/samples_in_stage"), std::to_string(ps.samples_in_stage),
            "fewer than the " + std::to_string(c.series.size()) + " rows of /timeseries");
  if (ps.tracer >= q.free_count)
    corrupt(name("protocol/tracer"), std::to_string(ps.tracer),
            "a free disk, below free_count = " + std::to_string(q.free_count));
  const bool sheared = ps.stage == dem::Stage::shear || ps.stage == dem::Stage::finished;
  const std::size_t references = ps.reference_x.size();
  if (sheared ? references != n : references != 0 && references != n)
    corrupt(name("protocol/reference_x length"), std::to_string(ps.reference_x.size()),
            std::to_string(n) + " (one per disk)" + (sheared ? "" : " or 0"));
  length_is("protocol/reference_y", ps.reference_y.size(), ps.reference_x.size(),
            "values, as many as protocol/reference_x");
  each("protocol/reference_x", ps.reference_x, false);
  each("protocol/reference_y", ps.reference_y, false);
  if (ps.stage == dem::Stage::probe) {
    constexpr std::int64_t probe_samples = dem::probe_phases * dem::probe_samples_per_phase;
    if (ps.samples_in_stage >= probe_samples)
      corrupt(name("protocol/samples_in_stage"), std::to_string(ps.samples_in_stage),
              "fewer than the elastic probe's " + std::to_string(probe_samples) + " samples");
    if (ps.probe_start_step < 0 || ps.probe_start_step > t.steps ||
        ps.next_sample_step != ps.probe_start_step + (ps.samples_in_stage + 1) * ps.sample_interval)
      corrupt(name("protocol/probe/start_step"), std::to_string(ps.probe_start_step),
              "the step the probe began: protocol/next_sample_step - (samples_in_stage + 1) x sample_interval = " +
                  std::to_string(ps.next_sample_step - (ps.samples_in_stage + 1) * ps.sample_interval));
    positive("protocol/probe/load", ps.probe_load);
  }
}

// The file's contents, each integer range-checked before it is cast, then check_consistent.
Checkpoint read_and_check(const std::filesystem::path& path) {
  const Hdf5Object file = open_file_read(path);
  if (!file.has_attribute("format") || file.attribute_string("format") != "gouge-dem-checkpoint 1")
    throw InputError(path.string() + " is not a Gouge DEM checkpoint");
  Checkpoint c;
  c.parameters_text = file.attribute_string("parameters");
  c.run_id = run_id_of(file);
  dem::CellState& st = c.cell;

  // The disks index with 32 bits (the neighbour list); counts are checked before they are cast.
  constexpr std::int64_t max_disks = std::numeric_limits<std::uint32_t>::max() - 1;
  const Hdf5Object p = file.open_group("cell/particles");
  dem::Particles& q = st.particles;
  q.x = p.read<double>("x");
  if (q.x.empty() || q.x.size() > static_cast<std::size_t>(max_disks))
    corrupt(p.where() + "/x length", std::to_string(q.x.size()), "1 to " + std::to_string(max_disks) + " disks");
  const auto n = static_cast<std::int64_t>(q.x.size());
  q.y = p.read<double>("y");
  q.vx = p.read<double>("vx");
  q.vy = p.read<double>("vy");
  q.spin = p.read<double>("spin");
  q.fx = p.read<double>("fx");
  q.fy = p.read<double>("fy");
  q.torque = p.read<double>("torque");
  q.radius = p.read<double>("radius");
  q.mass = p.read<double>("mass");
  q.inertia = p.read<double>("inertia");
  q.rest_offset = p.read<double>("rest_offset");
  q.image = p.read<std::int32_t>("image");
  for (auto k : p.read<std::uint8_t>("kind")) q.kind.push_back(static_cast<dem::DiskKind>(k));
  q.free_count = static_cast<std::size_t>(int_attribute(p, "free_count", 1, n, " (the disks of cell/particles/x)"));
  q.bottom_count = static_cast<std::size_t>(int_attribute(
      p, "bottom_count", 0, n - static_cast<std::int64_t>(q.free_count), " (the disks after the free ones)"));

  const Hdf5Object w = file.open_group("cell/walls");
  st.walls.bottom_y = w.attribute_double("bottom_y");
  st.walls.top_y = w.attribute_double("top_y");
  st.walls.top_velocity = w.attribute_double("top_velocity");
  st.walls.top_force = w.attribute_double("top_force");
  st.walls.top_mass = w.attribute_double("top_mass");
  st.walls.load = w.attribute_double("load");
  st.walls.drive_velocity = w.attribute_double("drive_velocity");

  const Hdf5Object t = file.open_group("cell/totals");
  st.totals.frictional_dissipation = t.attribute_double("frictional_dissipation");
  if (t.has_attribute("rolling_dissipation")) st.totals.rolling_dissipation = t.attribute_double("rolling_dissipation");
  st.totals.viscous_dissipation = t.attribute_double("viscous_dissipation");
  st.totals.drive_work = t.attribute_double("drive_work");
  st.totals.shear_strain = t.attribute_double("shear_strain");
  st.totals.plate_offset = t.attribute_double("plate_offset");
  st.totals.time = t.attribute_double("time");
  // A checkpoint from before the budget has none: its totals start at 0.
  if (file.exists("cell/budget")) {
    const Hdf5Object budget = file.open_group("cell/budget");
    for (const auto& b : dem::budget_totals) st.budget.*b.member = budget.attribute_double(std::string(b.name));
    if (budget.has_attribute("previous_time")) {
      st.budget.previous_time = budget.attribute_double("previous_time");
      const std::vector<std::int64_t> keys = budget.read<std::int64_t>("previous_pairs");
      st.budget.previous_displacement = budget.read<double>("previous_displacement");
      st.budget.previous_pairs.clear();
      for (const std::int64_t k : keys) {
        if (k < 0) corrupt(budget.where() + "/previous_pairs", std::to_string(k), "keys i n + j >= 0");
        st.budget.previous_pairs.push_back(static_cast<std::uint64_t>(k));
      }
    }
  }
  // Bounded so that the step arithmetic (steps + intervals) cannot overflow.
  constexpr std::int64_t max_steps = std::int64_t{1} << 52;
  st.totals.steps = int_attribute(t, "steps", 0, max_steps);
  st.body_viscosity = t.attribute_double("body_viscosity");
  st.plate_sums.tangential = t.attribute_double("sum_tangential");
  st.plate_sums.normal = t.attribute_double("sum_normal");
  st.plate_sums.steps = int_attribute(t, "sum_steps", 0, max_steps);

  const Hdf5Object l = file.open_group("cell/list");
  st.list.offsets = l.read<std::uint32_t>("offsets");
  st.list.partner = l.read<std::uint32_t>("partner");
  if (l.exists("history")) {
    st.list.history = l.read<double>("history");
    st.list.history_size = static_cast<std::size_t>(int_attribute(l, "history_size", 1, 64));
  } else {  // files before the contact-law seam: Δx_t alone
    st.list.history = l.read<double>("tangential_displacement");
    st.list.history_size = 1;
  }
  st.list.x_at_build = l.read<double>("x_at_build");
  st.list.y_at_build = l.read<double>("y_at_build");
  st.list.skin = l.attribute_double("skin");
  st.list.builds = static_cast<std::uint64_t>(int_attribute(l, "builds", 0));
  if (l.has_attribute("built_at_step")) {  // files before the adaptive skin start it afresh
    st.list.pairs_within_half_skin = static_cast<std::uint64_t>(int_attribute(l, "pairs_within_half_skin", 0));
    st.list.built_at_step = int_attribute(l, "built_at_step", -1, max_steps);
    st.list.displacement_rate = l.attribute_double("displacement_rate");
  }

  const Hdf5Object g = file.open_group("protocol");
  dem::ProtocolState& ps = c.protocol;
  ps.stage = static_cast<dem::Stage>(int_attribute(g, "stage", 0, static_cast<std::int64_t>(dem::Stage::probe),
                                                   " (0 compression, 1 relaxation, 2 shear, 3 finished, 4 probe)"));
  ps.stage_start_time = g.attribute_double("stage_start_time");
  ps.next_sample_step = int_attribute(g, "next_sample_step", 1, 2 * max_steps);
  ps.sample_interval = int_attribute(g, "sample_interval", 1, max_steps);
  ps.samples_in_stage = int_attribute(g, "samples_in_stage", 0, max_steps);
  ps.samples_per_snapshot = int_attribute(g, "samples_per_snapshot", 1, max_steps);
  ps.record_contacts_next = g.attribute_int("record_contacts_next") != 0;
  ps.initial_top_y = g.attribute_double("initial_top_y");
  ps.tracer = static_cast<std::uint32_t>(int_attribute(g, "tracer", 0, n - 1, " (a disk)"));
  ps.relaxed = g.attribute_int("relaxed") != 0;
  ps.reference_x = g.read<double>("reference_x");
  ps.reference_y = g.read<double>("reference_y");
  if (g.exists("probe")) {  // checkpoints without it: no probe (or one from before it existed)
    const Hdf5Object probe = file.open_group("protocol/probe");
    ps.probe_start_step = int_attribute(probe, "start_step", 0, max_steps);
    ps.probe_load = probe.attribute_double("load");
    read_probe_holds(probe, ps.probe_holds);
    if (probe.attribute_int("measured") != 0) ps.probe = read_probe(probe.open_group("result"));
  } else if (ps.stage == dem::Stage::probe) {
    corrupt(g.where() + "/stage", "4 (probe)", "a group protocol/probe with the probe's state");
  }

  c.series = read_series(file.open_group("timeseries"));
  check_consistent(c, path.string());
  return c;
}

}  // namespace

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  // Whatever HDF5 cannot read in it (a dataset missing, a type that does not convert)
  // makes the file bad input too (exit 2).
  try {
    return read_and_check(path);
  } catch (const InputError&) {
    throw;
  } catch (const std::runtime_error& e) {
    throw InputError("cannot resume from the checkpoint " + path.string() + ": " + e.what());
  }
}

void validate_checkpoint(const Checkpoint& c, const dem::SceneParameters& scene, const std::filesystem::path& path) {
  const auto name = [&path](const std::string& dataset) { return path.string() + ":" + dataset; };
  const dem::Particles& q = c.cell.particles;
  if (q.free_count != static_cast<std::size_t>(scene.cell.disk_count))
    corrupt(name("cell/particles/free_count"), std::to_string(q.free_count),
            "the scene's 'Cell/Number of disks' = " + std::to_string(scene.cell.disk_count));
  const double L = scene.cell.length;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!(q.x[i] >= 0 && q.x[i] < L))
      corrupt(name("cell/particles/x[" + std::to_string(i) + "]"), message_number(q.x[i]),
              "in [0, " + message_number(L) + "), the scene's 'Cell/Cell length'");
  // Radii are drawn in [min, max] x R0 (dem/packing.cpp); a little slack for the rounding.
  const double R0 = scene.material.contact.mean_radius;
  const double r_min = scene.cell.min_radius_factor * R0, r_max = scene.cell.max_radius_factor * R0;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!(q.radius[i] >= r_min * (1 - 1e-9) && q.radius[i] <= r_max * (1 + 1e-9)))
      corrupt(name("cell/particles/radius[" + std::to_string(i) + "]"), message_number(q.radius[i]),
              "in [" + message_number(r_min) + ", " + message_number(r_max) +
                  "], the scene's radius factors x 'Mean radius'");
  // The disks stay between the walls (plate disks' centres within a radius of theirs).
  const dem::Walls& w = c.cell.walls;
  for (std::size_t i = 0; i < q.size(); ++i)
    if (!(q.y[i] >= w.bottom_y - 2 * r_max && q.y[i] <= w.top_y + 2 * r_max))
      corrupt(name("cell/particles/y[" + std::to_string(i) + "]"), message_number(q.y[i]),
              "between the walls cell/walls/bottom_y = " + message_number(w.bottom_y) +
                  " and top_y = " + message_number(w.top_y));
  // The gap never grows far beyond the loose packing's height (its start).
  const double loose =
      static_cast<double>(q.free_count) * dem::pi * r_max * r_max / (scene.cell.initial_solid_fraction * L) + 4 * r_max;
  if (!(w.gap() <= 10 * loose))
    corrupt(name("cell/walls/top_y"), message_number(w.top_y),
            "a gap of at most 10 x the loose packing's height " + message_number(loose));
  const dem::NeighborList& l = c.cell.list;
  if (!l.partner.empty() && l.history_size != dem::contact_history_size(scene.material))
    corrupt(name("cell/list/history_size"), std::to_string(l.history_size),
            std::to_string(dem::contact_history_size(scene.material)) + ", the history of the scene's contact law (" +
                dem::contact_law_name(scene.material) + ")");
}

}  // namespace gouge::io
