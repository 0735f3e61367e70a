// The dissipation budget's accumulators (dissipation_budget.hpp). Each force evaluation
// is read once more, serially, from the state its pair pass is about to read: the law is
// evaluated on a copy of each pair's history, so nothing the engine keeps is written.
#include <cmath>
#include <span>
#include <utility>
#include <vector>
#include <type_traits>

#include "contact_laws.hpp"
#include "pair_geometry.hpp"
#include "shear_cell.hpp"
#include "wall_coupling.hpp"

namespace gouge::dem {

void ShearCell::accumulate_budget() {
  with_contact_law(scene_.material, [&]<class Law>(std::type_identity<Law>) { accumulate_budget_with<Law>(); });
}

template <class Law>
void ShearCell::accumulate_budget_with() {
  constexpr std::size_t H = Law::history_size;
  const Law law = make_contact_law<Law>(scene_.material);
  const bool history = law.has_history();  // without, the pair pass reads zeros
  const auto& contact = scene_.material.contact;
  const auto& p = state_.particles;
  const auto& list = state_.list;
  const double dt = scene_.integration.time_step;
  const StateView s = view(p);
  const std::size_t free = p.free_count, top = p.top_begin(), n = p.size();
  const bool rotation = scene_.material.rotation;
  DissipationBudget& b = state_.budget;
  double friction[3] = {0, 0, 0};  // free-free, free-bottom plate, free-top plate
  double released = 0, normal = 0, tangential = 0;
  for (std::uint32_t i = 0; i < free; ++i)  // a plate disk's row is empty
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const PairGeometry g = rotation ? pair_geometry<true>(s, cell_, i, j) : pair_geometry<false>(s, cell_, i, j);
      double h[H];
      for (std::size_t q = 0; q < H; ++q) h[q] = history ? list.history[k * H + q] : 0.0;
      const ContactPair c = contact_pair(g, s, list.effective_mass[k], i, j);
      if (!g.touching) {
        released += law.released_on_opening(c, std::span<const double, H>(h)).frictional;
        continue;
      }
      const ContactResponse f = law.evaluate(c, dt, std::span<double, H>(h));
      friction[j < free ? 0 : (j < top ? 1 : 2)] += f.frictional_work;
      const double dashpot_n = g.overlap / contact.mean_radius * c.effective_mass * contact.normal_damping *
                               g.normal_velocity * g.normal_velocity;
      normal += dashpot_n;
      tangential += f.viscous_power - dashpot_n;
    }
  // The plate disks' couplings, as finish_forces evaluates them (relative to each wall).
  const auto& w = state_.walls;
  double coupling = 0;
  for (std::size_t k = free; k < n; ++k) {
    const bool bottom = k < top;
    const double delta = bottom ? (w.bottom_y + p.rest_offset[k]) - p.y[k] : p.y[k] - (w.top_y - p.rest_offset[k]);
    const double approach = bottom ? -p.vy[k] : p.vy[k] - w.top_velocity;
    coupling +=
        wall_coupling(contact.normal_stiffness, contact.normal_damping, p.mass[k], delta, approach).viscous_power;
  }
  double translation = 0, spin = 0;
  if (state_.body_viscosity > 0)
    for (std::size_t i = 0; i < free; ++i) {
      translation += p.mass[i] * (p.vx[i] * p.vx[i] + p.vy[i] * p.vy[i]);
      if (rotation) spin += p.mass[i] * p.radius[i] * p.radius[i] * p.spin[i] * p.spin[i];
    }
  b.friction_free_free += friction[0];
  b.friction_bottom_plate += friction[1];
  b.friction_top_plate += friction[2];
  b.released_on_opening += released;
  b.viscous_normal += normal * dt;
  b.viscous_tangential += tangential * dt;
  b.viscous_coupling += coupling * dt;
  b.viscous_body_translation += state_.body_viscosity * translation * dt;
  b.viscous_body_spin += state_.body_viscosity * spin * dt;
}

template void ShearCell::accumulate_budget_with<ContactLaw>();
template void ShearCell::accumulate_budget_with<RollingResistanceLaw>();

// Apart from observe_contacts_with, whose arithmetic stays that of a run without the
// budget (the same bits in the snapshots' contact forces).
template <class Law>
void ShearCell::observe_budget_with() {
  constexpr std::size_t H = Law::history_size;
  const Law law = make_contact_law<Law>(scene_.material);
  const auto& p = state_.particles;
  const auto& list = state_.list;
  const double dt = scene_.integration.time_step, kn = scene_.material.contact.normal_stiffness;
  const StateView s = view(p);
  const std::size_t n = p.size();
  const bool rotation = scene_.material.rotation;
  DissipationBudget& b = state_.budget;
  const double interval = state_.totals.time - b.previous_time;
  std::vector<std::uint64_t> pairs;
  std::vector<double> displacement;
  std::size_t before = 0;  // both lists are sorted by key
  double normal = 0, tangential = 0, power = 0;
  for (std::uint32_t i = 0; i < p.free_count; ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const PairGeometry g = rotation ? pair_geometry<true>(s, cell_, i, j) : pair_geometry<false>(s, cell_, i, j);
      if (!g.touching) continue;
      double h[H];
      for (std::size_t q = 0; q < H; ++q) h[q] = list.history[k * H + q];  // as observe_contacts_with
      const ContactPair c = contact_pair(g, s, list.effective_mass[k], i, j);
      const ContactResponse f = law.evaluate(c, dt, std::span<double, H>(h));
      const double spring_n = 0.5 * kn * g.overlap * g.overlap;
      normal += spring_n;
      tangential += law.elastic_energy(c, std::span<const double, H>(h)) - spring_n;
      const std::uint64_t key = static_cast<std::uint64_t>(i) * n + j;
      while (before < b.previous_pairs.size() && b.previous_pairs[before] < key) ++before;
      const double then =
          before < b.previous_pairs.size() && b.previous_pairs[before] == key ? b.previous_displacement[before] : 0.0;
      if (interval > 0) power += f.tangential * (g.tangential_velocity - (h[0] - then) / interval);
      pairs.push_back(key);
      displacement.push_back(h[0]);
    }
  b.elastic_normal = normal;
  b.elastic_tangential = tangential;
  b.sampled_power = power;  // 0 at an observation at the time the memory started
  b.previous_pairs = std::move(pairs);
  b.previous_displacement = std::move(displacement);
  b.previous_time = state_.totals.time;
}

template void ShearCell::observe_budget_with<ContactLaw>();
template void ShearCell::observe_budget_with<RollingResistanceLaw>();

void ShearCell::start_budget_memory() {
  const auto& p = state_.particles;
  const auto& list = state_.list;
  DissipationBudget& b = state_.budget;
  b.previous_pairs.clear();
  b.previous_displacement.clear();
  const bool history = contact_law_has_history(scene_.material);
  for (std::uint32_t i = 0; i < p.free_count; ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const double dxt = history ? list.history[k * list.history_size] : 0.0;
      if (dxt == 0) continue;  // an absent pair counts 0
      b.previous_pairs.push_back(static_cast<std::uint64_t>(i) * p.size() + list.partner[k]);
      b.previous_displacement.push_back(dxt);
    }
  b.previous_time = state_.totals.time;
}

}  // namespace gouge::dem
