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

namespace gouge::coupling {

// The entries of `gouge fe`'s Material and Plasticity sections that a calibration sets;
// angles in degrees as in the parameter file. The invariant weights a1, a2, a3 and the
// cohesion stay at the FE defaults (held, docs/coupling.md).
struct MaterialParameters {
  double shear_modulus = 1, poisson_ratio = 0.25, coupling_modulus = 1, internal_length = 1;
  double friction_angle = 30, residual_friction_angle = 0, friction_hardening = 0, dilatancy_angle = 0;
};
continuum::ConstitutiveLaw constitutive_law(const MaterialParameters& m);

struct StrainWindow {
  double from = 0, to = 0;
};

struct ForwardSettings {
  // `height`: the column's unloaded height, set to the DEM's gap at the start of the shear
  // (the DEM's gap is already under p0; the column's elastic pressure step compacts it by
  // p0 H / M more, a few per cent: docs/coupling.md, "What the model cannot follow").
  double height = 80, pressure = 1e-3;
  double strain_max = 1;      // γ at the last step
  unsigned int steps = 50;    // equal shear steps after the pressure step
  unsigned int cells = 16;    // column elements
  unsigned int degree = 2;    // of u and ω
  unsigned int max_cuts = 8;  // halvings of a step whose Newton fails
  std::vector<StrainWindow> windows;
};

struct WindowProfiles {
  std::vector<double> y;  // the column's Gauss levels, 0 at the bottom plate
  std::vector<double> velocity, spin, cosserat_rotation;
  double height = 0;            // the layer's mean height over the window
  double reference_height = 0;  // of the levels' configuration (the unloaded height)
};

struct ForwardResult {
  bool converged = false;
  std::string failure;                       // why not
  std::vector<double> strain, mu, dilation;  // per converged step
  std::vector<WindowProfiles> windows;       // one per settings.windows
};

ForwardResult simulate(const MaterialParameters& material, const ForwardSettings& settings);

}  // namespace gouge::coupling
