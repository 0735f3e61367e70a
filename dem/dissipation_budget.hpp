#pragma once
// The dissipation budget (Output/Dissipation budget, docs/physics.md "Dissipation
// budget"): where the plates' work goes, by contact class and by term, to test which
// accounting gives the paper's frictional power coefficient mu_h. A diagnostic: it
// reads the state before each force evaluation and changes no trajectory, so a run with
// it on is the run with it off, bit for bit, plus these columns.
#include <array>
#include <cstdint>
#include <limits>
#include <string_view>
#include <vector>

namespace gouge::dem {

struct DissipationBudget {
  // Since the start of the run. The Coulomb correction's work (kt slip times the mean
  // Δx_t, as the engine counts it) by the classes of the pair's two disks; the energy
  // the tangential spring of an opening pair still held is apart. Their sum is the
  // engine's frictional dissipation.
  double friction_free_free = 0;
  double friction_bottom_plate = 0;  // free disk against a disk of the bottom plate
  double friction_top_plate = 0;
  double released_on_opening = 0;
  // The viscous work, by term: the contacts' normal dashpots δ0 m γn v_n², their
  // tangential ones δ0 m γt v_t² (and the rolling dashpots with rolling resistance), the
  // plate disks' couplings to their walls, and the body viscosity on translation and on
  // spin. Each is the power at the half-step velocities the forces use, times dt; the
  // engine counts the body terms through its two half kicks, so their sum matches the
  // engine's viscous dissipation to O(dt) of the body terms only.
  double viscous_normal = 0;
  double viscous_tangential = 0;
  double viscous_coupling = 0;
  double viscous_body_translation = 0;
  double viscous_body_spin = 0;

  // At the last observed step (a sample or a snapshot): the contacts' springs, normal
  // ½ kn Δx_n² and tangential ½ kt Δx_t² (with the rolling springs under rolling
  // resistance), and the paper's estimator of the frictional power,
  //   P_s = Σ_c f_t (v_t - [Δx_t(t) - Δx_t(t_prev)] / (t - t_prev)),
  // with f_t and v_t at the observed step and Δx_t differenced over the interval since
  // the previous observation (a pair absent then counts Δx_t(t_prev) = 0).
  double elastic_normal = 0;
  double elastic_tangential = 0;
  double sampled_power = 0;

  // The estimator's memory: Δx_t of the listed pairs at the previous observation, keyed
  // i n + j and sorted, and its time. Not kept in checkpoints: a resumed run starts it
  // from the history it resumes with, at the time it resumes.
  std::vector<std::uint64_t> previous_pairs;
  std::vector<double> previous_displacement;
  double previous_time = std::numeric_limits<double>::quiet_NaN();
};

// The budget's totals since the start, by name: what a checkpoint keeps of it.
struct BudgetTotal {
  std::string_view name;
  double DissipationBudget::*member;
};
inline constexpr std::array<BudgetTotal, 9> budget_totals{{
    {"friction_free_free", &DissipationBudget::friction_free_free},
    {"friction_bottom_plate", &DissipationBudget::friction_bottom_plate},
    {"friction_top_plate", &DissipationBudget::friction_top_plate},
    {"released_on_opening", &DissipationBudget::released_on_opening},
    {"viscous_normal", &DissipationBudget::viscous_normal},
    {"viscous_tangential", &DissipationBudget::viscous_tangential},
    {"viscous_coupling", &DissipationBudget::viscous_coupling},
    {"viscous_body_translation", &DissipationBudget::viscous_body_translation},
    {"viscous_body_spin", &DissipationBudget::viscous_body_spin},
}};

}  // namespace gouge::dem
