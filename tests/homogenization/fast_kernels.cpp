// Kernels against closed forms and brute-force quadrature: normalisation, width (second
// moment), primitives, and the line integrals used for contacts.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "homogenization/kernel.hpp"

namespace gouge::homogenization {
namespace {

const KernelType all_kernels[] = {KernelType::gaussian, KernelType::lucy, KernelType::heaviside};

// ∫∫ f over [-R, R]² by the midpoint rule with n² cells.
template <class F>
double integrate_2d(F f, double R, int n) {
  const double h = 2 * R / n;
  double sum = 0;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sum += f(-R + (i + 0.5) * h, -R + (j + 0.5) * h);
  return sum * h * h;
}
template <class F>
double integrate_1d(F f, double a, double b, int n) {
  const double h = (b - a) / n;
  double sum = 0;
  for (int i = 0; i < n; ++i) sum += f(a + (i + 0.5) * h);
  return sum * h;
}

TEST(CoarseGrainKernel, NormalisedAndOfTheStatedWidth) {
  const double w = 0.8;
  for (KernelType t : all_kernels) {
    const Kernel k(t, w);
    const double R = k.support_2d() * 1.01;
    const int n = t == KernelType::heaviside ? 4000 : 800;
    EXPECT_NEAR(integrate_2d([&](double x, double y) { return k.value_2d(x, y); }, R, n), 1.0,
                t == KernelType::heaviside ? 2e-3 : 2e-5)  // brute force's error at the jumps
        << kernel_name(t);
    const double var2 = integrate_2d([&](double x, double y) { return x * x * k.value_2d(x, y); }, R, n);
    const double var1 =
        integrate_1d([&](double y) { return y * y * k.value_1d(y); }, -k.support_1d(), k.support_1d(), 200000);
    EXPECT_NEAR(integrate_1d([&](double y) { return k.value_1d(y); }, -k.support_1d(), k.support_1d(), 200000), 1.0,
                1e-8);
    if (t == KernelType::gaussian) {
      // Truncation at 3w removes 5.1 % (2D) / 2.7 % (1D) of the variance (closed form).
      const double e = std::exp(-4.5);
      EXPECT_NEAR(var2 / (w * w), 1 - 4.5 * e / (1 - e), 1e-4) << "gaussian";
      EXPECT_NEAR(var1 / (w * w),
                  1 - 6 * std::exp(-4.5) / std::sqrt(2 * std::numbers::pi) / std::erf(3 / std::sqrt(2.0)), 1e-6)
          << "gaussian";
    } else {
      EXPECT_NEAR(var2 / (w * w), 1.0, t == KernelType::heaviside ? 3e-3 : 1e-5) << kernel_name(t);
      EXPECT_NEAR(var1 / (w * w), 1.0, 1e-6) << kernel_name(t);
    }
  }
}

TEST(CoarseGrainKernel, PrimitiveIsTheIntegralOfTheProfileKernel) {
  for (KernelType t : all_kernels) {
    const Kernel k(t, 1.3);
    for (double y : {-5.0, -2.0, -0.7, 0.0, 0.4, 1.9, 3.0, 6.0}) {
      const double lo = -k.support_1d() - 1;
      EXPECT_NEAR(k.primitive_1d(y), integrate_1d([&](double s) { return k.value_1d(s); }, lo, y, 200000),
                  t == KernelType::heaviside ? 1e-5 : 1e-7)
          << kernel_name(t) << " y=" << y;
    }
  }
}

TEST(CoarseGrainKernel, LineIntegralsMatchBruteForceQuadrature) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (KernelType t : all_kernels) {
    const Kernel k(t, 1.0);
    double worst = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const double ax = u(rng), ay = u(rng), bx = u(rng), by = u(rng);
      const double exact = k.line_2d(ax, ay, bx, by);
      const double brute = integrate_1d([&](double s) { return k.value_2d(ax + s * bx, ay + s * by); }, 0, 1, 200000);
      worst = std::max(worst, std::abs(exact - brute) / k.value_2d(0, 0));
      const double exact1 = k.line_1d(ay, by);
      const double brute1 = integrate_1d([&](double s) { return k.value_1d(ay + s * by); }, 0, 1, 200000);
      EXPECT_NEAR(exact1, brute1, (t == KernelType::heaviside ? 1e-5 : 1e-7) * k.value_1d(0)) << kernel_name(t);
    }
    // Relative to the peak value. Brute force itself is good to ~1e-8 (its error at the
    // truncated Gaussian's jump) and ~1e-5 (the Heaviside's); Lucy's Gauss–Legendre error
    // is below 1e-7.
    EXPECT_LT(worst, t == KernelType::heaviside ? 2e-5 : 1e-7) << kernel_name(t);
  }
}

TEST(CoarseGrainKernel, FirstMomentsMatchBruteForceQuadrature) {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-3, 3);
  for (KernelType t : all_kernels) {
    const Kernel k(t, 1.0);
    double worst2 = 0, worst1 = 0;
    for (int trial = 0; trial < 200; ++trial) {
      const double ax = u(rng), ay = u(rng), bx = u(rng), by = u(rng);
      const double brute =
          integrate_1d([&](double s) { return s * k.value_2d(ax + s * bx, ay + s * by); }, 0, 1, 200000);
      worst2 = std::max(worst2, std::abs(k.line_moment_2d(ax, ay, bx, by) - brute) / k.value_2d(0, 0));
      const double brute1 = integrate_1d([&](double s) { return s * k.value_1d(ay + s * by); }, 0, 1, 200000);
      worst1 = std::max(worst1, std::abs(k.line_moment_1d(ay, by) - brute1) / k.value_1d(0));
    }
    EXPECT_LT(worst2, t == KernelType::heaviside ? 2e-5 : 1e-7) << kernel_name(t);
    EXPECT_LT(worst1, t == KernelType::heaviside ? 2e-5 : 1e-7) << kernel_name(t);
  }
}

TEST(CoarseGrainKernel, DegenerateSegmentIsThePointValue) {
  for (KernelType t : all_kernels) {
    const Kernel k(t, 1.0);
    EXPECT_DOUBLE_EQ(k.line_2d(0.3, -0.2, 0, 0), k.value_2d(0.3, -0.2));
    EXPECT_NEAR(k.line_1d(0.3, 1e-14), k.value_1d(0.3), 1e-12);
  }
}

TEST(CoarseGrainKernel, BadParametersAreRefused) {
  EXPECT_THROW(Kernel(KernelType::lucy, 0.0), std::invalid_argument);
  EXPECT_THROW(Kernel(KernelType::lucy, -1.0), std::invalid_argument);
  EXPECT_THROW(parse_kernel_type("cubic"), std::invalid_argument);
  EXPECT_EQ(parse_kernel_type("heaviside"), KernelType::heaviside);
}

}  // namespace
}  // namespace gouge::homogenization
