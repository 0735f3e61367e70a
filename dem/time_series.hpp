#pragma once
// The observables sampled during a run (paper, section "Effect of particle rotation").
// One row per sample; the table `series_fields` names each column once, for the
// HDF5 writer, the docs and the plots.
#include <array>
#include <string_view>
#include <vector>

namespace gouge::dem {

// The stages of a run, as the series' `stage` column and the snapshots hold them.
enum class Stage : int { compression = 0, relaxation = 1, shear = 2, finished = 3, probe = 4 };

const char* stage_name(Stage s);

// A row's stage as the `stage` column holds it.
constexpr double stage_value(Stage s) { return static_cast<double>(static_cast<int>(s)); }

struct Sample {
  double time = 0;              // model time since the start of the run
  double stage = 0;             // 0 compression, 1 relaxation, 2 shear, 4 elastic probe
  double shear_strain = 0;      // ∫ 2 v0 / gap dt since the start of the shear stage
  double mu_eff = 0;            // μ* = F_t / F_n
  double force_tangential = 0;  // F_t on the top plate, mean over the sample interval
  double force_normal = 0;      // F_n on the top plate, mean over the sample interval
  double void_ratio = 0;        // e = (A - A_d) / A_d, A = L × gap
  double power = 0;             // frictional power P (paper Eq. power), mean over the interval
  double heat = 0;              // h = ∫ P dt since the start of the run
  double kinetic_energy = 0;
  double elastic_energy = 0;       // contact springs and plate couplings
  double viscous_dissipation = 0;  // since the start of the run
  double rolling_dissipation = 0;  // plastic work of the rolling limit since the start (rolling resistance on)
  double drive_work = 0;           // work of the plates' horizontal drive since the start
  double load_work = 0;            // work of the normal load p0 L since the start
  double acoustic_emission = 0;    // |acceleration| of the disk nearest the centre
  double coordination = 0;         // contacts per free disk
  double sliding_fraction = 0;     // contacts at the Coulomb limit / contacts
  double plate_top_y = 0;
  double plate_bottom_y = 0;
  double plate_offset_x = 0;  // displacement of the top plate relative to the bottom one
  // Contact kinematics (paper Figs. "modes_mu", "quake" (e)), when switched on.
  double mean_abs_rolling = 0;
  double mean_abs_dislocation = 0;
  double mean_abs_sliding = 0;
  double mean_abs_rigid_body = 0;
  double homothetic_fraction = 0;
  double antithetic_fraction = 0;
  // The dissipation budget (dissipation_budget.hpp), when switched on: work since the
  // start of the run, and the springs and sampled power at the sample.
  double budget_friction_free_free = 0;
  double budget_friction_bottom_plate = 0;
  double budget_friction_top_plate = 0;
  double budget_released_on_opening = 0;
  double budget_viscous_normal = 0;
  double budget_viscous_tangential = 0;
  double budget_viscous_coupling = 0;
  double budget_viscous_body_translation = 0;
  double budget_viscous_body_spin = 0;
  double budget_elastic_normal = 0;
  double budget_elastic_tangential = 0;
  double budget_sampled_power = 0;
};

struct SeriesField {
  std::string_view name;
  double Sample::*member;
  std::string_view meaning;
  bool kinematics = false;  // only measured with Output/Contact kinematics on
  bool rolling = false;     // only with rolling resistance on (Material/Rolling friction > 0)
  bool budget = false;      // only with Output/Dissipation budget on
};

inline constexpr std::array<SeriesField, 39> series_fields{{
    {"time", &Sample::time, "model time since the start of the run"},
    {"stage", &Sample::stage, "0 compression, 1 relaxation, 2 shear"},
    {"shear_strain", &Sample::shear_strain, "integral of 2 v0 / gap dt over the shear stage"},
    {"mu_eff", &Sample::mu_eff, "mu* = F_t / F_n on the top plate"},
    {"force_tangential", &Sample::force_tangential,
     "F_t: -sum f_x of the gouge on the top plate's disks, interval mean"},
    {"force_normal", &Sample::force_normal, "F_n: sum f_y of the gouge on the top plate's disks, interval mean"},
    {"void_ratio", &Sample::void_ratio, "e = (A - A_d)/A_d with A = L x gap, A_d all disks"},
    {"power", &Sample::power, "frictional power P = sum_c f_t (v_t - dDx_t/dt), interval mean"},
    {"heat", &Sample::heat, "h = integral of P dt since the start of the run"},
    {"kinetic_energy", &Sample::kinetic_energy, "translational + rotational, disks and top wall"},
    {"elastic_energy", &Sample::elastic_energy, "contact springs kn, kt (and k_r) and the plate couplings"},
    {"viscous_dissipation", &Sample::viscous_dissipation, "energy lost to all viscous terms since the start"},
    {"rolling_dissipation", &Sample::rolling_dissipation,
     "energy removed by the rolling-resistance limit since the start", false, true},
    {"drive_work", &Sample::drive_work, "work of the horizontal plate drive since the start"},
    {"load_work", &Sample::load_work, "work of the normal load p0 L since the start"},
    {"acoustic_emission", &Sample::acoustic_emission, "|acceleration| of the disk nearest the cell centre"},
    {"coordination", &Sample::coordination, "(2 free-free + free-plate contacts) / free disks"},
    {"sliding_fraction", &Sample::sliding_fraction, "fraction of contacts at the Coulomb limit"},
    {"plate_top_y", &Sample::plate_top_y, "height of the top wall"},
    {"plate_bottom_y", &Sample::plate_bottom_y, "height of the bottom wall"},
    {"plate_offset_x", &Sample::plate_offset_x, "horizontal displacement of the top plate relative to the bottom one"},
    {"mean_abs_rolling", &Sample::mean_abs_rolling, "mean over contacts of |V_roll|", true},
    {"mean_abs_dislocation", &Sample::mean_abs_dislocation, "mean over contacts of |V_dis|", true},
    {"mean_abs_sliding", &Sample::mean_abs_sliding, "mean over contacts of |V_slid|", true},
    {"mean_abs_rigid_body", &Sample::mean_abs_rigid_body, "mean over contacts of |V_rb|", true},
    {"homothetic_fraction", &Sample::homothetic_fraction, "fraction of contacts with a homothetic couple", true},
    {"antithetic_fraction", &Sample::antithetic_fraction, "fraction of contacts with an antithetic couple", true},
    {"budget_friction_free_free", &Sample::budget_friction_free_free,
     "Coulomb work between two free disks since the start, without the released energy", false, false, true},
    {"budget_friction_bottom_plate", &Sample::budget_friction_bottom_plate,
     "Coulomb work between free disks and the bottom plate's disks since the start", false, false, true},
    {"budget_friction_top_plate", &Sample::budget_friction_top_plate,
     "Coulomb work between free disks and the top plate's disks since the start", false, false, true},
    {"budget_released_on_opening", &Sample::budget_released_on_opening,
     "energy of the tangential springs of pairs that opened, since the start (in heat)", false, false, true},
    {"budget_viscous_normal", &Sample::budget_viscous_normal, "work of the contacts' normal dashpots since the start",
     false, false, true},
    {"budget_viscous_tangential", &Sample::budget_viscous_tangential,
     "work of the contacts' tangential (and rolling) dashpots since the start", false, false, true},
    {"budget_viscous_coupling", &Sample::budget_viscous_coupling,
     "work of the plate disks' wall-coupling dashpots since the start", false, false, true},
    {"budget_viscous_body_translation", &Sample::budget_viscous_body_translation,
     "work of the body viscosity on translation since the start", false, false, true},
    {"budget_viscous_body_spin", &Sample::budget_viscous_body_spin,
     "work of the body viscosity on spin since the start", false, false, true},
    {"budget_elastic_normal", &Sample::budget_elastic_normal, "normal springs 1/2 kn Dx_n^2 of the contacts", false,
     false, true},
    {"budget_elastic_tangential", &Sample::budget_elastic_tangential,
     "tangential springs 1/2 kt Dx_t^2 of the contacts (and rolling springs)", false, false, true},
    {"budget_sampled_power", &Sample::budget_sampled_power,
     "paper's P with dDx_t/dt differenced over the interval since the previous observation", false, false, true},
}};

using TimeSeries = std::vector<Sample>;

inline std::vector<double> column(const TimeSeries& series, double Sample::*member) {
  std::vector<double> c;
  c.reserve(series.size());
  for (const Sample& s : series) c.push_back(s.*member);
  return c;
}

}  // namespace gouge::dem
