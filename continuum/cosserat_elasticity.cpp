#include "continuum/cosserat_elasticity.hpp"

#include "io/input_error.hpp"

#include <cmath>
#include <sstream>

namespace gouge::continuum {
double CosseratElasticity::bulk_modulus() const {
  return 2.0 * shear_modulus * (1.0 + poisson_ratio) / (3.0 * (1.0 - 2.0 * poisson_ratio));
}

double CosseratElasticity::lame_lambda() const { return bulk_modulus() - 2.0 * shear_modulus / 3.0; }

double CosseratElasticity::bending_modulus() const { return 2.0 * shear_modulus * internal_length * internal_length; }

double CosseratElasticity::boundary_layer_length() const {
  const double G = shear_modulus, Gc = coupling_modulus;
  if (Gc <= 0.0) return INFINITY;
  return std::sqrt(bending_modulus() * (G + Gc) / (4.0 * G * Gc));
}

namespace {
GeneralisedMatrix zero_matrix() {
  GeneralisedMatrix m{};
  for (auto& row : m) row.fill(0.0);
  return m;
}

void add_scaled(GeneralisedMatrix& a, double s, const GeneralisedMatrix& b) {
  for (unsigned int i = 0; i < n_generalised; ++i)
    for (unsigned int j = 0; j < n_generalised; ++j) a[i][j] += s * b[i][j];
}

// Named by the parameter-file entry; the caller adds the section.
[[noreturn]] void out_of_range(const std::string& name, double value, const std::string& range,
                               const std::string& as = "") {
  std::ostringstream os;
  os << value << as;
  throw io::InputError("parameter", name, os.str(), "outside the allowed range " + range);
}
}  // namespace

void validate(const CosseratElasticity& e) {
  if (!(e.shear_modulus > 0.0)) out_of_range("Shear modulus", e.shear_modulus, "(0, inf)");
  // Pure displacement elements and a residual tolerance relative to the
  // load: measured on the plastic shear layer, nu = 0.4999 (K/G = 5000) gives
  // the friction of nu = 0.49 to 1e-5, nu = 0.499999 exhausts the step cuts
  // (the residual cannot fall below the round-off of K tr(eps)).
  if (!(e.poisson_ratio > -1.0 && e.poisson_ratio <= max_poisson_ratio))
    out_of_range("Poisson ratio", e.poisson_ratio,
                 "(-1, 0.4999] (K/G <= 5000: nearer 0.5 the volumetric stiffness swamps the round-off of the "
                 "residual; 0.5 is incompressible, not supported)");
  if (!(e.coupling_modulus >= 0.0)) out_of_range("Coupling modulus", e.coupling_modulus, "[0, inf)");
  if (!(e.internal_length > 0.0)) out_of_range("Internal length", e.internal_length, "(0, inf)");
}

GeneralisedMatrix projector_volumetric() {
  auto p = zero_matrix();
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j) p[i][j] = 1.0 / 3.0;
  return p;
}

GeneralisedMatrix projector_deviatoric() {
  auto p = zero_matrix();
  for (unsigned int i = 0; i < 3; ++i)
    for (unsigned int j = 0; j < 3; ++j) p[i][j] = (i == j ? 1.0 : 0.0) - 1.0 / 3.0;
  p[xy][xy] = p[yx][yx] = p[xy][yx] = p[yx][xy] = 0.5;
  return p;
}

GeneralisedMatrix projector_skew() {
  auto p = zero_matrix();
  p[xy][xy] = p[yx][yx] = 0.5;
  p[xy][yx] = p[yx][xy] = -0.5;
  return p;
}

GeneralisedMatrix projector_couple() {
  auto p = zero_matrix();
  p[mx][mx] = p[my][my] = 1.0;
  return p;
}

GeneralisedMatrix CosseratElasticity::stiffness() const {
  // The projectors are built once (every return map asks for D).
  static const GeneralisedMatrix volumetric = projector_volumetric(), deviatoric = projector_deviatoric(),
                                 skew = projector_skew(), couple = projector_couple();
  auto d = zero_matrix();
  add_scaled(d, 3.0 * bulk_modulus(), volumetric);
  add_scaled(d, 2.0 * shear_modulus, deviatoric);
  add_scaled(d, 2.0 * coupling_modulus, skew);
  add_scaled(d, 2.0 * shear_modulus, couple);
  return d;
}

GeneralisedVector CosseratElasticity::stress(const GeneralisedVector& strain) const {
  return multiply(stiffness(), strain);
}

GeneralisedVector generalised_strain(const double grad_u[2][2], const double omega, const double grad_omega[2],
                                     const double l) {
  GeneralisedVector e{};
  e[xx] = grad_u[0][0];
  e[yy] = grad_u[1][1];
  e[zz] = 0.0;
  e[xy] = grad_u[0][1] - omega;  // eps_12 = d_1 u_2 - e_12 omega
  e[yx] = grad_u[1][0] + omega;  // eps_21 = d_2 u_1 - e_21 omega
  e[mx] = l * grad_omega[0];
  e[my] = l * grad_omega[1];
  return e;
}

GeneralisedVector multiply(const GeneralisedMatrix& a, const GeneralisedVector& x) {
  GeneralisedVector y{};
  for (unsigned int i = 0; i < n_generalised; ++i) {
    double s = 0.0;
    for (unsigned int j = 0; j < n_generalised; ++j) s += a[i][j] * x[j];
    y[i] = s;
  }
  return y;
}

GeneralisedMatrix multiply(const GeneralisedMatrix& a, const GeneralisedMatrix& b) {
  auto c = zero_matrix();
  for (unsigned int i = 0; i < n_generalised; ++i)
    for (unsigned int k = 0; k < n_generalised; ++k)
      if (a[i][k] != 0.0)
        for (unsigned int j = 0; j < n_generalised; ++j) c[i][j] += a[i][k] * b[k][j];
  return c;
}

double dot(const GeneralisedVector& a, const GeneralisedVector& b) {
  double s = 0.0;
  for (unsigned int i = 0; i < n_generalised; ++i) s += a[i] * b[i];
  return s;
}
}  // namespace gouge::continuum
