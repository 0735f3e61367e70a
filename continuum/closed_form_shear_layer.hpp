// Closed-form solution of the linear elastic plane-strain Cosserat shear layer
// 0 < y < H, periodic (infinite) in x, bottom fixed, top displaced by delta along
// x under the normal pressure p0, micro-rotation omega = 0 on both plates
// (or free: zero couple traction). Derivation in docs/continuum.md, Eqs. (S1)-(S8).
#pragma once

#include "continuum/cosserat_elasticity.hpp"

namespace gouge::continuum {
class ClosedFormShearLayer {
 public:
  ClosedFormShearLayer(const CosseratElasticity& elasticity, double height, double top_displacement,
                       double normal_pressure, bool rotation_fixed_at_plates);

  double shear_stress() const { return tau; }  // sigma_yx, uniform (Eq. (S2))
  double displacement_x(double y) const;
  double displacement_y(double y) const;
  double rotation(double y) const;                   // omega
  double displacement_x_derivative(double y) const;  // d u_x / dy
  double displacement_y_derivative(double y) const;
  double rotation_derivative(double y) const;  // d omega / dy
  double decay_rate() const { return k; }      // k of Eq. (S5); 0 without boundary layers

 private:
  // cosh(k (y - H/2)) / cosh(k H / 2) and sinh(k (y - H/2)) / cosh(k H/2),
  // written without overflow for large k H.
  double cosh_ratio(double y) const;
  double sinh_ratio(double y) const;

  CosseratElasticity el;
  double H, delta, p0;
  bool layered;  // boundary layers present (G_c > 0 and omega fixed)
  double k = 0.0;
  double tau = 0.0;
};
}  // namespace gouge::continuum
