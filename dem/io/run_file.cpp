#include "run_file.hpp"

#include <array>
#include <cstdio>
#include <stdexcept>
#include <utility>
#include <string>

#include "io/hdf5_file.hpp"

namespace gouge::io {
namespace {

using dem::Sample;
using dem::series_fields;

// The kinematics columns only when measured, the rolling dissipation only with rolling
// resistance on (so that a scene without it writes the file it always wrote).
void write_series(const Hdf5Object& group, const dem::TimeSeries& series, bool kinematics, bool rolling) {
  for (const auto& f : series_fields)
    if ((kinematics || !f.kinematics) && (rolling || !f.rolling))
      group.write(std::string(f.name), dem::column(series, f.member));
  group.set_attribute("contact_kinematics", static_cast<std::int64_t>(kinematics));
}

dem::TimeSeries read_series(const Hdf5Object& group) {
  dem::TimeSeries series;
  for (const auto& f : series_fields) {
    if ((f.kinematics || f.rolling) && !group.exists(std::string(f.name))) continue;
    const std::vector<double> c = group.read<double>(std::string(f.name));
    if (series.empty()) series.resize(c.size());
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

void read_probe_holds(const Hdf5Object& g, std::array<dem::ProbeHold, dem::probe_hold_count>& holds) {
  const auto stress = g.read<double>("hold_stress"), stress_err = g.read<double>("hold_stress_err");
  const auto gap = g.read<double>("hold_gap"), gap_err = g.read<double>("hold_gap_err");
  const auto stress_blocks = g.read<std::int64_t>("hold_stress_blocks");
  const auto gap_blocks = g.read<std::int64_t>("hold_gap_blocks");
  const auto void_ratio = g.read<double>("hold_void_ratio"), coordination = g.read<double>("hold_coordination");
  if (stress.size() != holds.size() || gap.size() != holds.size() || void_ratio.size() != holds.size())
    throw std::runtime_error("the elastic probe's holds in " + g.where() + " are not " + std::to_string(holds.size()) +
                             " rows");
  for (std::size_t k = 0; k < holds.size(); ++k) {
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

dem::Snapshot read_snapshot(const Hdf5Object& g, SnapshotParts parts) {
  dem::Snapshot s;
  s.step = g.attribute_int("step");
  s.time = g.attribute_double("time");
  s.shear_strain = g.attribute_double("shear_strain");
  s.stage = static_cast<int>(g.attribute_int("stage"));
  const Hdf5Object p = g.open_group("particles");
  split(p.read<double>("position"), s.x, s.y);
  s.radius = p.read<double>("radius");
  split(p.read<double>("velocity"), s.vx, s.vy);
  s.spin = p.read<double>("spin");
  s.kind = p.read<std::uint8_t>("kind");
  if (parts == SnapshotParts::disks) return s;
  split(p.read<double>("displacement"), s.displacement_x, s.displacement_y);
  const Hdf5Object c = g.open_group("contacts");
  split(c.read<std::uint32_t>("pair"), s.contact_i, s.contact_j);
  s.normal_force = c.read<double>("normal_force");
  s.tangential_force = c.read<double>("tangential_force");
  s.tangential_displacement = c.read<double>("tangential_displacement");
  s.sliding = c.read<std::uint8_t>("sliding");
  if (c.exists("moment")) s.contact_moment = c.read<double>("moment");
  if (p.exists("cosserat_rotation")) {
    s.cosserat_rotation = p.read<double>("cosserat_rotation");
    split(c.read<double>("objective_velocity"), s.objective_i, s.objective_j);
    s.rigid_body = c.read<double>("rigid_body_velocity");
    s.branch_rotation = c.read<double>("branch_rotation");
    split(c.read<double>("cosserat_rotation"), s.cosserat_i, s.cosserat_j);
    s.rolling = c.read<double>("rolling");
    s.dislocation = c.read<double>("dislocation");
    s.sliding_velocity = c.read<double>("sliding_velocity");
    s.antithetic = c.read<std::uint8_t>("antithetic");
  }
  return s;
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
                    const RunSummary& summary, const std::vector<dem::Snapshot>& snapshots,
                    const std::string& run_id) {
  write_hdf5_atomically(path, "gouge-dem-run 1", [&](const Hdf5Object& file) {
    file.set_attribute(run_id_attribute, run_id);
    file.set_attribute("parameters", parameters_text);

    const auto& sc = run.scene();
    const double L = sc.cell.length, v0 = sc.loading.shear_velocity, p0 = sc.loading.pressure;
    const double t_c = L / v0;
    const Hdf5Object ts = file.create_group("timeseries");
    write_series(ts, run.series(), sc.output.contact_kinematics, sc.material.rolling.friction > 0);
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
    if (sc.output.contact_kinematics) {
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
    sum.set_attribute("disks", static_cast<std::int64_t>(run.cell().state().particles.free_count));
    sum.set_attribute("plate_disks", static_cast<std::int64_t>(run.cell().state().particles.size() -
                                                               run.cell().state().particles.free_count));

    // Only when the probe has run (absent without it, so such a run writes the file it always wrote).
    if (run.state().probe.measured) write_probe(file.create_group("probe"), run.state().probe);

    const Hdf5Object snaps = file.create_group("snapshots");
    for (std::size_t k = 0; k < snapshots.size(); ++k)
      write_snapshot(snaps.create_group(snapshot_name(k)), snapshots[k]);
  });
}

std::vector<dem::Snapshot> read_snapshots(const std::filesystem::path& run_file, std::int64_t up_to_step,
                                          SnapshotParts parts) {
  const Hdf5Object file = open_file_read(run_file);
  std::vector<dem::Snapshot> out;
  if (!file.exists("snapshots")) return out;
  const Hdf5Object snaps = file.open_group("snapshots");
  for (const std::string& name : snaps.children()) {
    dem::Snapshot s = read_snapshot(snaps.open_group(name), parts);
    if (s.step <= up_to_step) out.push_back(std::move(s));
  }
  return out;
}

dem::TimeSeries read_time_series(const std::filesystem::path& run_file) {
  const Hdf5Object file = open_file_read(run_file);
  return read_series(file.open_group("timeseries"));
}

void write_checkpoint(const std::filesystem::path& path, const std::string& parameters_text, const dem::Protocol& run,
                      const std::string& run_id, const std::function<void(const Hdf5Object& file)>& extra) {
  write_hdf5_atomically(path, "gouge-dem-checkpoint 1", [&](const Hdf5Object& file) {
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

    write_series(file.create_group("timeseries"), run.series(), true, true);
    if (extra) extra(file);
  });
}

Checkpoint read_checkpoint(const std::filesystem::path& path) {
  const Hdf5Object file = open_file_read(path);
  if (!file.has_attribute("format") || file.attribute_string("format") != "gouge-dem-checkpoint 1")
    throw std::runtime_error(path.string() + " is not a Gouge DEM checkpoint");
  Checkpoint c;
  c.parameters_text = file.attribute_string("parameters");
  c.run_id = run_id_of(file);
  dem::CellState& st = c.cell;

  const Hdf5Object p = file.open_group("cell/particles");
  dem::Particles& q = st.particles;
  q.x = p.read<double>("x");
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
  q.free_count = static_cast<std::size_t>(p.attribute_int("free_count"));
  q.bottom_count = static_cast<std::size_t>(p.attribute_int("bottom_count"));

  const Hdf5Object w = file.open_group("cell/walls");
  st.walls.bottom_y = w.attribute_double("bottom_y");
  st.walls.top_y = w.attribute_double("top_y");
  st.walls.top_velocity = w.attribute_double("top_velocity");
  st.walls.top_force = w.attribute_double("top_force");
  st.walls.top_mass = w.attribute_double("top_mass");
  st.walls.load = w.attribute_double("load");
  st.walls.drive_velocity = w.attribute_double("drive_velocity");

  const Hdf5Object l = file.open_group("cell/list");
  st.list.offsets = l.read<std::uint32_t>("offsets");
  st.list.partner = l.read<std::uint32_t>("partner");
  if (l.exists("history")) {
    st.list.history = l.read<double>("history");
    st.list.history_size = static_cast<std::size_t>(l.attribute_int("history_size"));
  } else {  // files before the contact-law seam: Δx_t alone
    st.list.history = l.read<double>("tangential_displacement");
    st.list.history_size = 1;
  }
  if (st.list.history_size < 1 || st.list.history.size() != st.list.partner.size() * st.list.history_size)
    throw std::runtime_error(path.string() + ": the contact history holds " + std::to_string(st.list.history.size()) +
                             " values for " + std::to_string(st.list.partner.size()) + " pairs of " +
                             std::to_string(st.list.history_size) + " each");
  st.list.x_at_build = l.read<double>("x_at_build");
  st.list.y_at_build = l.read<double>("y_at_build");
  st.list.skin = l.attribute_double("skin");
  st.list.builds = static_cast<std::uint64_t>(l.attribute_int("builds"));
  if (l.has_attribute("built_at_step")) {  // files before the adaptive skin start it afresh
    st.list.pairs_within_half_skin = static_cast<std::uint64_t>(l.attribute_int("pairs_within_half_skin"));
    st.list.built_at_step = l.attribute_int("built_at_step");
    st.list.displacement_rate = l.attribute_double("displacement_rate");
  }

  const Hdf5Object t = file.open_group("cell/totals");
  st.totals.frictional_dissipation = t.attribute_double("frictional_dissipation");
  if (t.has_attribute("rolling_dissipation")) st.totals.rolling_dissipation = t.attribute_double("rolling_dissipation");
  st.totals.viscous_dissipation = t.attribute_double("viscous_dissipation");
  st.totals.drive_work = t.attribute_double("drive_work");
  st.totals.shear_strain = t.attribute_double("shear_strain");
  st.totals.plate_offset = t.attribute_double("plate_offset");
  st.totals.time = t.attribute_double("time");
  st.totals.steps = t.attribute_int("steps");
  st.body_viscosity = t.attribute_double("body_viscosity");
  st.plate_sums.tangential = t.attribute_double("sum_tangential");
  st.plate_sums.normal = t.attribute_double("sum_normal");
  st.plate_sums.steps = t.attribute_int("sum_steps");

  const Hdf5Object g = file.open_group("protocol");
  dem::ProtocolState& ps = c.protocol;
  ps.stage = static_cast<dem::Stage>(g.attribute_int("stage"));
  ps.stage_start_time = g.attribute_double("stage_start_time");
  ps.next_sample_step = g.attribute_int("next_sample_step");
  ps.sample_interval = g.attribute_int("sample_interval");
  ps.samples_in_stage = g.attribute_int("samples_in_stage");
  ps.samples_per_snapshot = g.attribute_int("samples_per_snapshot");
  ps.record_contacts_next = g.attribute_int("record_contacts_next") != 0;
  ps.initial_top_y = g.attribute_double("initial_top_y");
  ps.tracer = static_cast<std::uint32_t>(g.attribute_int("tracer"));
  ps.relaxed = g.attribute_int("relaxed") != 0;
  ps.reference_x = g.read<double>("reference_x");
  ps.reference_y = g.read<double>("reference_y");
  if (g.exists("probe")) {  // checkpoints without it: no probe (or one from before it existed)
    const Hdf5Object probe = g.open_group("probe");
    ps.probe_start_step = probe.attribute_int("start_step");
    ps.probe_load = probe.attribute_double("load");
    read_probe_holds(probe, ps.probe_holds);
    if (probe.attribute_int("measured") != 0) ps.probe = read_probe(probe.open_group("result"));
  }

  c.series = read_series(file.open_group("timeseries"));
  return c;
}

}  // namespace gouge::io
