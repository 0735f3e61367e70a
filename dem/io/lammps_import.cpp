#include "dem/io/lammps_import.hpp"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <unordered_set>

#include "dem/contact_kinematics.hpp"
#include "dem/protocol.hpp"
#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"

namespace gouge::io {
namespace {

namespace fs = std::filesystem;
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::string read_text(const fs::path& path, const std::string& what) {
  std::ifstream in(path, std::ios::binary);
  if (!in)
    throw InputError(path.string() + ": cannot be read (" + what +
                     "; did LAMMPS run in the export folder? `lmp -in in.gouge` there)");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw InputError(path.string() + ": read error");
  return s.str();
}

// The lines of a text file, each split on blanks, with its line number for messages.
struct Lines {
  std::string file;
  std::vector<std::vector<std::string_view>> rows;
  std::vector<std::size_t> numbers;
  std::string text;  // owns what the views see
};

Lines split_lines(std::string text, const std::string& file) {
  Lines l;
  l.file = file;
  l.text = std::move(text);
  std::size_t line = 0, pos = 0;
  const std::string_view all(l.text);
  while (pos < all.size()) {
    const std::size_t end = std::min(all.find('\n', pos), all.size());
    ++line;
    std::vector<std::string_view> words;
    std::size_t k = pos;
    while (k < end) {
      while (k < end && (all[k] == ' ' || all[k] == '\t' || all[k] == '\r')) ++k;
      const std::size_t start = k;
      while (k < end && all[k] != ' ' && all[k] != '\t' && all[k] != '\r') ++k;
      if (k > start) words.push_back(all.substr(start, k - start));
    }
    l.rows.push_back(std::move(words));
    l.numbers.push_back(line);
    pos = end + 1;
  }
  return l;
}

double to_double(std::string_view w, const Lines& l, std::size_t row) {
  double v = 0;
  const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size() || !std::isfinite(v))
    throw InputError(l.file + ":" + std::to_string(l.numbers[row]) + ": '" + std::string(w) +
                     "' is not a finite number");
  return v;
}

std::int64_t to_integer(std::string_view w, const Lines& l, std::size_t row) {
  std::int64_t v = 0;
  const auto r = std::from_chars(w.data(), w.data() + w.size(), v);
  if (r.ec != std::errc() || r.ptr != w.data() + w.size())
    throw InputError(l.file + ":" + std::to_string(l.numbers[row]) + ": '" + std::string(w) + "' is not an integer");
  return v;
}

// A fix ave/time file: "# TimeStep name ..." then one row per output step.
std::map<std::int64_t, std::vector<double>> read_series_file(const fs::path& path, std::size_t values) {
  const Lines l = split_lines(read_text(path, "a series file of the deck"), path.string());
  std::map<std::int64_t, std::vector<double>> rows;
  for (std::size_t r = 0; r < l.rows.size(); ++r) {
    const auto& w = l.rows[r];
    if (w.empty() || w[0].starts_with("#")) continue;
    if (w.size() != values + 1)
      throw InputError(l.file + ":" + std::to_string(l.numbers[r]) + ": " + std::to_string(w.size()) +
                       " values, expected " + std::to_string(values + 1) + " (the step and " + std::to_string(values) +
                       "): a truncated or foreign series file");
    std::vector<double> v;
    for (std::size_t k = 1; k < w.size(); ++k) v.push_back(to_double(w[k], l, r));
    rows[to_integer(w[0], l, r)] = std::move(v);
  }
  return rows;
}

// One dump of `dump custom` or `dump local` holding one step: its rows of `columns`.
struct Dump {
  std::int64_t step = 0;
  std::size_t count = 0;
  std::vector<double> values;  // count × columns, row-major
};

Dump read_dump(const fs::path& path, const std::string& count_item, const std::string& rows_item,
               const std::vector<std::string>& columns, std::int64_t step) {
  const Lines l = split_lines(read_text(path, "a dump of the deck"), path.string());
  const auto expect = [&](std::size_t row, const std::string& item) {
    std::string text;
    if (row < l.rows.size())
      for (const auto w : l.rows[row]) {
        if (!text.empty()) text += ' ';
        text.append(w);
      }
    if (!text.starts_with(item))
      throw InputError(l.file + ":" + std::to_string(row + 1) + ": '" + text + "', expected '" + item +
                       "' (a dump of in.gouge)");
    return text;
  };
  Dump d;
  expect(0, "ITEM: TIMESTEP");
  if (l.rows.size() < 2 || l.rows[1].size() != 1) throw InputError(l.file + ":2: expected the step");
  d.step = to_integer(l.rows[1][0], l, 1);
  if (d.step != step)
    throw InputError(l.file + ":2: step " + std::to_string(d.step) + ", expected " + std::to_string(step) +
                     " (the step in its name)");
  expect(2, count_item);
  if (l.rows.size() < 4 || l.rows[3].size() != 1) throw InputError(l.file + ":4: expected the count");
  const std::int64_t count = to_integer(l.rows[3][0], l, 3);
  if (count < 0) throw InputError(l.file + ":4: a negative count");
  d.count = static_cast<std::size_t>(count);
  expect(4, "ITEM: BOX BOUNDS");
  std::string header = rows_item;
  for (const auto& c : columns) header += " " + c;
  if (const std::string h = expect(8, rows_item); h != header)
    throw InputError(l.file + ":9: columns '" + h + "', expected '" + header + "'");
  std::size_t rows = 0;
  // The header's count is not trusted for the allocation: at most the rows the file has.
  d.values.reserve(std::min(d.count, l.rows.size()) * columns.size());
  for (std::size_t r = 9; r < l.rows.size(); ++r) {
    if (l.rows[r].empty()) continue;
    if (l.rows[r].size() != columns.size())
      throw InputError(l.file + ":" + std::to_string(l.numbers[r]) + ": " + std::to_string(l.rows[r].size()) +
                       " values, expected " + std::to_string(columns.size()) + " (a truncated dump)");
    for (const auto w : l.rows[r]) d.values.push_back(to_double(w, l, r));
    ++rows;
  }
  if (rows != d.count)
    throw InputError(l.file + ": " + std::to_string(rows) + " rows, expected " + std::to_string(d.count) +
                     " (its header's count): a truncated dump");
  return d;
}

const std::vector<std::string> particle_columns = {"id", "type", "x", "y", "xu", "yu", "vx", "vy", "omegaz", "radius"};
const std::vector<std::string> contact_columns = {"c_pair_atoms[1]", "c_pair_atoms[2]", "c_pair_force[1]",
                                                  "c_pair_force[2]", "c_pair_force[3]", "c_pair_force[4]",
                                                  "c_pair_force[5]", "c_pair_force[6]"};

dem::DiskKind kind_of_index(std::size_t k, const LammpsExport& e) {
  if (k < e.free_count) return dem::DiskKind::free;
  return k < e.free_count + e.bottom_count ? dem::DiskKind::bottom_plate : dem::DiskKind::top_plate;
}

// The disks of a dump in Gouge's order: id k + 1 is disk k, of the kind its index says.
void read_particles(const Dump& d, const fs::path& path, const LammpsExport& e, dem::Snapshot& s,
                    std::vector<double>& ux, std::vector<double>& uy) {
  const std::size_t n = e.free_count + e.bottom_count + e.top_count;
  if (d.count != n)
    throw InputError(path.string() + ": " + std::to_string(d.count) + " atoms, expected " + std::to_string(n) +
                     " (the exported packing's disks: a disk was lost or the dump is of another deck)");
  const std::size_t c = particle_columns.size();
  s.x.resize(n);
  s.y.resize(n);
  s.vx.resize(n);
  s.vy.resize(n);
  s.spin.resize(n);
  s.radius.resize(n);
  s.kind.resize(n);
  ux.resize(n);
  uy.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double* row = &d.values[k * c];
    if (row[0] != static_cast<double>(k + 1))
      throw InputError(path.string() + ": row " + std::to_string(k + 1) + " holds atom " + message_number(row[0]) +
                       ", expected " + std::to_string(k + 1) + " (dump_modify sort id)");
    const dem::DiskKind kind = kind_of_index(k, e);
    if (row[1] != static_cast<double>(static_cast<int>(kind) + 1))
      throw InputError(path.string() + ": atom " + std::to_string(k + 1) + " has type " + message_number(row[1]) +
                       ", expected " + std::to_string(static_cast<int>(kind) + 1) + " (its kind in the export)");
    if (!(row[9] > 0)) throw InputError(path.string() + ": atom " + std::to_string(k + 1) + " has radius <= 0");
    s.x[k] = row[2] - e.length * std::floor(row[2] / e.length);
    if (s.x[k] >= e.length) s.x[k] = 0;
    s.y[k] = row[3];
    ux[k] = row[4];
    uy[k] = row[5];
    s.vx[k] = row[6];
    s.vy[k] = row[7];
    s.spin[k] = row[8];
    s.radius[k] = row[9];
    s.kind[k] = static_cast<std::uint8_t>(kind);
  }
}

// The contacts of a dump in the engine's conventions (docs/physics.md): i < j, n from i
// to j, t = z × n, the force on i −(f_n n + f_t t).
void read_contacts(const Dump& d, const fs::path& path, const dem::SceneParameters& scene, dem::Snapshot& s) {
  const std::size_t c = contact_columns.size(), n = s.radius.size();
  const auto& law = scene.material.contact;
  const bool kinematics = scene.output.contact_kinematics;
  std::vector<double> cosserat_sum(kinematics ? n : 0, 0.0);
  std::unordered_set<std::uint64_t> seen;  // each pair once (a pair listed twice would count twice in cg)
  std::vector<int> touching(kinematics ? n : 0, 0);
  for (std::size_t r = 0; r < d.count; ++r) {
    const double* row = &d.values[r * c];
    // Checked as numbers before they become indices (a cast of 1e30 is undefined).
    const auto atom = [&](double id) { return id >= 1 && id <= static_cast<double>(n) && id == std::floor(id); };
    if (!atom(row[0]) || !atom(row[1]) || row[0] == row[1])
      throw InputError(path.string() + ": entry " + std::to_string(r + 1) + " pairs atoms " + message_number(row[0]) +
                       " and " + message_number(row[1]) + ": expected two atoms of 1 to " + std::to_string(n));
    const double dist = row[2];
    const auto ia = static_cast<std::size_t>(row[0]) - 1, ib = static_cast<std::size_t>(row[1]) - 1;
    if (!(dist < s.radius[ia] + s.radius[ib])) continue;  // a neighbour within the cutoff, not a contact
    // del = x_a - x_b, so n from a to b is -del / dist; the tangential force p1 p2 is on a.
    const double nx = -row[6] / dist, ny = -row[7] / dist;
    const double tx = -ny, ty = nx;
    const double f_n = row[3];
    const double f_t = -(row[4] * tx + row[5] * ty);
    // f_n and f_t are unchanged when i and j swap (n and t both turn over).
    const bool a_first = ia < ib;
    const std::uint32_t i = static_cast<std::uint32_t>(a_first ? ia : ib),
                        j = static_cast<std::uint32_t>(a_first ? ib : ia);
    if (!seen.insert((static_cast<std::uint64_t>(i) << 32) | j).second)
      throw InputError(path.string() + ": entry " + std::to_string(r + 1) + " lists atoms " + std::to_string(i + 1) +
                       " and " + std::to_string(j + 1) + " a second time: expected each contact once");
    s.contact_i.push_back(i);
    s.contact_j.push_back(j);
    s.normal_force.push_back(f_n);
    s.tangential_force.push_back(f_t);
    // The spring's share: f_t less its damping is below 1e-3 of f_t at Gouge's defaults
    // (docs/lammps.md, "Import").
    s.tangential_displacement.push_back(f_t / law.tangential_stiffness);
    const bool sliding = std::abs(f_t) >= law.friction * std::abs(f_n) * (1 - 1e-9);
    s.sliding.push_back(sliding ? 1 : 0);
    if (kinematics) {
      const double sign = a_first ? 1.0 : -1.0;  // t of the pair (i, j)
      const double ti_x = sign * tx, ti_y = sign * ty;
      const double vt_i = s.vx[i] * ti_x + s.vy[i] * ti_y, vt_j = s.vx[j] * ti_x + s.vy[j] * ti_y;
      const double dt = scene.integration.time_step;
      dem::ContactKinematics k =
          dem::contact_kinematics(s.radius[i], s.radius[j], s.spin[i], s.spin[j], vt_i, vt_j, 0.0, dt);
      // At the Coulomb limit the spring is saturated: the slip is the whole dislocation.
      if (sliding) k.sliding = k.dislocation;
      dem::append_kinematics(s, k);
      cosserat_sum[i] += k.cosserat_i;
      cosserat_sum[j] += k.cosserat_j;
      ++touching[i];
      ++touching[j];
    }
  }
  if (kinematics) {
    s.cosserat_rotation.assign(n, 0.0);
    for (std::size_t k = 0; k < n; ++k)
      if (touching[k] > 0) s.cosserat_rotation[k] = cosserat_sum[k] / touching[k];
  }
}

fs::path dump_path(const fs::path& dir, const char* prefix, std::int64_t step) {
  return dir / (std::string(prefix) + std::to_string(step) + ".dump");
}

}  // namespace

ImportedRun import_lammps(const fs::path& dir, const dem::SceneParameters& scene) {
  ImportedRun run;
  const fs::path meta = dir / lammps_metadata_file;
  run.info = parse_lammps_metadata(read_text(meta, "the export's record"), meta.string());
  const LammpsExport& e = run.info;
  if (const fs::path log = dir / "log.lammps"; fs::exists(log)) {
    std::ifstream in(log);
    std::getline(in, run.engine);
  }
  if (run.engine.empty()) run.engine = "LAMMPS";

  // The series: interval means of the plates' forces, and the state at each sample.
  const auto forces = read_series_file(dir / lammps_forces_file, 3);
  const auto state = read_series_file(dir / lammps_state_file, 6);
  const std::int64_t samples = e.steps / e.sample_interval;
  for (std::int64_t k = 0; k <= samples; ++k) {
    const std::int64_t step = k * e.sample_interval;
    const bool has_state = state.contains(step), has_forces = k == 0 || forces.contains(step);
    if (!has_state || !has_forces)
      throw InputError((dir / (has_state ? lammps_forces_file : lammps_state_file)).string() + ": no row for step " +
                       std::to_string(step) + " of " + std::to_string(e.steps) +
                       ": LAMMPS stopped early or the file is truncated (see log.lammps)");
  }
  run.unmeasured = {"power", "heat", "elastic_energy", "viscous_dissipation", "acoustic_emission", "sliding_fraction"};
  const double v0 = e.shear_velocity, load = e.pressure * e.length;
  double strain = 0, drive_work = 0, previous_gap = 0, previous_time = 0, top_y0 = 0;
  for (std::int64_t k = 0; k <= samples; ++k) {
    const std::int64_t step = k * e.sample_interval;
    const std::vector<double>& st = state.at(step);
    // k = 0: the start, with the forces of that step (no interval before it).
    const double top_fx = k == 0 ? st[4] : forces.at(step)[0], top_fy = k == 0 ? st[5] : forces.at(step)[1];
    const double bottom_fx = k == 0 ? 0.0 : forces.at(step)[2];
    dem::Sample s;
    s.time = e.start_time + static_cast<double>(step) * e.time_step;
    s.stage = dem::stage_value(dem::Stage::shear);
    s.plate_bottom_y = e.bottom_wall_y;
    s.plate_top_y = st[0] + e.top_wall_offset;
    const double gap = s.plate_top_y - s.plate_bottom_y;
    if (!(gap > 0))
      throw InputError((dir / lammps_state_file).string() + ": step " + std::to_string(step) + ": the plates' gap is " +
                       std::to_string(gap) + ", expected > 0");
    if (k == 0) top_y0 = s.plate_top_y;
    if (k > 0) {
      const double dt = s.time - previous_time;
      strain += dt * v0 * (1 / previous_gap + 1 / gap);  // ∫ 2 v0 / gap dt, trapezoid
      drive_work += dt * v0 * (-top_fx + bottom_fx);
    }
    previous_gap = gap;
    previous_time = s.time;
    s.shear_strain = strain;
    s.force_tangential = -top_fx;
    s.force_normal = top_fy;
    if (!(s.force_normal > 0))
      throw InputError((dir / lammps_forces_file).string() + ": step " + std::to_string(step) +
                       ": the gouge's normal force on the top plate is " + std::to_string(s.force_normal) +
                       ", expected > 0 (the plate lost the layer: an unstable run?)");
    s.mu_eff = s.force_tangential / s.force_normal;
    s.void_ratio = (e.length * gap - e.solid_area) / e.solid_area;
    s.kinetic_energy = st[1] + st[2];
    s.drive_work = drive_work;
    s.load_work = -load * (s.plate_top_y - top_y0);
    s.coordination = st[3] / static_cast<double>(e.free_count);
    s.plate_offset_x = 2 * v0 * (s.time - e.start_time);
    s.power = s.heat = s.elastic_energy = s.viscous_dissipation = s.acoustic_emission = s.sliding_fraction = nan;
    s.mean_abs_rolling = s.mean_abs_dislocation = s.mean_abs_sliding = s.mean_abs_rigid_body = nan;
    s.homothetic_fraction = s.antithetic_fraction = nan;
    run.series.push_back(s);
  }

  // The snapshots, every snapshot_interval steps from the start.
  std::vector<double> ux0, uy0;
  for (std::int64_t step = 0; step <= e.steps; step += e.snapshot_interval) {
    const fs::path pp = dump_path(dir, lammps_particles_prefix, step),
                   cp = dump_path(dir, lammps_contacts_prefix, step);
    for (const fs::path& p : {pp, cp})
      if (!fs::exists(p))
        throw InputError(p.string() + ": absent, expected a dump every " + std::to_string(e.snapshot_interval) +
                         " steps to " + std::to_string(e.steps) + ": LAMMPS stopped early (see log.lammps)");
    dem::Snapshot s;
    std::vector<double> ux, uy;
    read_particles(read_dump(pp, "ITEM: NUMBER OF ATOMS", "ITEM: ATOMS", particle_columns, step), pp, e, s, ux, uy);
    read_contacts(read_dump(cp, "ITEM: NUMBER OF ENTRIES", "ITEM: ENTRIES", contact_columns, step), cp, scene, s);
    if (step == 0) {
      ux0 = ux;
      uy0 = uy;
    }
    s.displacement_x.resize(ux.size());
    s.displacement_y.resize(uy.size());
    for (std::size_t k = 0; k < ux.size(); ++k) {
      s.displacement_x[k] = ux[k] - ux0[k];
      s.displacement_y[k] = uy[k] - uy0[k];
    }
    s.step = e.start_step + step;
    s.time = e.start_time + static_cast<double>(step) * e.time_step;
    s.stage = static_cast<int>(dem::Stage::shear);
    s.shear_strain = run.series[static_cast<std::size_t>(step / e.sample_interval)].shear_strain;
    run.snapshots.push_back(std::move(s));
  }
  return run;
}

}  // namespace gouge::io
