#include "continuum/closed_form_shear_layer.hpp"

#include <cmath>

namespace gouge::continuum {
ClosedFormShearLayer::ClosedFormShearLayer(const CosseratElasticity& elasticity, const double height,
                                           const double top_displacement, const double normal_pressure,
                                           const bool rotation_fixed)
    : el(elasticity),
      H(height),
      delta(top_displacement),
      p0(normal_pressure),
      layered(rotation_fixed && elasticity.coupling_modulus > 0.0) {
  const double G = el.shear_modulus, Gc = el.coupling_modulus;
  if (layered) {
    k = 1.0 / el.boundary_layer_length();  // Eq. (S5)
    // Eq. (S7): u_x(H) = delta fixes the uniform shear traction.
    tau = delta * (G + Gc) / (H + (Gc / G) * (H - 2.0 * std::tanh(0.5 * k * H) / k));
  } else
    tau = delta * G / H;  // classical simple shear
}

double ClosedFormShearLayer::cosh_ratio(const double y) const {
  const double a = k * (y - 0.5 * H), c = 0.5 * k * H;
  return (std::exp(a - c) + std::exp(-a - c)) / (1.0 + std::exp(-2.0 * c));
}

double ClosedFormShearLayer::sinh_ratio(const double y) const {
  const double a = k * (y - 0.5 * H), c = 0.5 * k * H;
  return (std::exp(a - c) - std::exp(-a - c)) / (1.0 + std::exp(-2.0 * c));
}

double ClosedFormShearLayer::rotation(const double y) const {
  const double G = el.shear_modulus;
  if (!layered)
    return (el.coupling_modulus > 0.0) ? -tau / (2.0 * G) : 0.0;  // free omega follows the continuum rotation
  return -tau / (2.0 * G) * (1.0 - cosh_ratio(y));                // Eq. (S6)
}

double ClosedFormShearLayer::rotation_derivative(const double y) const {
  if (!layered) return 0.0;
  return tau / (2.0 * el.shear_modulus) * k * sinh_ratio(y);
}

double ClosedFormShearLayer::displacement_x(const double y) const {
  const double G = el.shear_modulus, Gc = el.coupling_modulus;
  if (!layered) return delta * y / H;
  // int_0^y omega, Eq. (S8)
  const double integral_omega = -tau / (2.0 * G) * (y - (sinh_ratio(y) + sinh_ratio(H)) / k);
  return (tau * y - 2.0 * Gc * integral_omega) / (G + Gc);
}

double ClosedFormShearLayer::displacement_x_derivative(const double y) const {
  const double G = el.shear_modulus, Gc = el.coupling_modulus;
  if (!layered) return delta / H;
  return (tau - 2.0 * Gc * rotation(y)) / (G + Gc);  // Eq. (S3)
}

double ClosedFormShearLayer::displacement_y(const double y) const {
  return -p0 * y / (el.lame_lambda() + 2.0 * el.shear_modulus);
}

double ClosedFormShearLayer::displacement_y_derivative(const double) const {
  return -p0 / (el.lame_lambda() + 2.0 * el.shear_modulus);
}
}  // namespace gouge::continuum
