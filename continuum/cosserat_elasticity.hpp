// Linear isotropic plane-strain Cosserat (micropolar) elasticity on the
// "generalised" 7-vectors used throughout gouge_continuum.
//
// Conventions (docs/continuum.md, section "Kinematics and sign conventions"):
//   strain      eps_ij = d_i u_j - e_ij omega   (e_12 = +1, e_21 = -1)
//   curvature   kappa_i = d_i omega
//   stress      sigma_ij: i = face normal, j = force direction; div: d_i sigma_ij = 0
//   couple      m_i: couple (about z) on the face with normal i; d_i m_i + e_ij sigma_ij = 0
// The generalised strain/stress vectors are
//   E = (eps_xx, eps_yy, eps_zz, eps_xy, eps_yx, l*kappa_x, l*kappa_y)
//   S = (sig_xx, sig_yy, sig_zz, sig_xy, sig_yx, m_x/l,     m_y/l)
// so that S.E = sigma_ij eps_ij + m_i kappa_i (work conjugate) and all entries
// carry units of stress/strain. eps_zz = 0 (plane strain) in total strain, but
// its plastic part is not zero, which is why it is carried.
#pragma once

#include <array>
#include <string>

namespace gouge::continuum {
inline constexpr unsigned int n_generalised = 7;
using GeneralisedVector = std::array<double, n_generalised>;
using GeneralisedMatrix = std::array<GeneralisedVector, n_generalised>;

// Component indices into a GeneralisedVector.
enum Component : unsigned int {
  xx = 0,
  yy = 1,
  zz = 2,
  xy = 3,  // eps_xy = d_x u_y - omega ; sig_xy: face normal x, force along y
  yx = 4,  // eps_yx = d_y u_x + omega ; sig_yx: face normal y, force along x
  mx = 5,  // l kappa_x, m_x / l
  my = 6   // l kappa_y, m_y / l
};

// Elastic constants. The bending (couple-stress) modulus follows de Borst
// (1991, Eng. Comput. 8:317): m_i = B kappa_i with B = 2 G l^2, so that in the
// scaled variables m_i/l = 2 G (l kappa_i).
struct CosseratElasticity {
  double shear_modulus = 1.0;     // G
  double poisson_ratio = 0.25;    // nu, in (-1, 0.5)
  double coupling_modulus = 0.5;  // G_c >= 0 (Cosserat coupling / "rotational" modulus)
  double internal_length = 1.0;   // l > 0

  double bulk_modulus() const;     // K = 2G(1+nu) / (3(1-2nu))
  double lame_lambda() const;      // lambda = K - 2G/3
  double bending_modulus() const;  // B = 2 G l^2
  // Decay length of the boundary layers of the elastic shear layer,
  // 1/k = sqrt(B (G+G_c) / (4 G G_c)) (docs/continuum.md, Eq. (S5)).
  double boundary_layer_length() const;

  // D such that S = D E (see projectors below):
  //   D = 3K P_vol + 2G P_dev + 2G_c P_skew + 2G P_couple
  GeneralisedMatrix stiffness() const;
  GeneralisedVector stress(const GeneralisedVector& strain) const;
};

// Throws gouge::io::InputError (kind "parameter", the entry name of the
// parameter file without its section, the value and the allowed range) when a
// constant is outside its physical range.
// Largest accepted Poisson ratio (docs/continuum.md, "Stability at the extremes").
inline constexpr double max_poisson_ratio = 0.4999;
void validate(const CosseratElasticity& elasticity);

// Orthogonal projectors (Euclidean inner product on the 7-vectors) that
// diagonalise both D and the yield invariant of cosserat_plasticity.hpp.
GeneralisedMatrix projector_volumetric();  // (1/3) 1 (x) 1 on xx,yy,zz
GeneralisedMatrix projector_deviatoric();  // symmetric deviatoric: normal deviator + symmetric shear
GeneralisedMatrix projector_skew();        // skew-symmetric part of (xy, yx)
GeneralisedMatrix projector_couple();      // mx, my

// E from the displacement gradient grad_u[i][j] = d_i u_j, omega and grad omega.
GeneralisedVector generalised_strain(const double grad_u[2][2], double omega, const double grad_omega[2],
                                     double internal_length);

// Small dense helpers on the 7-vectors (kept here so that the kernels have no
// dependency beyond the standard library).
GeneralisedVector multiply(const GeneralisedMatrix& a, const GeneralisedVector& x);
GeneralisedMatrix multiply(const GeneralisedMatrix& a, const GeneralisedMatrix& b);
double dot(const GeneralisedVector& a, const GeneralisedVector& b);
}  // namespace gouge::continuum
