#include "kernel.hpp"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

namespace gouge::homogenization {
namespace {

constexpr double pi = std::numbers::pi;

// 8-point Gauss–Legendre nodes and weights on [-1, 1].
constexpr double gl_x[8] = {-0.9602898564975363, -0.7966664774136267, -0.5255324099163290, -0.1834346424956498,
                            0.1834346424956498,  0.5255324099163290,  0.7966664774136267,  0.9602898564975363};
constexpr double gl_w[8] = {0.1012285362903763, 0.2223810344533745, 0.3137066458778873, 0.3626837833783620,
                            0.3626837833783620, 0.3137066458778873, 0.2223810344533745, 0.1012285362903763};

// Part [s0, s1] of s ∈ [0, 1] where |a + s b| < c; false if none.
bool clip_segment(double ax, double ay, double bx, double by, double c, double& s0, double& s1) {
  const double bb = bx * bx + by * by, ab = ax * bx + ay * by, aa = ax * ax + ay * ay - c * c;
  if (bb <= 0) return false;
  const double disc = ab * ab - bb * aa;
  if (disc <= 0) return false;
  const double root = std::sqrt(disc);
  s0 = std::max(0.0, (-ab - root) / bb);
  s1 = std::min(1.0, (-ab + root) / bb);
  return s1 > s0;
}

}  // namespace

KernelType parse_kernel_type(const std::string& name) {
  if (name == "gaussian") return KernelType::gaussian;
  if (name == "lucy") return KernelType::lucy;
  if (name == "heaviside") return KernelType::heaviside;
  throw std::invalid_argument("unknown kernel '" + name + "' (allowed: gaussian, lucy, heaviside)");
}

const char* kernel_name(KernelType type) {
  switch (type) {
    case KernelType::gaussian:
      return "gaussian";
    case KernelType::lucy:
      return "lucy";
    case KernelType::heaviside:
      return "heaviside";
  }
  return "?";
}

Kernel::Kernel(KernelType type, double width, double gaussian_cutoff)
    : type_(type), width_(width), cutoff_multiple_(gaussian_cutoff) {
  if (!(width > 0) || !std::isfinite(width)) throw std::invalid_argument("kernel width must be positive");
  if (!(gaussian_cutoff > 0)) throw std::invalid_argument("Gaussian cutoff multiple must be positive");
  const double w = width;
  switch (type) {
    case KernelType::gaussian: {
      const double k = gaussian_cutoff;
      c2_ = c1_ = k * w;
      norm2_ = 1.0 / (2 * pi * w * w * (1 - std::exp(-0.5 * k * k)));
      norm1_ = 1.0 / (std::sqrt(2 * pi) * w * std::erf(k / std::sqrt(2.0)));
      break;
    }
    case KernelType::lucy:
      c2_ = std::sqrt(11.2) * w;
      c1_ = std::sqrt(10.5) * w;
      norm2_ = 5.0 / (pi * c2_ * c2_);
      norm1_ = 5.0 / (4.0 * c1_);
      break;
    case KernelType::heaviside:
      c2_ = 2 * w;
      c1_ = std::sqrt(3.0) * w;
      norm2_ = 1.0 / (pi * c2_ * c2_);
      norm1_ = 1.0 / (2 * c1_);
      break;
  }
}

double Kernel::shape_2d(double r2) const {
  if (r2 >= c2_ * c2_) return 0;
  switch (type_) {
    case KernelType::gaussian:
      return std::exp(-0.5 * r2 / (width_ * width_));
    case KernelType::lucy: {
      const double q = std::sqrt(r2) / c2_, m = 1 - q;
      return (1 + 3 * q) * m * m * m;
    }
    case KernelType::heaviside:
      return 1;
  }
  return 0;
}

double Kernel::value_2d(double dx, double dy) const { return norm2_ * shape_2d(dx * dx + dy * dy); }

double Kernel::segment(double ax, double ay, double bx, double by, double c, double norm, double* moment) const {
  const double bb = bx * bx + by * by;
  double s0, s1;
  if (moment) *moment = 0;
  if (!clip_segment(ax, ay, bx, by, c, s0, s1)) return 0;
  switch (type_) {
    case KernelType::heaviside:
      if (moment) *moment = norm * 0.5 * (s1 * s1 - s0 * s0);
      return norm * (s1 - s0);
    case KernelType::gaussian: {
      // |a + s b|² = d² + |b|² (s - s*)², s* the closest point, d the distance to the line.
      const double B = std::sqrt(bb), s_star = -(ax * bx + ay * by) / bb;
      const double d2 = std::max(0.0, ax * ax + ay * ay - bb * s_star * s_star);
      const double scale = B / (std::sqrt(2.0) * width_);
      const double u0 = scale * (s0 - s_star), u1 = scale * (s1 - s_star);
      const double zeroth = std::sqrt(pi) / (2 * scale) * (std::erf(u1) - std::erf(u0));
      const double factor = norm * std::exp(-0.5 * d2 / (width_ * width_));
      if (moment)  // ∫ s e^{-u²} = s* ∫ e^{-u²} + ∫ (s - s*) e^{-u²}
        *moment = factor * (s_star * zeroth + (std::exp(-u0 * u0) - std::exp(-u1 * u1)) / (2 * scale * scale));
      return factor * zeroth;
    }
    case KernelType::lucy: {
      // r(s) is smooth on each side of the closest point (linear in 1D): integrate apart.
      const double s_star = std::clamp(-(ax * bx + ay * by) / bb, s0, s1);
      double sum = 0, first = 0;
      for (const auto& [lo, hi] : {std::pair{s0, s_star}, std::pair{s_star, s1}}) {
        if (hi <= lo) continue;
        const double half = 0.5 * (hi - lo), mid = 0.5 * (hi + lo);
        double part = 0, part_first = 0;
        for (int q = 0; q < 8; ++q) {
          const double s = mid + half * gl_x[q];
          const double px = ax + s * bx, py = ay + s * by;
          const double u = std::sqrt(px * px + py * py) / c, m = 1 - u;
          const double f = gl_w[q] * (1 + 3 * u) * m * m * m;
          part += f;
          part_first += s * f;
        }
        sum += half * part;
        first += half * part_first;
      }
      if (moment) *moment = norm * first;
      return norm * sum;
    }
  }
  return 0;
}

double Kernel::line_2d(double ax, double ay, double bx, double by, double* moment) const {
  if (bx * bx + by * by < 1e-24 * (width_ * width_)) {  // degenerate segment
    const double v = value_2d(ax, ay);
    if (moment) *moment = 0.5 * v;
    return v;
  }
  return segment(ax, ay, bx, by, c2_, norm2_, moment);
}

double Kernel::line_moment_2d(double ax, double ay, double bx, double by) const {
  double moment = 0;
  line_2d(ax, ay, bx, by, &moment);
  return moment;
}

double Kernel::line_moment_1d(double a, double b) const {
  if (std::abs(b) < 1e-9 * width_) return 0.5 * value_1d(a + 0.5 * b);
  double moment = 0;
  segment(0, a, 0, b, c1_, norm1_, &moment);
  return moment;
}

double Kernel::value_1d(double y) const {
  const double a = std::abs(y);
  if (a >= c1_) return 0;
  switch (type_) {
    case KernelType::gaussian:
      return norm1_ * std::exp(-0.5 * y * y / (width_ * width_));
    case KernelType::lucy: {
      const double q = a / c1_, m = 1 - q;
      return norm1_ * (1 + 3 * q) * m * m * m;
    }
    case KernelType::heaviside:
      return norm1_;
  }
  return 0;
}

double Kernel::primitive_1d(double y) const {
  if (y <= -c1_) return 0;
  if (y >= c1_) return 1;
  switch (type_) {
    case KernelType::gaussian:
      return 0.5 + 0.5 * std::erf(y / (std::sqrt(2.0) * width_)) / std::erf(cutoff_multiple_ / std::sqrt(2.0));
    case KernelType::lucy: {
      // (5/4) ∫₀^q (1 - 6u² + 8u³ - 3u⁴) du, odd in y.
      const double q = std::abs(y) / c1_, q2 = q * q;
      const double half = 1.25 * q * (1 - 2 * q2 + 2 * q2 * q - 0.6 * q2 * q2);
      return y >= 0 ? 0.5 + half : 0.5 - half;
    }
    case KernelType::heaviside:
      return (y + c1_) / (2 * c1_);
  }
  return 0;
}

double Kernel::line_1d(double a, double b) const {
  if (std::abs(b) < 1e-9 * width_) return value_1d(a + 0.5 * b);
  return (primitive_1d(a + b) - primitive_1d(a)) / b;
}

}  // namespace gouge::homogenization
