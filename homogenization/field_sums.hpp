#pragma once
// The kernel sums from which every field is derived (docs/homogenization.md, "Sums"):
// for each node, Σ_p q_p φ(r - x_p) over disks and Σ_c q_c Λ_c(r) over contacts, with
// Λ_c the kernel's integral along the branch segment. Time averaging over a window is
// the mean of these sums; fields are ratios of averaged sums (fields.hpp).
#include <bitset>
#include <cstddef>
#include <vector>

#include "coordinates.hpp"
#include "discrete_quantities.hpp"
#include "kernel.hpp"

namespace gouge::homogenization {

// One slot per sum, stored node-major (node * sum_count + slot).
enum Sum : std::size_t {
  // disks, weight φ
  s_area,
  s_mass,
  s_px,
  s_py,
  s_mvxx,
  s_mvxy,
  s_mvyy,  // πR², m, m v, m v v
  s_inertia,
  s_iw,
  s_iww,
  s_ivx,
  s_ivy,
  s_iwvx,
  s_iwvy,  // I, I ω, I ω², I v, I ω v
  s_mdx,
  s_mdy,
  s_mdxx,
  s_mdxy,
  s_mdyy,  // m Δ, m Δ Δ  (Δ = x_p - r)
  s_mdxvx,
  s_mdxvy,
  s_mdyvx,
  s_mdyvy,  // m Δ_i v_j
  // contact ends, weight φ at the disk's centre
  s_ends,
  s_wc,
  s_wh,
  s_wa,  // 1, W, W^h, W^a
  // contacts, weight Λ along the branch
  s_contacts,
  s_sxx,
  s_sxy,
  s_syx,
  s_syy,
  s_mx,
  s_my,  // 1, b_i F_j, b_i μ
  s_roll,
  s_dis,
  s_slid,
  s_sliding,  // |V_roll|, |V_dis|, |V_slid|, sliding flag
  sum_count
};

// A selection of sums (the ones some requested field reads, fields.hpp).
using SumSet = std::bitset<sum_count>;
inline SumSet all_sums() { return SumSet().set(); }

// The sums are accumulated in groups, each with one loop's worth of work; a group none
// of whose sums is needed is skipped (its slots stay 0). The contact line integrals are
// the costly part: one kernel line integral per contact and node.
struct SumGroups {
  bool disk_mass = true;      // s_area .. s_py
  bool disk_kinetic = true;   // m v v
  bool disk_inertia = true;   // I, I ω, ...
  bool disk_gradient = true;  // m Δ, m Δ Δ, m Δ v
  bool contact_ends = true;   // s_ends .. s_wa
  bool contact_lines = true;  // s_contacts .. s_sliding
  bool any_disk() const { return disk_mass || disk_kinetic || disk_inertia || disk_gradient || contact_ends; }
  bool contacts() const { return contact_ends || contact_lines; }  // contact data needed at all
};
SumGroups sum_groups(const SumSet& needed);

struct FieldSums {
  std::vector<double> value;  // size() nodes × sum_count
  std::size_t nodes = 0;
  bool sliding_velocity_known = true;

  explicit FieldSums(std::size_t node_count = 0) : value(node_count * sum_count, 0.0), nodes(node_count) {}
  double operator()(std::size_t node, Sum s) const { return value[node * sum_count + s]; }
  double* at(std::size_t node) { return value.data() + node * sum_count; }

  void add(const FieldSums& other, double weight = 1.0);  // this += weight other
  void scale(double factor);
};

// The sums of one snapshot on a grid / a profile. `disks` and `contacts` come from
// discrete_quantities.hpp for the same snapshot (`contacts` may be empty when `groups`
// needs none). Each slot of a group accumulated holds the same value whatever the other
// groups: the groups only decide which slots are added to.
FieldSums accumulate(const Grid2D& grid, const Kernel& kernel, const dem::Snapshot& s, const DiskQuantities& disks,
                     const std::vector<ContactQuantities>& contacts, const SumGroups& groups = {});
FieldSums accumulate(const Profile& profile, const Kernel& kernel, const dem::Snapshot& s, const DiskQuantities& disks,
                     const std::vector<ContactQuantities>& contacts, const SumGroups& groups = {});

}  // namespace gouge::homogenization
