#include "band_width.hpp"

#include "continuum/band_width.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <sstream>
#include <stdexcept>

namespace gouge::coupling {
namespace {

constexpr double nan = std::numeric_limits<double>::quiet_NaN();
const double fwhm_per_sigma = 2 * std::sqrt(2 * std::log(2.0));  // 2.3548

struct Data {
  std::vector<double> y, u, weight;
};

// Weighted least squares of u on the basis (1, b): returns χ² (or the weighted RSS).
double two_parameter_fit(const Data& d, const std::vector<double>& b, double& c0, double& c1) {
  double s = 0, sb = 0, sbb = 0, su = 0, sbu = 0;
  for (std::size_t i = 0; i < d.y.size(); ++i) {
    const double w = d.weight[i];
    s += w;
    sb += w * b[i];
    sbb += w * b[i] * b[i];
    su += w * d.u[i];
    sbu += w * b[i] * d.u[i];
  }
  const double det = s * sbb - sb * sb;
  if (!(std::abs(det) > 1e-300)) {
    c0 = su / s;
    c1 = 0;
  } else {
    c1 = (s * sbu - sb * su) / det;
    c0 = (su - c1 * sb) / s;
  }
  double chi2 = 0;
  for (std::size_t i = 0; i < d.y.size(); ++i) {
    const double r = d.u[i] - c0 - c1 * b[i];
    chi2 += d.weight[i] * r * r;
  }
  return chi2;
}

// Variable projection: for a centre and a width the erf model is linear in u0 and A.
double erf_chi2(const Data& d, double centre, double sigma, std::vector<double>& basis, double& u0, double& amplitude) {
  for (std::size_t i = 0; i < d.y.size(); ++i) basis[i] = std::erf((d.y[i] - centre) / (std::sqrt(2.0) * sigma));
  return two_parameter_fit(d, basis, u0, amplitude);
}

// Nelder–Mead on (centre, log σ) from the best node of the grid search.
std::array<double, 2> refine(const Data& d, std::array<double, 2> start, std::array<double, 2> step,
                             std::vector<double>& basis) {
  double u0, a;
  auto f = [&](const std::array<double, 2>& x) { return erf_chi2(d, x[0], std::exp(x[1]), basis, u0, a); };
  std::array<std::array<double, 2>, 3> p = {start, start, start};
  p[1][0] += step[0];
  p[2][1] += step[1];
  std::array<double, 3> v = {f(p[0]), f(p[1]), f(p[2])};
  for (int iteration = 0; iteration < 200; ++iteration) {
    std::array<int, 3> order = {0, 1, 2};
    std::sort(order.begin(), order.end(), [&](int i, int j) { return v[i] < v[j]; });
    const int best = order[0], middle = order[1], worst = order[2];
    if (std::abs(v[worst] - v[best]) <= 1e-12 * (std::abs(v[best]) + 1e-300)) break;
    std::array<double, 2> c = {0.5 * (p[best][0] + p[middle][0]), 0.5 * (p[best][1] + p[middle][1])};
    auto along = [&](double t) {
      return std::array<double, 2>{c[0] + t * (p[worst][0] - c[0]), c[1] + t * (p[worst][1] - c[1])};
    };
    const auto reflected = along(-1);
    const double fr = f(reflected);
    if (fr < v[best]) {
      const auto expanded = along(-2);
      const double fe = f(expanded);
      if (fe < fr)
        p[worst] = expanded, v[worst] = fe;
      else
        p[worst] = reflected, v[worst] = fr;
    } else if (fr < v[middle]) {
      p[worst] = reflected, v[worst] = fr;
    } else {
      const auto contracted = along(0.5);
      const double fc = f(contracted);
      if (fc < v[worst]) {
        p[worst] = contracted, v[worst] = fc;
      } else {
        for (int k : {middle, worst}) {
          p[k] = {0.5 * (p[k][0] + p[best][0]), 0.5 * (p[k][1] + p[best][1])};
          v[k] = f(p[k]);
        }
      }
    }
  }
  const int best = static_cast<int>(std::min_element(v.begin(), v.end()) - v.begin());
  return p[best];
}

// Where the series crosses `level` first, walking from index `from` by `direction`,
// linearly interpolated; NaN if it never does.
double crossing(const std::vector<double>& y, const std::vector<double>& v, double level, std::ptrdiff_t from,
                int direction) {
  const std::ptrdiff_t n = static_cast<std::ptrdiff_t>(v.size());
  for (std::ptrdiff_t i = from; i + direction >= 0 && i + direction < n; i += direction) {
    const double a = v[static_cast<std::size_t>(i)] - level, b = v[static_cast<std::size_t>(i + direction)] - level;
    if (a == 0) return y[static_cast<std::size_t>(i)];
    if ((a < 0) != (b < 0)) {
      const double t = a / (a - b);
      return y[static_cast<std::size_t>(i)] +
             t * (y[static_cast<std::size_t>(i + direction)] - y[static_cast<std::size_t>(i)]);
    }
  }
  return nan;
}

}  // namespace

BandWidths measure_band_widths(const VelocityProfile& profile) {
  const std::size_t n_in = profile.y.size();
  if (profile.velocity.size() != n_in || (!profile.error.empty() && profile.error.size() != n_in))
    throw std::invalid_argument("measure_band_widths: y, velocity and error must have one value per bin");
  Data d;
  const bool errors_known = !profile.error.empty();
  for (std::size_t i = 0; i < n_in; ++i) {
    const bool usable = std::isfinite(profile.y[i]) && std::isfinite(profile.velocity[i]) &&
                        (!errors_known || (std::isfinite(profile.error[i]) && profile.error[i] > 0));
    if (!usable) continue;
    d.y.push_back(profile.y[i]);
    d.u.push_back(profile.velocity[i]);
    d.weight.push_back(errors_known ? 1 / (profile.error[i] * profile.error[i]) : 1.0);
  }
  const std::size_t n = d.y.size();
  if (n < 6) throw std::invalid_argument("measure_band_widths: fewer than 6 usable bins");
  for (std::size_t i = 1; i < n; ++i)
    if (!(d.y[i] > d.y[i - 1])) throw std::invalid_argument("measure_band_widths: y must ascend");

  BandWidths out;
  out.bins = static_cast<int>(n);
  out.layer_height = d.y.back() - d.y.front();
  const double h = out.layer_height, spacing = h / static_cast<double>(n - 1);

  // Uniform shear, and the erf model: a grid over (centre, σ), then Nelder–Mead.
  double a0, a1;
  double chi2_linear = two_parameter_fit(d, d.y, a0, a1);
  std::vector<double> basis(n);
  double best = std::numeric_limits<double>::infinity(), best_centre = 0, best_log_sigma = 0;
  constexpr int centres = 120, sigmas = 60;
  const double log_lo = std::log(0.25 * spacing), log_hi = std::log(2 * h);
  for (int i = 0; i < centres; ++i) {
    const double c = d.y.front() + h * (i + 0.5) / centres;
    for (int j = 0; j < sigmas; ++j) {
      const double ls = log_lo + (log_hi - log_lo) * j / (sigmas - 1);
      double u0, amp;
      const double chi2 = erf_chi2(d, c, std::exp(ls), basis, u0, amp);
      if (chi2 < best) best = chi2, best_centre = c, best_log_sigma = ls;
    }
  }
  const auto x = refine(d, {best_centre, best_log_sigma}, {h / centres, (log_hi - log_lo) / (sigmas - 1)}, basis);
  double u0, amplitude;
  double chi2_erf = erf_chi2(d, x[0], std::exp(x[1]), basis, u0, amplitude);
  out.centre = x[0];
  out.erf_sigma = std::exp(x[1]);
  out.erf_fit = fwhm_per_sigma * out.erf_sigma;
  if (!errors_known) {  // the noise estimated from the richer model
    const double variance = chi2_erf / static_cast<double>(n - 4);
    if (variance > 1e-300) {
      chi2_erf /= variance;
      chi2_linear /= variance;
    } else {  // an exact erf: infinitely better than a line unless that is exact too
      chi2_erf = 0;
      chi2_linear = chi2_linear > 1e-300 ? std::numeric_limits<double>::infinity() : 0;
    }
  }
  out.chi2_erf = chi2_erf;
  out.chi2_linear = chi2_linear;

  // The strain rate by central differences, signed so that the band's rate is positive.
  const double jump = d.u.back() - d.u.front();
  const double sign = jump >= 0 ? 1 : -1;
  std::vector<double> rate(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t a = i == 0 ? 0 : i - 1, b = i + 1 == n ? n - 1 : i + 1;
    rate[i] = sign * (d.u[b] - d.u[a]) / (d.y[b] - d.y[a]);
  }
  // The FE model's own measure (continuum/band_width.hpp), so both stages use one FWHM.
  const continuum::BandWidth half = continuum::half_maximum_width(d.y, rate);
  const double rate_max = half.peak;
  out.fwhm = half.touches_boundary || !(half.width > 0) ? nan : half.width;
  out.integral = rate_max > 0 ? std::abs(jump) / rate_max : nan;
  std::vector<double> normalised(n);
  for (std::size_t i = 0; i < n; ++i) normalised[i] = jump != 0 ? (d.u[i] - d.u.front()) / jump : nan;
  const double y10 = crossing(d.y, normalised, 0.1, 0, +1);
  const double y90 = crossing(d.y, normalised, 0.9, static_cast<std::ptrdiff_t>(n - 1), -1);
  out.interquantile = std::isfinite(y10) && std::isfinite(y90) ? y90 - y10 : nan;

  // The verdict.
  constexpr double chi2_two_dof_999 = 13.8155;  // 99.9 % point of χ² with 2 degrees of freedom
  const double improvement = chi2_linear - chi2_erf;
  std::ostringstream why;
  why.precision(3);
  if (!(improvement > chi2_two_dof_999)) {
    why << "no localisation: an erf band explains the profile no better than uniform shear (chi2 " << chi2_erf
        << " against " << chi2_linear << ", a gain below " << chi2_two_dof_999 << ")";
  } else if (!(out.erf_fit < 0.5 * h)) {
    why << "no localisation: the best erf band is " << out.erf_fit << " wide, not below half the layer (" << 0.5 * h
        << ")";
  } else {
    out.localised = true;
    why << "band of width " << out.erf_fit << " (erf fit) at y = " << out.centre << ", chi2 " << chi2_erf << " against "
        << chi2_linear << " for uniform shear";
  }
  if (!errors_known) why << "; the noise was estimated from the fit's residuals";
  out.verdict = why.str();
  return out;
}

}  // namespace gouge::coupling
