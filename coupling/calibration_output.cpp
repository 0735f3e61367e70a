#include "coupling/calibration_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "io/hdf5_file.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"
#include "io/version.hpp"

namespace gouge::coupling {

namespace {
std::string join(const std::vector<std::string>& parts, const char* separator) {
  std::string out;
  for (std::size_t i = 0; i < parts.size(); ++i) out += (i ? separator : "") + parts[i];
  return out;
}

void write_estimate(const io::Hdf5Object& group, const std::string& name, const Measured& e) {
  const io::Hdf5Object g = group.create_group(name);
  g.set_attribute("value", e.value);
  g.set_attribute("error", e.error);
  g.set_attribute("source", e.source);
}

std::string value_with_error(const double value, const double error) {
  std::ostringstream s;
  s << std::setprecision(4) << value;
  if (std::isfinite(error)) s << " ± " << std::setprecision(2) << error;
  return s.str();
}
}  // namespace

std::string file_hash(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  std::uint64_t h = 1469598103934665603ull;
  char buffer[1 << 16];
  while (in.read(buffer, sizeof buffer) || in.gcount() > 0) {
    for (std::streamsize i = 0; i < in.gcount(); ++i) {
      h ^= static_cast<unsigned char>(buffer[i]);
      h *= 1099511628211ull;
    }
    if (!in) break;
  }
  std::ostringstream s;
  s << std::hex << std::setw(16) << std::setfill('0') << h;
  return s.str();
}

void write_calibration_file(const std::filesystem::path& path, const CalibrationInputs& inputs,
                            const CalibrationData& data, const CalibrationSettings& settings,
                            const CalibrationResult& result, const SceneCheck& scene_check) {
  io::write_hdf5_atomically(path, "gouge-calibration 1", [&](const io::Hdf5Object& file) {
    file.set_attribute("run", inputs.run);
    file.set_attribute(io::run_id_attribute, data.run_id);
    file.set_attribute("run_hash", file_hash(inputs.run));
    file.set_attribute("fields", join(inputs.fields, "\n"));
    std::vector<std::string> hashes;
    for (const std::string& f : inputs.fields) hashes.push_back(file_hash(f));
    file.set_attribute("fields_hash", join(hashes, "\n"));
    file.set_attribute("options", inputs.command_line);
    file.set_attribute("converged", static_cast<std::int64_t>(result.converged));
    file.set_attribute("failures", join(result.failures, "\n"));
    file.set_attribute("model_misfit", result.model_misfit);
    file.set_attribute("plate_rotation", result.plate_rotation);
    file.set_attribute("shear_modulus_source", result.shear_modulus_source);
    file.set_attribute("plate_rotation_setting", settings.plate_rotation);
    file.set_attribute("chi2_rotation_fixed", result.chi2_rotation_fixed);
    file.set_attribute("chi2_rotation_free", result.chi2_rotation_free);
    file.set_attribute("law", std::string(law_name(result.law)));
    {
      // Every law compared (calibrate_laws), in the order asked: docs/data-format-calibration.md.
      const io::Hdf5Object g = file.create_group("laws");
      std::vector<std::string> names, failures;
      std::vector<double> chi2, aic, delta_aic, birge;
      std::vector<std::int64_t> fitted, converged;
      for (const LawFit& f : result.laws) {
        names.emplace_back(law_name(f.law));
        failures.push_back(f.failure);
        chi2.push_back(f.chi2);
        aic.push_back(f.aic);
        delta_aic.push_back(f.delta_aic);
        birge.push_back(f.birge_ratio);
        fitted.push_back(static_cast<std::int64_t>(f.fitted));
        converged.push_back(f.converged);
      }
      g.set_attribute("names", join(names, "\n"));
      g.set_attribute("failures", join(failures, "\n"));
      g.write("chi2", chi2);
      g.write("aic", aic);
      g.write("delta_aic", delta_aic);
      g.write("birge_ratio", birge);
      g.write("fitted", fitted);
      g.write("converged", converged);
    }
    {
      // How calibrated.prm was checked before it was handed over (docs/data-format-calibration.md).
      const io::Hdf5Object g = file.create_group("scene_check");
      g.set_attribute("passed", static_cast<std::int64_t>(scene_check.passed));
      g.set_attribute("fe_checked", static_cast<std::int64_t>(scene_check.fe_checked));
      g.set_attribute("load_steps", static_cast<std::int64_t>(scene_check.load.steps));
      g.set_attribute("cells_y", static_cast<std::int64_t>(scene_check.load.cells_y));
      g.set_attribute("final_strain", scene_check.load.final_strain);
      g.set_attribute("required_strain", scene_check.load.required_strain);
      g.set_attribute("attempts", join(scene_check.attempts, "\n"));
      g.set_attribute("reason", scene_check.reason);
    }
    file.set_attribute("message", result.message);
    file.set_attribute("chi2", result.chi2);
    file.set_attribute("chi2_initial", result.chi2_initial);
    file.set_attribute("residual_count", static_cast<std::int64_t>(result.residual_count));
    file.set_attribute("birge_ratio", result.birge_ratio);
    file.set_attribute("iterations", static_cast<std::int64_t>(result.iterations));
    file.set_attribute("forward_solves", static_cast<std::int64_t>(result.forward_solves));
    file.set_attribute("column_cells", static_cast<std::int64_t>(result.column_cells));
    file.set_attribute("column_steps", static_cast<std::int64_t>(result.column_steps));
    file.set_attribute("least_column_cells", static_cast<std::int64_t>(settings.cells));
    file.set_attribute("most_column_cells", static_cast<std::int64_t>(settings.most_cells));
    file.set_attribute("column_degree", static_cast<std::int64_t>(settings.degree));
    file.set_attribute("identified_relative_error", settings.identified_relative_error);

    const io::Hdf5Object parameters = file.create_group("parameters");
    for (std::size_t i = 0; i < parameter_count; ++i) {
      const Parameter p = static_cast<Parameter>(i);
      const ParameterResult& r = result.parameters[i];
      const io::Hdf5Object g = parameters.create_group(info(p).name);
      g.set_attribute("entry", std::string(info(p).entry));
      g.set_attribute("unit", std::string(info(p).unit));
      g.set_attribute("value", r.value);
      g.set_attribute("error", r.error);
      g.set_attribute("lower_bound", r.lower);
      g.set_attribute("upper_bound", r.upper);
      g.set_attribute("fitted", static_cast<std::int64_t>(r.fitted));
      g.set_attribute("identified", static_cast<std::int64_t>(r.identified));
      g.set_attribute("note", r.note);
      g.set_attribute("profile_lower", r.profile_lower);
      g.set_attribute("profile_upper", r.profile_upper);
      if (!r.profile_values.empty()) {
        g.write("profile_values", r.profile_values);
        g.write("profile_chi2", r.profile_chi2);
      }
    }
    const io::Hdf5Object direct = file.create_group("direct");
    const DirectEstimates& d = result.direct;
    write_estimate(direct, "shear_modulus", d.shear_modulus);
    write_estimate(direct, "poisson_ratio", d.poisson_ratio);
    write_estimate(direct, "peak_mu", d.peak_mu);
    write_estimate(direct, "peak_strain", d.peak_strain);
    write_estimate(direct, "residual_mu", d.residual_mu);
    write_estimate(direct, "friction_angle", d.friction_angle);
    write_estimate(direct, "residual_friction_angle", d.residual_friction_angle);
    write_estimate(direct, "initial_void_ratio", d.initial_void_ratio);
    write_estimate(direct, "critical_void_ratio", d.critical_void_ratio);
    write_estimate(direct, "dilatancy_rate", d.dilatancy_rate);
    write_estimate(direct, "friction_hardening", d.friction_hardening);
    write_estimate(direct, "dilation_rate", d.dilation_rate);
    write_estimate(direct, "dilatancy_angle", d.dilatancy_angle);
    write_estimate(direct, "skew_slope", d.skew_slope);
    write_estimate(direct, "couple_slope", d.couple_slope);
    write_estimate(direct, "couple_stress", d.couple_stress);
    direct.set_attribute("model_couple_slope", result.model_couple_slope);
    direct.set_attribute("model_couple_stress", result.model_couple_stress);

    const io::Hdf5Object ident = file.create_group("identifiability");
    std::vector<std::string> free;
    for (const Parameter p : result.free) free.push_back(info(p).name);
    ident.set_attribute("free", join(free, ","));
    const std::size_t n = result.free.size();
    if (!result.covariance.empty()) {
      ident.write("covariance", result.covariance, n);
      ident.write("correlation", result.correlation, n);
    }
    if (!result.singular_values.empty()) {
      ident.write("singular_values", result.singular_values);
      ident.write("weakest_direction", result.weakest_direction);
    }

    const io::Hdf5Object dg = file.create_group("data");
    dg.write("mu_strain", data.mu.strain);
    dg.write("mu", data.mu.value);
    dg.write("mu_err", data.mu.error);
    dg.write("dilation_strain", data.dilation.strain);
    dg.write("dilation", data.dilation.value);
    dg.write("dilation_err", data.dilation.error);
    dg.set_attribute("dilation_fit_to", data.dilation_fit_to);
    dg.set_attribute("mu_correlation_time", data.mu.correlation_time);
    dg.set_attribute("initial_gap", data.initial_gap);
    dg.set_attribute("pressure", data.pressure);
    dg.set_attribute("cell_length", data.cell_length);
    dg.set_attribute("shear_velocity", data.shear_velocity);
    dg.set_attribute("initial_void_ratio", data.initial_void_ratio);
    dg.set_attribute("initial_state", data.initial_state_source);
    dg.set_attribute("initial_profile_used", static_cast<std::int64_t>(result.initial_profile_used));
    dg.set_attribute("initial_state_note", result.initial_state_note);
    {
      std::vector<double> fraction, void_ratio;
      for (const auto& [f, e] : data.initial_void_ratio_profile) {
        fraction.push_back(f);
        void_ratio.push_back(e);
      }
      dg.write("initial_profile_fraction", fraction);
      dg.write("initial_profile_void_ratio", void_ratio);
    }
    const io::Hdf5Object mg = file.create_group("model");
    mg.set_attribute("converged", static_cast<std::int64_t>(result.model.converged));
    mg.set_attribute("failure", result.model.failure);
    mg.write("strain", result.model.strain);
    mg.write("mu", result.model.mu);
    mg.write("dilation", result.model.dilation);
    for (std::size_t w = 0; w < data.profiles.size(); ++w) {
      const ProfileObservation& o = data.profiles[w];
      const io::Hdf5Object pg = dg.create_group("profile_" + std::to_string(w));
      pg.set_attribute("strain_from", o.strain_from);
      pg.set_attribute("strain_to", o.strain_to);
      pg.set_attribute("mid_plane", o.mid_plane);
      pg.set_attribute("gap", o.gap);
      pg.write("y", o.y);
      pg.write("velocity", o.velocity);
      pg.write("velocity_err", o.velocity_err);
      pg.write("spin", o.spin);
      pg.write("spin_err", o.spin_err);
      pg.write("cosserat_rotation", o.cosserat);
      pg.write("cosserat_rotation_err", o.cosserat_err);
      if (result.model.converged && w < result.model.windows.size()) {
        const WindowProfiles& m = result.model.windows[w];
        const io::Hdf5Object og = mg.create_group("profile_" + std::to_string(w));
        og.write("y", o.y);
        og.write("velocity", observe(m, m.velocity, o));
        og.write("spin", observe(m, m.spin, o));
        og.write("cosserat_rotation", observe(m, m.cosserat_rotation, o));
        og.write("levels", m.y);
        og.write("level_velocity", m.velocity);
        og.write("level_spin", m.spin);
        og.write("level_cosserat_rotation", m.cosserat_rotation);
      }
    }
    file.write("residuals", result.residuals);
    file.write("model_error", result.model_error);
  });
}

namespace {
// The subsection `section` of a gouge fe scene with every calibrated parameter whose entry
// lies in it (parameter_table), after the fixed entries `first`, aligned on '='.
std::string calibrated_section(const MaterialParameters& m, const std::string& section,
                               const std::vector<std::pair<std::string, std::string>>& first) {
  std::vector<std::pair<std::string, std::string>> lines = first;
  for (const ParameterInfo& p : parameter_table) {
    const std::string entry = p.entry;
    if (entry.rfind(section + "/", 0) != 0) continue;
    std::ostringstream value;
    value << std::setprecision(10) << m.*p.member;
    lines.emplace_back(entry.substr(section.size() + 1), value.str());
  }
  std::size_t width = 0;
  for (const auto& l : lines) width = std::max(width, l.first.size());
  std::ostringstream s;
  s << "subsection " << section << "\n";
  for (const auto& [name, value] : lines)
    s << "  set " << std::left << std::setw(static_cast<int>(width)) << name << " = " << value << "\n";
  s << "end\n";
  return s.str();
}

// The Plasticity entries that select the law, before its parameters: the critical-state
// laws start every point at the DEM's void ratio of the shear's start.
std::vector<std::pair<std::string, std::string>> plasticity_switches(const CalibrationData& data,
                                                                     const CalibrationResult& result) {
  std::vector<std::pair<std::string, std::string>> lines = {{"Enabled", "true"}};
  if (!result.material.critical_state) return lines;
  std::ostringstream e0;
  e0 << std::setprecision(10) << data.initial_void_ratio;
  lines.emplace_back("Dilatancy law", "critical state");
  lines.emplace_back("Initial void ratio", e0.str());
  if (result.initial_profile_used)
    lines.emplace_back("Initial void ratio profile",
                       continuum::format_void_ratio_profile(data.initial_void_ratio_profile));
  return lines;
}
}  // namespace

std::string calibrated_scene(const CalibrationData& data, const CalibrationSettings& settings,
                             const CalibrationResult& result, const SceneLoad& load) {
  const MaterialParameters& m = result.material;
  const double height = unloaded_height(m, data.initial_gap, data.pressure);
  const unsigned int cells_y = load.cells_y;
  std::ostringstream s;
  s << std::setprecision(10);
  s << "# The DEM's cell with the material calibrated by `gouge calibrate` (calibration.h5).\n"
    << "# Run: gouge fe calibrated.prm --output DIR (written by gouge " << gouge::version << ")\n"
    << "# Height is unloaded: the elastic pressure step compacts it to the DEM's gap at the shear's\n"
    << "# start, " << data.initial_gap << ".\n"

    << "subsection Geometry\n"
    << "  set Length            = " << data.cell_length << "\n"
    << "  set Height            = " << height << "\n"
    << "  set Cells x           = 2\n"
    << "  set Cells y           = " << cells_y << "\n"
    << "  set Global refinements = 0\n"
    << "end\n"
    << "subsection Finite element\n"
    << "  set Displacement degree = " << settings.degree << "\n"
    << "  set Rotation degree     = " << settings.degree << "\n"
    << "end\n"
    << "subsection Loading\n"
    << "  set Normal pressure        = " << data.pressure << "\n"
    << "  set Final top displacement = " << load.final_strain * data.initial_gap << "\n"
    << "  set Load steps             = " << load.steps << "\n"
    << "  set Maximum step cuts      = " << load.max_cuts << "\n"
    << "  set Rotation at plates     = " << result.plate_rotation << "\n"
    << "  set Top velocity           = " << 2 * data.shear_velocity << "\n"
    << "end\n"
    << calibrated_section(m, "Material", {}) << calibrated_section(m, "Plasticity", plasticity_switches(data, result))
    << "subsection Nonlinear solver\n"
    << "  set Relative tolerance = 1e-09\n"
    << "end\n"
    << "subsection Output\n"
    << "  set HDF5         = true\n"
    << "  set VTU interval = 0\n"
    << "  set Source run id = " << data.run_id << "\n"
    << "end\n";
  return s.str();
}

void print_calibration_table(std::ostream& out, const CalibrationResult& result) {
  const DirectEstimates& d = result.direct;
  out << "direct estimates:\n";
  auto row = [&](const char* name, const Measured& e) {
    out << "  " << std::left << std::setw(26) << name << std::setw(22) << value_with_error(e.value, e.error) << e.source
        << "\n";
  };
  row("G (probe)", d.shear_modulus);
  row("nu (probe)", d.poisson_ratio);
  row("peak mu*", d.peak_mu);
  row("residual mu* (mu_s)", d.residual_mu);
  row("friction angle", d.friction_angle);
  row("residual friction angle", d.residual_friction_angle);
  row("friction hardening", d.friction_hardening);
  row("max dilation rate", d.dilation_rate);
  row("dilatancy angle", d.dilatancy_angle);
  row("skew stress / W slope", d.skew_slope);
  row("couple stress / curvature", d.couple_slope);
  row("couple stress m_y/(p0 R0)", d.couple_stress);
  row("void ratio at shear start", d.initial_void_ratio);
  row("critical void ratio", d.critical_void_ratio);
  row("state dilatancy k_d", d.dilatancy_rate);
  if (std::isfinite(d.couple_slope.value))
    out << "  " << std::left << std::setw(26) << "  the calibrated model"
        << "slope " << std::setprecision(3) << result.model_couple_slope << ", mean " << result.model_couple_stress
        << " (same bins; B = 2 G l^2 = "
        << 2 * result.material.shear_modulus * result.material.internal_length * result.material.internal_length
        << ")\n";
  if (result.laws.size() > 1) {
    out << "laws (AIC = chi2 + 2k; the lowest is the calibration below):\n";
    for (const LawFit& f : result.laws) {
      out << "  " << std::left << std::setw(26) << law_name(f.law);
      if (!f.failure.empty()) {
        out << "not fitted: " << f.failure << "\n";
        continue;
      }
      out << "chi2 " << std::setw(10) << std::setprecision(6) << f.chi2 << " k " << std::setw(3) << f.fitted << " AIC "
          << std::setw(10) << f.aic << " delta AIC " << std::setw(9) << f.delta_aic << " Birge " << std::setprecision(3)
          << f.birge_ratio << (f.law == result.law ? "  <- chosen" : "") << "\n";
    }
  }
  if (!result.initial_state_note.empty()) out << "  initial state: " << result.initial_state_note << "\n";
  out << "law " << law_name(result.law) << "; joint fit ("
      << (result.converged ? "converged" : "NOT converged: " + result.message) << "), chi2 " << std::setprecision(5)
      << result.chi2 << " over " << result.residual_count << " residuals, Birge ratio " << std::setprecision(3)
      << result.birge_ratio << ":\n";
  out << "  " << std::left << std::setw(26) << "parameter" << std::setw(24) << "value ± error" << std::setw(11)
      << "identified"
      << "note\n";
  for (std::size_t i = 0; i < parameter_count; ++i) {
    const ParameterResult& r = result.parameters[i];
    std::string v = value_with_error(r.value, r.error);
    if (std::isfinite(r.profile_lower) || std::isfinite(r.profile_upper)) {
      std::ostringstream pl;
      pl << std::setprecision(3) << " [" << r.profile_lower << ", " << r.profile_upper << "]";
      v += pl.str();
    }
    out << "  " << std::left << std::setw(26) << info(static_cast<Parameter>(i)).name << std::setw(24) << v
        << std::setw(11) << (r.identified ? "yes" : (r.fitted ? "fitted" : "held")) << r.note << "\n";
  }
  if (!result.singular_values.empty()) {
    out << "  singular values of the scaled Jacobian:";
    for (const double s : result.singular_values) out << " " << std::setprecision(3) << s;
    out << "\n";
  }
  if (std::isfinite(result.chi2_rotation_fixed) || std::isfinite(result.chi2_rotation_free))
    out << "  plates' rotation: " << result.plate_rotation << " (chi2 of a fit from the same start: fixed "
        << std::setprecision(6) << result.chi2_rotation_fixed << ", free " << result.chi2_rotation_free
        << "; delta AIC = delta chi2)\n";
  if (!result.model_misfit.empty()) out << "  WARNING: " << result.model_misfit << "\n";
  for (const std::string& f : result.failures) out << "  FAILED: " << f << "\n";
}

}  // namespace gouge::coupling
