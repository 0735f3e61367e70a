#pragma once
// Coarse-graining kernels (Goldhirsch 2010; Weinhart et al. 2012, MercuryCG): a
// normalised weight φ that spreads a particle quantity over space, and its integral
// along a branch segment for contact quantities. Formulas: docs/homogenization.md.
//
// Width. For every kernel `w` is the standard deviation per direction (⟨x²⟩ = w²), so
// that kernels of the same width smooth the same amount. The support radius c follows:
//   Gaussian   φ ∝ exp(-r²/2w²), cut off at c = k w (k = cutoff multiple, default 3) and
//              renormalised so that the truncated kernel integrates to exactly 1;
//   Lucy       φ ∝ (1 + 3q)(1 - q)³, q = r/c: c = √11.2 w (2D), c = √10.5 w (1D);
//   Heaviside  φ = const inside c: c = 2 w (2D disk), c = √3 w (1D interval).
// Two forms: 2D (the grid) with ∫φ dA = 1, and 1D (profiles across the layer, the same
// family with the same w) with ∫ψ dy = 1.
//
// Line integrals Λ = ∫₀¹ φ(a + s b) ds over a segment from a to a + b (a relative to
// the field point): exact for Gaussian (erf on the part of the segment inside the
// support) and Heaviside (length inside the support); Lucy by 8-point Gauss–Legendre on
// each monotone half of the clipped segment (error below 1e-7 of the peak, tested). In 1D
// all three are exact through the kernel's primitive Ψ: Λ = (Ψ(a + b) - Ψ(a)) / b.
// The first moments ∫ s φ ds (couple stress) use the same methods (exact but for the 2D
// Lucy, which is accurate to 1e-7 of the peak).
#include <string>

namespace gouge::homogenization {

enum class KernelType { gaussian, lucy, heaviside };

KernelType parse_kernel_type(const std::string& name);  // throws std::invalid_argument
const char* kernel_name(KernelType type);

class Kernel {
 public:
  // width w > 0; gaussian_cutoff k (used by the Gaussian only) > 0.
  Kernel(KernelType type, double width, double gaussian_cutoff = 3.0);

  KernelType type() const { return type_; }
  double width() const { return width_; }
  double gaussian_cutoff() const { return cutoff_multiple_; }
  double support_2d() const { return c2_; }  // φ = 0 for r ≥ support_2d
  double support_1d() const { return c1_; }

  // 2D weight at separation (dx, dy), ∫φ dA = 1.
  double value_2d(double dx, double dy) const;
  // ∫₀¹ φ(a + s b) ds; with `moment`, also ∫₀¹ s φ(a + s b) ds there (one evaluation).
  double line_2d(double ax, double ay, double bx, double by, double* moment = nullptr) const;
  // First moment ∫₀¹ s φ(a + s b) ds (for the couple stress; same methods as line_2d).
  double line_moment_2d(double ax, double ay, double bx, double by) const;

  // 1D weight, ∫ψ dy = 1; its primitive Ψ(y) = ∫_{-∞}^y ψ (0 … 1).
  double value_1d(double y) const;
  double primitive_1d(double y) const;
  // ∫₀¹ ψ(a + s b) ds, exact.
  double line_1d(double a, double b) const;
  // ∫₀¹ s ψ(a + s b) ds: exact (Gaussian: erf and exp; Lucy: Gauss–Legendre on pieces
  // where ψ is a polynomial in s; Heaviside: closed form).
  double line_moment_1d(double a, double b) const;

 private:
  double shape_2d(double r2) const;  // unnormalised, r2 = r²
  // ∫ s^moment shape(|a + s b|) ds over the part of [0, 1] inside radius c, times norm.
  double segment(double ax, double ay, double bx, double by, double c, double norm, double* moment) const;
  KernelType type_;
  double width_, cutoff_multiple_;
  double c2_ = 0, c1_ = 0;        // support radii
  double norm2_ = 0, norm1_ = 0;  // normalisations
};

}  // namespace gouge::homogenization
