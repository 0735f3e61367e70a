#include "advise_command.hpp"

#include <cmath>
#include <cstdio>
#include <iostream>
#include <string>
#include <vector>

#include "command_line.hpp"
#include "dem/io/scene_prm.hpp"
#include "error_model.hpp"

namespace gouge::apps {
namespace {

struct Options {
  double tolerance = 0.05;
  std::string quantity = "mu_s";
  bool print_parameters = false;
};

std::string duration(double seconds) {
  char text[64];
  if (!std::isfinite(seconds)) return "?";
  if (seconds < 120)
    std::snprintf(text, sizeof text, "%.0f s", seconds);
  else if (seconds < 7200)
    std::snprintf(text, sizeof text, "%.1f min", seconds / 60);
  else if (seconds < 2 * 86400)
    std::snprintf(text, sizeof text, "%.1f h", seconds / 3600);
  else
    std::snprintf(text, sizeof text, "%.1f days", seconds / 86400);
  return text;
}

void print_budget(const ErrorBudget& b, const dem::SceneParameters& s, const ErrorModel& m) {
  const double gap = estimated_gap(s, m);
  std::printf("    %d disks, L = %g, v0 = %.3g (I = %.2g), time step %.4g (1/%.3g of a contact), shear strain %g\n",
              s.cell.disk_count, s.cell.length, s.loading.shear_velocity, inertial_number(s, gap),
              s.integration.time_step, dem::contact_duration(s) / s.integration.time_step, s.protocol.shear_strain);
  std::printf("    expected error (1 sigma, relative): rate bias %.2f %%, statistics %.2f %%, total %.2f %%%s%s\n",
              100 * b.rate, 100 * b.statistics, 100 * b.total, b.dominant.empty() ? "" : "; dominated by ",
              b.dominant.c_str());
  std::printf("    expected CPU time on this machine: %s\n", duration(b.cpu_seconds).c_str());
  for (const std::string& n : b.notes) std::printf("    note: %s\n", n.c_str());
}

int advise(const io::ParsedScene& parsed, const Options& o, const std::string& scene_file) {
  const ErrorModel& model = measured_error_model();
  const dem::SceneParameters& scene = parsed.scene;
  std::printf("gouge advise: %s, %s within %g %% (relative, one standard deviation)\n", scene_file.c_str(),
              o.quantity.c_str(), 100 * o.tolerance);
  std::printf("  from the measured error models (docs/accuracy.md): mu = %g, rotation %s\n",
              scene.material.contact.friction, scene.material.rotation ? "on" : "off");
  std::printf("  the scene as it is:\n");
  print_budget(predict(model, scene, o.quantity), scene, model);
  const Advice a = advise(model, scene, o.quantity, o.tolerance);
  if (!a.feasible) {
    std::printf("  no measured setting keeps %s within %g %%: %s\n", o.quantity.c_str(), 100 * o.tolerance,
                a.why_not.c_str());
    return exit_done;
  }
  std::printf("  the cheapest within the tolerance:\n");
  print_budget(a.budget, a.scene, model);
  std::printf(
      "    --set 'Cell/Number of disks=%d' --set 'Cell/Cell length=%.4g' --set 'Loading/Shear velocity=%.3g' "
      "--set 'Integration/Time step=%.4g' --set 'Protocol/Shear strain=%g'\n",
      a.scene.cell.disk_count, a.scene.cell.length, a.scene.loading.shear_velocity, a.scene.integration.time_step,
      a.scene.protocol.shear_strain);
  for (const std::string& w : measured_range_warnings(model, scene)) std::printf("  warning: %s\n", w.c_str());
  return exit_done;
}

}  // namespace

int advise_main(int argc, char** argv) {
  Options o;
  std::vector<std::string> overrides;
  CommandLine c;
  c.name = "advise";
  c.synopsis = {"SCENE.prm [--tolerance T] [--quantity mu_s|mu_h] [--set 'Section/Entry=value']..."};
  c.description =
      "Predicts the relative error (rate bias of a finite v0, statistics of the strain\n"
      "averaged) and the CPU time of SCENE.prm from the measured error models\n"
      "(docs/accuracy.md), and gives the cheapest cell size, shear velocity, time step and\n"
      "shear strain, among what was measured, that keep the quantity within T. Warns when\n"
      "the scene lies outside the measured quasi-static plateau.";
  c.positional = "scene file";
  c.options = {
      {"--tolerance", "T", "relative tolerance, in (0, 1) (default 0.05)",
       [&o](const std::string& v) { o.tolerance = parse_number("--tolerance", v, 1e-6, 0.999); }},
      {"--quantity", "Q", "mu_s (default) or mu_h",
       [&o](const std::string& v) {
         if (v != "mu_s" && v != "mu_h") throw io::InputError("option", "--quantity", v, "mu_s or mu_h");
         o.quantity = v;
       }},
  };
  add_set(c, overrides);
  add_print_parameters(c, o.print_parameters);
  return run_main(
      c, argc, argv, o.print_parameters, [] { std::fputs(io::default_scene_text().c_str(), stdout); },
      [&](const std::string& scene) {
        const io::ParsedScene parsed = io::read_scene(scene, io::parse_overrides(overrides));
        return advise(parsed, o, scene);
      },
      std::cout, std::cerr);
}

}  // namespace gouge::apps
