#pragma once
// The calibration's forward model: the shear layer of `gouge fe` as its exact 1D
// reduction (continuum/cosserat_column.hpp), driven through the DEM's shear history
// (docs/coupling.md, "The forward model"). It returns what the DEM measures, in the
// DEM's normalisation: μ*(γ) = τ/p0 at the top plate, the gap's change Δh(γ) since the
// start of the shear, and per strain window the rate profiles per unit of shear rate:
// velocity u_x / v0 in the frame of plates moving at ±v0, spin ω̇/γ̇ and Cosserat
// rotation (ω̇ − Ω̇)/γ̇, with γ̇ = 2 v0 / h the DEM's nominal shear rate.
#include <string>
#include <vector>

#include "continuum/constitutive_law.hpp"
#include "continuum/void_ratio_profile.hpp"

namespace gouge::coupling {

// The entries of `gouge fe`'s Material and Plasticity sections that a calibration sets;
// angles in degrees as in the parameter file. The invariant weights a1, a2, a3 and the
// cohesion stay at the FE defaults (held, docs/coupling.md). With `critical_state` the
// dilatancy is the state's, β = −k_d (e − e_c), and μ = μ(γ_p)(1 − k_μ (e − e_c))
// (continuum/cosserat_plasticity.hpp); the dilatancy angle is then not used.
struct MaterialParameters {
  double shear_modulus = 1, poisson_ratio = 0.25, coupling_modulus = 1, internal_length = 1;
  double friction_angle = 30, residual_friction_angle = 0, friction_hardening = 0, dilatancy_angle = 0;
  bool critical_state = false;
  double critical_void_ratio = 0.25, dilatancy_rate = 0, strength_rate = 0;  // e_c, k_d, k_μ
};
// `initial_void_ratio`: e0 of the layer before shear (the critical-state law's start; the
// constant law ignores it).
continuum::ConstitutiveLaw constitutive_law(const MaterialParameters& m, double initial_void_ratio = 0.25);

struct StrainWindow {
  double from = 0, to = 0;
};

struct ForwardSettings {
  // `height`: the layer's height under p0 at the start of the shear, the DEM's gap there
  // (already under p0). The column starts from unloaded_height(), so that its elastic
  // pressure step ends at this height; γ is the plate's displacement over it.
  double height = 80, pressure = 1e-3;
  double strain_max = 1;       // γ at the last step
  unsigned int steps = 50;     // equal shear steps after the pressure step
  bool graded_start = true;    // the first two steps in eighths (gouge fe's load path: false)
  unsigned int cells = 16;     // column elements
  unsigned int degree = 2;     // of u and ω
  unsigned int max_cuts = 8;   // halvings of a step whose Newton fails
  bool rotation_fixed = true;  // ω = 0 at both plates (gouge fe's 'Rotation at plates' = fixed), else free
  // The void ratio before shear: e0 where `initial_void_ratio_profile` is empty, else the
  // profile's e at each level (piecewise linear in y/h, held at its ends) with e0 its mean.
  double initial_void_ratio = 0.25;
  continuum::VoidRatioProfile initial_void_ratio_profile;  // (y/h, e), continuum/void_ratio_profile.hpp
  std::vector<StrainWindow> windows;
};

struct WindowProfiles {
  // The column's Gauss levels, 0 at the bottom plate, in the layer under p0 at the shear's
  // start (the unloaded levels compacted by the pressure step, h0 = reference_height high).
  std::vector<double> y;
  std::vector<double> velocity, spin, cosserat_rotation;
  std::vector<double> couple_stress;  // m_y / p0 (a length), the mean over the window's steps
  double height = 0;                  // the layer's mean height over the window
  double reference_height = 0;        // of the levels' configuration: h0, the layer under p0
};

struct ForwardResult {
  bool converged = false;
  std::string failure;                       // why not
  std::vector<double> strain, mu, dilation;  // per converged step
  std::vector<WindowProfiles> windows;       // one per settings.windows
};

ForwardResult simulate(const MaterialParameters& material, const ForwardSettings& settings);
// The same column for any law of `gouge fe`'s family, including what a calibration holds
// (the invariant weights, the cohesion): the round trips make truths with it that the
// fitted MaterialParameters cannot express (tests/coupling/physics_calibration.cpp).
ForwardResult simulate(const continuum::ConstitutiveLaw& law, const ForwardSettings& settings);

// The unloaded height H of a layer that the model's elastic pressure step compacts to
// `loaded`: the step is uniaxial strain (x-periodic layer, plane strain), ε_yy = −p0/M
// with M = λ + 2G, so H = loaded / (1 − p0/M). `gouge fe`'s Geometry/Height.
double unloaded_height(const MaterialParameters& material, double loaded, double pressure);

}  // namespace gouge::coupling
