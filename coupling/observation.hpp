#pragma once
// The observation operator (DESIGN.md, "Coupling contract"; docs/coupling.md, "gouge
// compare"): what `gouge cg` would have produced for a continuum. An FE profile f(y')
// (x-averaged, at the Gauss levels of the layer y' ∈ [0, H]) is
//   (a) taken over the DEM's strain window: interpolated in γ = top displacement / H at
//       the shear strain of every snapshot of the window and averaged with equal weights,
//       as the DEM averages its snapshots;
//   (b) smoothed by the DEM's 1D kernel ψ (same family, width and cutoff) at the DEM's
//       profile bins y_b:  f_obs(y_b) = ∫ ψ(y_b − y) f(y) dy / ∫ ψ(y_b − y) dy over the
//       layer (renormalised: the DEM's mass- and inertia-weighted fields, velocity, spin,
//       rates, are ratios of kernel sums, so material beyond the walls is simply absent),
//       or ∫ ψ(y_b − y) f(y) dy without the denominator for densities (the DEM's stresses
//       are kernel sums: they fall off where the kernel leaves the layer, as the DEM's
//       do at its walls);
//   (c) mapped onto the DEM's coordinates, y = y' + offset, offset = the mid-plane of the
//       DEM's walls over the window − H/2 (mid-planes aligned).
// The frame and sign conventions (velocity relative to the mid-plane, stresses
// compression positive, Cosserat rotation as a rate) are applied by coupling/compare.hpp,
// which knows which FE profile stands for which DEM field.
//
// Quadrature: the FE profile is represented cell by cell by the Lagrange polynomial
// through its Gauss-level values (exact for the FE's polynomial fields, which a structured
// mesh of equal cells with q Gauss levels per cell gives when the levels are recognised),
// integrated against ψ by a composite 4-point Gauss rule on sub-intervals of at most w/8.
// When the levels are not those of equal cells, the profile is linear between levels and
// constant from the outermost levels to the plates.
#include <cstddef>
#include <vector>

#include "homogenization/kernel.hpp"

namespace gouge::coupling {

// The FE layer [0, H] in the DEM's y: y_dem = y_fe + offset.
struct LayerMap {
  double height = 0;  // H of the FE layer
  double offset = 0;  // DEM mid-plane − H/2
  // The DEM walls' mean positions over the window give the mid-plane.
  static LayerMap aligned_mid_planes(double fe_height, double dem_wall_bottom, double dem_wall_top) {
    return LayerMap{fe_height, 0.5 * (dem_wall_bottom + dem_wall_top) - 0.5 * fe_height};
  }
};

// The levels of a layer given on its unloaded height H where the layer is `loaded` high:
// the model's pressure step compacts it uniformly (uniaxial strain), so y' lies at y' h / H.
inline std::vector<double> loaded_levels(std::vector<double> levels, double unloaded, double loaded) {
  for (double& y : levels) y *= loaded / unloaded;
  return levels;
}

enum class KernelNormalisation {
  renormalised,  // ∫ψ f / ∫ψ over the layer (ratio fields: velocity, spin, rates)
  plain,         // ∫ψ f over the layer (densities: stresses)
};

// The representation of an FE profile on its levels: equal cells of `points_per_cell`
// Gauss–Legendre levels when recognised (tolerance 1e-8 H), else piecewise linear.
struct LevelLayout {
  bool gauss_cells = false;
  std::size_t cells = 0, points_per_cell = 0;
};
LevelLayout recognise_levels(const std::vector<double>& levels, double height);

// The Gauss levels of `cells` equal cells of [0, height], `points_per_cell` each
// (1 … 8), ascending: the FE's profile levels (docs/data-format-fe.md, `profiles/y`).
std::vector<double> gauss_levels(std::size_t cells, std::size_t points_per_cell, double height);

class ObservationOperator {
 public:
  // `levels`: the FE profile's y' (ascending, inside [0, H]); `bins`: the DEM's profile
  // bins (DEM coordinates). The weights are computed once; apply() is a matrix product.
  ObservationOperator(const homogenization::Kernel& kernel, const LayerMap& map, const std::vector<double>& levels,
                      const std::vector<double>& bins);

  // The observed profile at the bins; NaN where the kernel does not reach the layer.
  std::vector<double> apply(const std::vector<double>& values, KernelNormalisation normalisation) const;
  // ∫ψ(y_b − y) dy over the layer: 1 for bins whose support lies inside it.
  const std::vector<double>& layer_weight() const { return layer_weight_; }
  const LevelLayout& layout() const { return layout_; }

 private:
  std::size_t n_levels_ = 0;
  LevelLayout layout_;
  std::vector<double> weights_;  // bins × levels, row-major: f_obs = W f (plain)
  std::vector<double> layer_weight_;
};

// (a) The strain window. FE steps are (γ_k, profile_k) for the shear steps (k ≥ 1;
// entry 0 of fe.h5 is the pressure step, whose rates are zero, and is not used).
struct StrainWindowAverage {
  std::vector<std::size_t> steps;  // the FE steps with γ inside [γ_first, γ_last] of the snapshots
  std::vector<double> weights;     // per FE step (all steps): its weight in the average (sum 1)
  bool coincide = false;           // every snapshot strain is an FE step's (to 1e-9): a plain mean of those steps
};

// Each snapshot strain s takes the linear interpolation between the two FE shear steps
// around it (step 1's record below γ_1); the average gives each snapshot weight 1/N.
// `step_strain`: γ of every FE step (entry 0 included, ascending). Throws
// std::invalid_argument when a snapshot lies beyond the last FE step (the caller checks
// the range first, with a message naming the files).
StrainWindowAverage strain_window_average(const std::vector<double>& step_strain,
                                          const std::vector<double>& snapshot_strain);

// Whether a snapshot at strain s lies beyond the last FE step (at least two steps). A
// thousandth of a step past the last one counts as on it: the FE's strain is over its layer
// under p0, whose compaction matches the DEM's gap only to the FE's tolerance.
bool beyond_last_step(const std::vector<double>& step_strain, double s);

// Σ_k weights[k] profiles[k] bin by bin.
std::vector<double> weighted_average(const std::vector<std::vector<double>>& profiles,
                                     const std::vector<double>& weights);

}  // namespace gouge::coupling
