#include "coupling/calibration.hpp"

#include <ceres/ceres.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <numbers>
#include <future>
#include <sstream>
#include <thread>
#include <tuple>

#include "coupling/observation.hpp"
#include "homogenization/kernel.hpp"
#include "homogenization/fields_hdf5.hpp"
#include "io/input_error.hpp"
#include "io/run_identity.hpp"

namespace gouge::coupling {

namespace {
constexpr double nan = std::numeric_limits<double>::quiet_NaN();

std::size_t index(const Parameter p) { return static_cast<std::size_t>(p); }

std::string number(const double x) {
  std::ostringstream s;
  s.precision(4);
  s << x;
  return s.str();
}

// ---- the observation -------------------------------------------------------------

// ---- regression helpers ------------------------------------------------------------

}  // namespace

Measured york_slope(const std::vector<double>& x, const std::vector<double>& sx, const std::vector<double>& y,
                    const std::vector<double>& sy) {
  Measured out;
  out.value = nan;
  out.error = nan;
  if (x.size() < 3) return out;
  // Start from the ordinary least-squares slope.
  double mx = 0, my = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    mx += x[i];
    my += y[i];
  }
  mx /= x.size();
  my /= y.size();
  double sxy = 0, sxx = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    sxy += (x[i] - mx) * (y[i] - my);
    sxx += (x[i] - mx) * (x[i] - mx);
  }
  if (!(sxx > 0)) return out;
  double b = sxy / sxx, error = nan;
  for (int it = 0; it < 100; ++it) {
    double W = 0, xbar = 0, ybar = 0;
    std::vector<double> w(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      w[i] = 1.0 / (sy[i] * sy[i] + b * b * sx[i] * sx[i]);
      W += w[i];
      xbar += w[i] * x[i];
      ybar += w[i] * y[i];
    }
    xbar /= W;
    ybar /= W;
    double num = 0, den = 0, sum_wu = 0;
    std::vector<double> beta(x.size());
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double U = x[i] - xbar, V = y[i] - ybar;
      // β_i = W_i (U_i σy² + b V_i σx²) (York et al. 2004, Eq. 13c with ω = 1/σ², r = 0).
      beta[i] = w[i] * (U * sy[i] * sy[i] + b * V * sx[i] * sx[i]);
      num += w[i] * beta[i] * V;
      den += w[i] * beta[i] * U;
    }
    const double next = num / den;
    double xsmall = 0;
    for (std::size_t i = 0; i < x.size(); ++i) xsmall += w[i] * (xbar + beta[i]);
    xsmall /= W;
    for (std::size_t i = 0; i < x.size(); ++i) {
      const double u = xbar + beta[i] - xsmall;
      sum_wu += w[i] * u * u;
    }
    error = 1.0 / std::sqrt(sum_wu);
    const bool done = std::abs(next - b) <= 1e-12 * std::max(1.0, std::abs(b));
    b = next;
    if (done) break;
  }
  out.value = b;
  out.error = error;
  out.source = "York errors-in-variables line through the window's profile bins";
  return out;
}

ProfileShape profile_shape(const std::vector<double>& values, const std::vector<double>& chi2, const double fit_chi2,
                           const double level_above_floor) {
  ProfileShape s;
  s.lower = s.upper = s.minimum_at = s.minimum_chi2 = nan;
  std::size_t m = values.size();
  for (std::size_t k = 0; k < values.size(); ++k) {
    if (!std::isfinite(chi2[k])) {
      if (s.defect.empty()) s.defect = "the profile's refit failed at " + std::to_string(values[k]);
      continue;
    }
    if (m == values.size() || chi2[k] < chi2[m]) m = k;
  }
  if (m == values.size()) {
    s.defect = "no point of the profile could be refitted";
    return s;
  }
  s.minimum_at = values[m];
  s.minimum_chi2 = chi2[m];
  s.better_elsewhere = chi2[m] < fit_chi2 - 1;
  const double floor = std::min(chi2[m], fit_chi2), level = floor + level_above_floor;
  const auto describe = [](double x) {
    std::ostringstream o;
    o.precision(4);
    o << x;
    return o.str();
  };
  // Outward from the minimum on each side: the first point above the level is the
  // crossing; a point back below the level beyond it is a second minimum.
  for (const int side : {-1, 1}) {
    bool crossed = false;
    for (std::size_t k = m;;) {
      if (side < 0 ? k == 0 : k + 1 == values.size()) break;
      const std::size_t next = side < 0 ? k - 1 : k + 1;
      if (!std::isfinite(chi2[next])) {
        k = next;
        continue;
      }
      if (!crossed && chi2[next] > level) {
        crossed = true;
        const double t = (level - chi2[k]) / (chi2[next] - chi2[k]);
        (side < 0 ? s.lower : s.upper) = values[k] + t * (values[next] - values[k]);
        if (chi2[next] - floor > 10 * level_above_floor && s.defect.empty())
          s.defect = "the profile jumps from χ² " + describe(chi2[k]) + " to " + describe(chi2[next]) + " between " +
                     describe(values[k]) + " and " + describe(values[next]) +
                     " (a discontinuity of the model, not a curvature the points resolve)";
      } else if (crossed && chi2[next] <= level && s.defect.empty()) {
        s.defect = "the profile has a second minimum at " + describe(values[next]) + " (χ² " + describe(chi2[next]) +
                   ", within the level " + describe(level) + ")";
      }
      k = next;
    }
  }
  return s;
}

CoupleCurvature couple_curvature(const std::vector<ProfileObservation>& profiles, const double mean_radius) {
  std::vector<double> x, sx, y, sy, w;
  double weighted = 0;
  for (const ProfileObservation& o : profiles) {
    if (o.couple_stress.size() != o.y.size()) continue;  // a window read without couple stress
    for (std::size_t b = 1; b + 1 < o.y.size(); ++b) {
      if (!(std::isfinite(o.couple_stress[b]) && o.couple_stress_err[b] > 0)) continue;
      const double dy = (o.y[b + 1] - o.y[b - 1]) / mean_radius;
      x.push_back((o.spin[b + 1] - o.spin[b - 1]) / dy);
      sx.push_back(std::hypot(o.spin_err[b + 1], o.spin_err[b - 1]) / dy);
      y.push_back(o.couple_stress[b]);
      sy.push_back(o.couple_stress_err[b]);
      w.push_back(1 / (sy.back() * sy.back()));
      weighted += w.back() * y.back();
    }
  }
  CoupleCurvature c;
  if (x.empty()) {
    c.slope = c.mean = {nan, nan, "not measured: the fields files hold no couple_stress_y"};
    return c;
  }
  double total = 0;
  for (const double v : w) total += v;
  c.mean = {weighted / total, 1 / std::sqrt(total), "error-weighted mean of m_y / (p0 R0) over the profile bins"};
  c.slope = york_slope(x, sx, y, sy);
  c.slope.source = "York line of m_y / (p0 R0) against R0 ∂_y ω̇ / γ̇ (central differences of the spin)";
  return c;
}

namespace {
// The calibrated column through the bending check: its spin and couple stress observed
// at the DEM's bins (the couple stress, a kernel sum, without renormalisation and with
// the DEM's sign: compression positive, as compare treats the stresses), with the DEM's
// errors, so that both go through the same differences and weights.
CoupleCurvature model_couple_curvature(const CalibrationData& data, const ForwardResult& model) {
  if (!model.converged || model.windows.size() != data.profiles.size()) {
    CoupleCurvature none;
    none.slope = none.mean = {nan, nan, "the calibrated column did not converge"};
    return none;
  }
  std::vector<ProfileObservation> observed = data.profiles;
  for (std::size_t w = 0; w < observed.size(); ++w) {
    ProfileObservation& o = observed[w];
    const WindowProfiles& m = model.windows[w];
    o.spin = observe(m, m.spin, o);
    const std::vector<double> couple = observe(m, m.couple_stress, o, KernelNormalisation::plain);
    for (std::size_t b = 0; b < o.couple_stress.size(); ++b) o.couple_stress[b] = -couple[b] / data.mean_radius;
  }
  return couple_curvature(observed, data.mean_radius);
}
}  // namespace

namespace {
// The steady μ* and dilation rate of the model in homogeneous simple shear (the
// model's own plane-strain relation: σ_xx is free and found by the column, not assumed).
struct Plateau {
  double mu = nan, dilation_rate = nan;
};
Plateau plateau(MaterialParameters m, const CalibrationData& data) {
  m.friction_hardening = 0;
  m.residual_friction_angle = m.friction_angle;
  ForwardSettings s;
  s.height = data.initial_gap;
  s.pressure = data.pressure;
  s.strain_max = 0.3;
  s.steps = 15;
  s.cells = 4;
  s.degree = 2;
  const ForwardResult r = simulate(m, s);
  Plateau p;
  if (!r.converged || r.mu.size() < 3) return p;
  const std::size_t n = r.mu.size();
  p.mu = r.mu[n - 1];
  p.dilation_rate = (r.dilation[n - 1] - r.dilation[n - 3]) / ((r.strain[n - 1] - r.strain[n - 3]) * s.height);
  return p;
}

// Bisection of a monotonic increasing g(angle) = target over [lo, hi] degrees.
template <class G>
double invert(const G& g, const double target, double lo, double hi) {
  double glo = g(lo), ghi = g(hi);
  if (!(std::isfinite(glo) && std::isfinite(ghi)) || target < glo || target > ghi) return nan;
  for (int it = 0; it < 40 && hi - lo > 1e-6; ++it) {
    const double mid = 0.5 * (lo + hi), gm = g(mid);
    if (!std::isfinite(gm)) return nan;
    (gm < target ? lo : hi) = mid;
    (gm < target ? glo : ghi) = gm;
  }
  return 0.5 * (lo + hi);
}

// ---- the joint fit -----------------------------------------------------------------

struct Layout {
  std::vector<Parameter> free;
  std::vector<double> scale;
  MaterialParameters base;        // held values
  bool coupling_follows = false;  // G_c held at G: it follows a fitted G
  MaterialParameters material(const double* x) const {
    MaterialParameters m = base;
    for (std::size_t i = 0; i < free.size(); ++i) value_of(m, free[i]) = x[i] * scale[i];
    if (coupling_follows) m.coupling_modulus = m.shear_modulus;
    // The residual friction is a floor below the peak (the FE refuses φ_res > φ); without
    // softening it does not act, and equals φ.
    if (m.friction_hardening == 0.0 || m.residual_friction_angle > m.friction_angle)
      m.residual_friction_angle = m.friction_angle;
    return m;
  }
};

// The observation operators of the data's windows for the column's levels, built once
// per fit (their weights cost more than applying them).
using Operators = std::vector<ObservationOperator>;
// The comparison's operator (observation.hpp) from a column window to a DEM window: the
// DEM's kernel at its bins, the layers' mid-planes aligned.
ObservationOperator window_operator(const WindowProfiles& model, const ProfileObservation& o) {
  const homogenization::Kernel kernel(homogenization::parse_kernel_type(o.kernel), o.kernel_width, o.kernel_cutoff);
  const LayerMap map =
      LayerMap::aligned_mid_planes(model.reference_height, o.mid_plane - 0.5 * o.gap, o.mid_plane + 0.5 * o.gap);
  return ObservationOperator(kernel, map, model.y, o.y);
}

Operators operators_for(const CalibrationData& data, const ForwardResult& r) {
  Operators ops;
  for (std::size_t w = 0; w < data.profiles.size() && w < r.windows.size(); ++w)
    ops.push_back(window_operator(r.windows[w], data.profiles[w]));
  return ops;
}

// The data's values and errors of each residual, in the order of weighted_residuals().
std::vector<double> residual_values(const CalibrationData& data, const bool errors) {
  std::vector<double> e(errors ? data.mu.error : data.mu.value);
  for (std::size_t i = 0; i < data.dilation.strain.size(); ++i)
    if (data.dilation.strain[i] <= data.dilation_fit_to)
      e.push_back(errors ? data.dilation.error[i] : data.dilation.value[i]);
  for (const ProfileObservation& o : data.profiles)
    for (const auto* field : errors ? std::array{&o.velocity_err, &o.spin_err, &o.cosserat_err}
                                    : std::array{&o.velocity, &o.spin, &o.cosserat})
      e.insert(e.end(), field->begin(), field->end());
  return e;
}

// The model's value at each residual's datum (μ*, Δh at the data's strains, the observed
// profiles); false if the model did not reach the data's strains.
bool predictions(const CalibrationData& data, const ForwardResult& r, double* out, Operators* cache) {
  if (!r.converged) return false;
  auto at = [&](const std::vector<double>& values, const double strain) {
    const auto it = std::lower_bound(r.strain.begin(), r.strain.end(), strain);
    if (it == r.strain.begin()) return values.front() * strain / r.strain.front();  // linear from the start
    if (it == r.strain.end()) return values.back();
    const std::size_t k = it - r.strain.begin();
    const double t = (strain - r.strain[k - 1]) / (r.strain[k] - r.strain[k - 1]);
    return (1 - t) * values[k - 1] + t * values[k];
  };
  // A bin of the DEM's series is the mean of its samples over the bin: the model is
  // averaged over the same strains (16 points), not read at the bin's centre, where
  // μ*(γ) rises within a bin (the first, on the round trips' cell).
  const auto binned = [&](const std::vector<double>& values, const double strain, const double width) {
    if (!(width > 0)) return at(values, strain);
    double sum = 0;
    for (int j = 0; j < 16; ++j) sum += at(values, std::max(0.0, strain + width * ((j + 0.5) / 16 - 0.5)));
    return sum / 16;
  };
  std::size_t k = 0;
  for (const double g : data.mu.strain) out[k++] = binned(r.mu, g, data.mu.bin_width);
  for (const double g : data.dilation.strain)
    if (g <= data.dilation_fit_to) out[k++] = binned(r.dilation, g, data.dilation.bin_width);
  Operators local;
  if (!cache) cache = &local;
  if (cache->size() != data.profiles.size()) *cache = operators_for(data, r);
  for (std::size_t w = 0; w < data.profiles.size(); ++w) {
    const WindowProfiles& m = r.windows[w];
    const ObservationOperator& op = (*cache)[w];
    for (const auto* field : {&m.velocity, &m.spin, &m.cosserat_rotation})
      for (const double x : op.apply(*field, KernelNormalisation::renormalised)) out[k++] = x;
  }
  for (std::size_t i = 0; i < k; ++i)
    if (!std::isfinite(out[i])) return false;
  return true;
}

// The correlation of a profile's noise between its bins: each bin is a kernel sum over
// the same grains, so noise that is white at the grains' scale correlates between bins
// d apart as the kernel's autocorrelation ∫ψ(y)ψ(y + d)dy / ∫ψ² (the Gaussian's:
// exp(−d²/4w²), 0.37 at the bins' spacing of 2w), computed on a grid of w/50, once per
// separation (the bins are evenly spaced: n separations, not n², on every χ² evaluation).
Eigen::MatrixXd bin_correlation(const ProfileObservation& o) {
  const homogenization::Kernel kernel(homogenization::parse_kernel_type(o.kernel), o.kernel_width, o.kernel_cutoff);
  const double reach = kernel.support_1d(), dy = o.kernel_width / 50;
  std::map<double, double> at_separation;
  const auto autocorrelation = [&](const double d) {
    const auto [it, fresh] = at_separation.try_emplace(std::abs(d), 0.0);
    if (fresh) {
      double sum = 0;
      for (double y = -reach; y <= reach; y += dy) sum += kernel.value_1d(y) * kernel.value_1d(y + std::abs(d));
      it->second = sum * dy;
    }
    return it->second;
  };
  const double zero = autocorrelation(0);
  const auto n = static_cast<Eigen::Index>(o.y.size());
  Eigen::MatrixXd R(n, n);
  for (Eigen::Index i = 0; i < n; ++i)
    for (Eigen::Index j = 0; j < n; ++j)
      R(i, j) = autocorrelation(o.y[static_cast<std::size_t>(i)] - o.y[static_cast<std::size_t>(j)]) / zero;
  return R;
}

// Weighted residuals of a forward result against the data; false if the model did not
// reach the data's strains. Each residual's error is the data's and the column's
// discretisation error (CalibrationData::model_error, where given) in quadrature; each
// profile field's residuals are then whitened by the bins' correlation (r ← L⁻¹ r,
// R = L Lᵀ), so that χ² counts the bins' information once (docs/coupling.md, "Round trip").
bool weighted_residuals(const CalibrationData& data, const ForwardResult& r, double* out, Operators* cache = nullptr) {
  if (!predictions(data, r, out, cache)) return false;
  const std::vector<double> value = residual_values(data, false), sigma = residual_values(data, true);
  const bool model_error = data.model_error.size() == value.size();
  for (std::size_t i = 0; i < value.size(); ++i)
    out[i] = (out[i] - value[i]) / (model_error ? std::hypot(sigma[i], data.model_error[i]) : sigma[i]);
  std::size_t first = data.mu.strain.size();
  for (const double g : data.dilation.strain) first += g <= data.dilation_fit_to ? 1 : 0;
  for (const ProfileObservation& o : data.profiles) {
    const Eigen::LLT<Eigen::MatrixXd> llt(bin_correlation(o));
    const auto n = static_cast<Eigen::Index>(o.y.size());
    for (int field = 0; field < 3; ++field, first += o.y.size()) {
      Eigen::Map<Eigen::VectorXd> x(out + first, n);
      x = llt.matrixL().solve(Eigen::VectorXd(x));
    }
  }
  for (std::size_t i = 0; i < value.size(); ++i)
    if (!std::isfinite(out[i])) return false;
  return true;
}

std::size_t residual_count(const CalibrationData& data) {
  std::size_t n = data.mu.strain.size();
  for (const double g : data.dilation.strain) n += g <= data.dilation_fit_to ? 1 : 0;
  for (const ProfileObservation& o : data.profiles) n += 3 * o.y.size();
  return n;
}

// The column's discretisation error at `forward` for the material m, per residual in the
// data's units: Richardson's estimate 2 |f_h − f_{h/2}| from the column refined twice in
// cells and in steps (the factor 2^p/(2^p − 1) of order p = 1: the backward-Euler return
// map makes the step's error first order, and it dominates where μ*(γ) rises within one
// step). Empty where either column fails (docs/coupling.md, "Round trip").
std::vector<double> discretisation_error(const CalibrationData& data, const ForwardSettings& forward,
                                         const MaterialParameters& m) {
  ForwardSettings fine = forward;
  fine.cells *= 2;
  fine.steps *= 2;
  const std::size_t n = residual_count(data);
  std::vector<double> coarse(n), refined(n);
  if (!predictions(data, simulate(m, forward), coarse.data(), nullptr) ||
      !predictions(data, simulate(m, fine), refined.data(), nullptr))
    return {};
  for (std::size_t i = 0; i < n; ++i) coarse[i] = 2 * std::abs(coarse[i] - refined[i]);
  return coarse;
}

// The cells of the resolution rule of `gouge fe` at m (nodal spacing h/p <= l_c/2,
// l_c = min(l, 1/k): its mesh warning, as coupling/scene_check.cpp), at least `least` and
// at most `most`.
unsigned int resolving_cells(const CalibrationData& data, const MaterialParameters& m, const unsigned int degree,
                             const unsigned int least, const unsigned int most) {
  const double lc = std::min(m.internal_length, constitutive_law(m).elasticity().boundary_layer_length());
  const double need = std::ceil(2.0 * unloaded_height(m, data.initial_gap, data.pressure) / lc / degree);
  if (!(need > least)) return least;
  return std::max(least, need < most ? static_cast<unsigned int>(need) : most);
}

// χ² of one material; NaN where the column fails.
double chi2_of(const CalibrationData& data, const ForwardSettings& forward, const MaterialParameters& m) {
  std::vector<double> r(residual_count(data));
  if (!weighted_residuals(data, simulate(m, forward), r.data())) return nan;
  double chi2 = 0;
  for (const double x : r) chi2 += x * x;
  return chi2;
}

struct Residuals {
  const CalibrationData* data;
  ForwardSettings forward;
  Layout layout;
  mutable unsigned int* solves;
  mutable Operators operators;  // one fit, one thread: built at the first evaluation
  mutable std::string failure;  // the forward model's last failure, for the report
  bool operator()(double const* const* x, double* residuals) const {
    ++*solves;
    const ForwardResult r = simulate(layout.material(x[0]), forward);
    if (!r.converged) failure = r.failure;
    return weighted_residuals(*data, r, residuals, &operators);
  }
};

// The fit's cost, differentiated by central differences with the step 1e-4 max(|x|, 1)
// in the scaled parameters x = θ / scale, one-sided where a central step would leave the
// bounds. Ceres' numeric differentiation steps by 1e-4 |x| and ignores the bounds: for a
// dilatancy angle at its bound 0 (2e-25) that gave derivatives of 1e23 from rounding,
// and its step below the bound a contracting column whose velocities grow without limit
// (1e13), both read as a false null direction.
class BoundedDifferences final : public ceres::DynamicCostFunction {
 public:
  BoundedDifferences(Residuals residuals, std::vector<std::pair<double, double>> bounds, const int count)
      : f_(std::move(residuals)), bounds_(std::move(bounds)) {
    AddParameterBlock(static_cast<int>(std::max<std::size_t>(bounds_.size(), 1)));
    SetNumResiduals(count);
  }
  bool Evaluate(double const* const* x, double* residuals, double** jacobians) const override {
    if (!f_(x, residuals)) return false;
    if (!jacobians || !jacobians[0]) return true;
    const int n = parameter_block_sizes()[0], m = num_residuals();
    std::vector<double> p(x[0], x[0] + n), plus(static_cast<std::size_t>(m)), minus(static_cast<std::size_t>(m));
    const double* at = p.data();
    for (int i = 0; i < n; ++i) {
      const double h = 1e-4 * std::max(std::abs(x[0][i]), 1.0);
      const auto [lo, hi] =
          i < static_cast<int>(bounds_.size()) ? bounds_[static_cast<std::size_t>(i)] : std::pair{-HUGE_VAL, HUGE_VAL};
      double up = x[0][i] + h <= hi ? x[0][i] + h : x[0][i];
      double down = x[0][i] - h >= lo ? x[0][i] - h : x[0][i];
      // A side where the model fails (beyond a bound, or where the column has no unique
      // solution) leaves the one-sided difference of the other.
      p[i] = up;
      const bool ok_up = up != x[0][i] && f_(&at, plus.data());
      p[i] = down;
      const bool ok_down = down != x[0][i] && f_(&at, minus.data());
      p[i] = x[0][i];
      if (!ok_up && !ok_down) return false;
      if (!ok_up) {
        std::copy(residuals, residuals + m, plus.begin());
        up = x[0][i];
      }
      if (!ok_down) {
        std::copy(residuals, residuals + m, minus.begin());
        down = x[0][i];
      }
      for (int r = 0; r < m; ++r) jacobians[0][r * n + i] = (plus[r] - minus[r]) / (up - down);
    }
    return true;
  }
  const Residuals& residuals() const { return f_; }

 private:
  Residuals f_;
  std::vector<std::pair<double, double>> bounds_;  // of x, per parameter
};

struct Fit {
  bool converged = false;
  std::string message;
  std::vector<double> x;
  double chi2 = nan, chi2_initial = nan;
  unsigned int iterations = 0;
  std::vector<double> covariance;  // free × free in θ
  bool covariance_ok = false;
  Eigen::MatrixXd jacobian;  // weighted residuals by θ_i / scale_i
};

Fit fit(const CalibrationData& data, const ForwardSettings& forward, const Layout& layout,
        const std::vector<std::pair<double, double>>& bounds, const unsigned int max_iterations, unsigned int& solves,
        const bool with_covariance) {
  Fit out;
  const std::size_t n = layout.free.size(), m = residual_count(data);
  out.x.resize(n);
  for (std::size_t i = 0; i < n; ++i) out.x[i] = value_of(layout.base, layout.free[i]) / layout.scale[i];
  ceres::Problem problem;
  std::vector<std::pair<double, double>> scaled_bounds;
  for (std::size_t i = 0; i < n; ++i)
    scaled_bounds.emplace_back(bounds[i].first / layout.scale[i], bounds[i].second / layout.scale[i]);
  auto* cost =
      new BoundedDifferences(Residuals{&data, forward, layout, &solves, {}, {}}, scaled_bounds, static_cast<int>(m));
  const Residuals* functor = &cost->residuals();
  std::vector<double> x = out.x;
  if (n == 0) x.assign(1, 0.0);
  problem.AddResidualBlock(cost, nullptr, x.data());
  for (std::size_t i = 0; i < n; ++i) {
    problem.SetParameterLowerBound(x.data(), static_cast<int>(i), bounds[i].first / layout.scale[i]);
    problem.SetParameterUpperBound(x.data(), static_cast<int>(i), bounds[i].second / layout.scale[i]);
  }
  if (n == 0) problem.SetParameterBlockConstant(x.data());
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = static_cast<int>(max_iterations);
  options.logging_type = ceres::SILENT;
  options.minimizer_progress_to_stdout = false;
  options.function_tolerance = 1e-8;
  options.parameter_tolerance = 1e-8;
  ceres::Solver::Summary summary;
  if (n > 0) ceres::Solve(options, &problem, &summary);
  std::vector<double> r(m);
  double cost_now = 0;
  const bool ok = problem.Evaluate(ceres::Problem::EvaluateOptions(), &cost_now, &r, nullptr, nullptr);
  out.chi2 = ok ? 2 * cost_now : nan;
  out.chi2_initial = n > 0 ? 2 * summary.initial_cost : out.chi2;
  out.iterations = n > 0 ? static_cast<unsigned int>(summary.iterations.size()) : 0;
  out.converged = ok && (n == 0 || summary.termination_type == ceres::CONVERGENCE);
  out.message = n > 0 ? summary.message : "nothing to fit";
  if (!functor->failure.empty()) out.message += " (the column last failed: " + functor->failure + ")";
  out.x = n > 0 ? x : std::vector<double>{};
  if (!with_covariance || n == 0 || !ok) return out;
  ceres::CRSMatrix crs;
  if (!problem.Evaluate(ceres::Problem::EvaluateOptions(), nullptr, nullptr, nullptr, &crs)) return out;
  out.jacobian = Eigen::MatrixXd::Zero(crs.num_rows, crs.num_cols);
  for (int row = 0; row < crs.num_rows; ++row)
    for (int k = crs.rows[row]; k < crs.rows[row + 1]; ++k) out.jacobian(row, crs.cols[k]) = crs.values[k];
  // A forward solve that failed in a difference leaves no usable Jacobian.
  if (out.jacobian.size() == 0 || !out.jacobian.allFinite()) {
    out.jacobian.resize(0, 0);
    return out;
  }
  // Ceres' covariance only where the Jacobian has full rank (the gating in calibrate()
  // holds what makes it singular); otherwise Ceres would log its refusal.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(out.jacobian);
  const auto& sv = svd.singularValues();
  if (sv.size() == 0 || !(sv(sv.size() - 1) > 1e-8 * sv(0))) return out;
  ceres::Covariance::Options co;
  co.algorithm_type = ceres::DENSE_SVD;
  co.min_reciprocal_condition_number = 1e-17;  // of JᵀJ: below the 1e-8 of J checked above
  ceres::Covariance covariance(co);
  const std::vector<std::pair<const double*, const double*>> blocks = {{x.data(), x.data()}};
  if (covariance.Compute(blocks, &problem)) {
    std::vector<double> cx(n * n);
    covariance.GetCovarianceBlock(x.data(), x.data(), cx.data());
    out.covariance.resize(n * n);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j) out.covariance[i * n + j] = cx[i * n + j] * layout.scale[i] * layout.scale[j];
    out.covariance_ok = true;
  }
  return out;
}

struct Bound {
  double lower, upper, scale;
};

bool settings_hold(const CalibrationSettings& s, const Parameter p) {
  for (const auto& h : s.hold)
    if (h.first == p) return true;
  return false;
}
// G_c follows G unless the user holds it.
bool coupling_follows_default(const CalibrationSettings& s) { return !settings_hold(s, Parameter::coupling_modulus); }

// The least dilatancy angle the calibration uses, in degrees. Not 0: at exactly ψ = 0 the
// perfectly plastic column has a zero-stiffness mode (15 of 24 sets of ν, ℓ, φ on the
// quick cell, none at 0.01°: ForwardModelGrid in tests/coupling/physics_calibration.cpp),
// and its rate problem no unique solution (docs/coupling.md).
constexpr double minimum_dilatancy = 0.01;

// The least and the largest state parameter e − e_c at the start, over the initial
// profile's levels (e0 alone without one); NaN where the run has no void ratio.
std::pair<double, double> state_range(const CalibrationData& data, const double critical_void_ratio) {
  double least = data.initial_void_ratio - critical_void_ratio, most = least;
  for (const auto& point : data.initial_void_ratio_profile) {
    least = std::min(least, point.second - critical_void_ratio);
    most = std::max(most, point.second - critical_void_ratio);
  }
  return {least, most};
}

Bound default_bound(const Parameter p, const MaterialParameters& start, const CalibrationData& data) {
  const double G = std::max(start.shear_modulus, 1e-12);
  switch (p) {
    case Parameter::shear_modulus:
      return {G / 100, G * 100, G};
    case Parameter::poisson_ratio:
      return {0.0, 0.45, 0.1};
    case Parameter::coupling_modulus:
      return {G / 1000, G * 100, G};
    case Parameter::internal_length:
      return {0.05 * data.mean_radius, 0.25 * data.initial_gap, std::max(start.internal_length, data.mean_radius)};
    case Parameter::friction_angle:
      return {1.0, 80.0, 10.0};
    case Parameter::residual_friction_angle:
      return {0.5, 80.0, 10.0};
    case Parameter::friction_hardening:
      return {-50.0, 0.0, 0.1};
    case Parameter::dilatancy_angle:
      return {minimum_dilatancy, 45.0, 5.0};
    case Parameter::critical_void_ratio: {
      // On the DEM's side of e0 (a dense packing stays dense), up to twice its distance.
      const double e0 = data.initial_void_ratio, e_c = start.critical_void_ratio, d = e_c - e0;
      if (!std::isfinite(d) || d == 0) return {1e-3, 10.0, 0.01};
      return {std::max(1e-3, std::min(e0 + 0.1 * d, e_c + d)), std::max(e0 + 0.1 * d, e_c + d), std::abs(d) / 4};
    }
    case Parameter::dilatancy_rate: {
      // sin ψ = k_d |e0 − e_c| at the start stays below 1 (the law's own range) at every level.
      const auto [least, most] = state_range(data, start.critical_void_ratio);
      const double psi0 = std::max(std::abs(least), std::abs(most));
      const double upper = std::isfinite(psi0) && psi0 > 0 ? std::min(1e4, 0.99 / psi0) : 1e4;
      return {1e-3 * upper, upper, std::max(start.dilatancy_rate, 1e-2 * upper)};
    }
    case Parameter::strength_rate: {
      // 0 < sin φ (1 − k_μ ψ0) < 1 at the start for every φ the fit may reach (up to
      // 1.5 × its start): loose (ψ0 > 0) below 1/ψ0, dense below (1/sin φ − 1)/|ψ0|.
      const auto [least, most] = state_range(data, start.critical_void_ratio);
      const double sin_phi = std::sin(std::min(80.0, 1.5 * start.friction_angle) * std::numbers::pi / 180);
      double upper = 1e4;
      if (most > 0) upper = std::min(upper, 0.99 / most);                         // the loosest level
      if (least < 0) upper = std::min(upper, 0.99 * (1 / sin_phi - 1) / -least);  // the densest
      return {0.0, std::min(1e4, upper), std::min(1e4, upper) / 4};
    }
  }
  return {0, 0, 1};
}

// Whether a parameter belongs to a law: the constant law has no state, the
// critical-state laws no dilatancy angle, and only the softening one a state strength.
bool in_law(const Law law, const Parameter p) {
  switch (p) {
    case Parameter::dilatancy_angle:
      return law == Law::constant;
    case Parameter::critical_void_ratio:
    case Parameter::dilatancy_rate:
      return law != Law::constant;
    case Parameter::strength_rate:
      return law == Law::critical_state_softening;
    default:
      return true;
  }
}
}  // namespace

// In words, as default_bound() above computes it: keep the two together.
const char* default_bound_rule(const Parameter p) {
  switch (p) {
    case Parameter::shear_modulus:
      return "[G0/100, 100 G0], G0 the start: the probe's G, or the secant of the loading curve";
    case Parameter::poisson_ratio:
      return "[0, 0.45]";
    case Parameter::coupling_modulus:
      return "[G0/1000, 100 G0]";
    case Parameter::internal_length:
      return "[0.05 R0, H/4], R0 the mean radius, H the gap at the shear's start";
    case Parameter::friction_angle:
      return "[1, 80] degrees";
    case Parameter::residual_friction_angle:
      return "[0.5, 80] degrees";
    case Parameter::friction_hardening:
      return "[-50, 0]";
    case Parameter::dilatancy_angle:
      return "[0.01, 45] degrees (not 0: at psi = 0 the column has a zero-stiffness mode)";
    case Parameter::critical_void_ratio:
      return "from e0 + (e_c - e0)/10 to e_c + (e_c - e0), at least 0.001, e0 and e_c the DEM's: on the DEM's side "
             "of e0, up to twice its distance ([0.001, 10] where e0 = e_c or the run has no void ratio)";
    case Parameter::dilatancy_rate:
      return "[U/1000, U], U = min(1e4, 0.99 / max |e - e_c|) over e0 and the initial profile's levels (sin psi < 1 at "
             "the start)";
    case Parameter::strength_rate:
      return "[0, U], U = min(1e4, 0.99 / (e_loosest - e_c) where looser than e_c, 0.99 (1/sin(min(80, 1.5 phi0)) - 1) "
             "/ (e_c - e_densest) where denser): 0 < sin phi (1 - k_mu (e - e_c)) < 1 at the start";
  }
  return "?";
}

const char* law_name(const Law law) {
  switch (law) {
    case Law::constant:
      return "constant";
    case Law::critical_state:
      return "critical-state";
    case Law::critical_state_softening:
      return "critical-state-softening";
  }
  return "?";
}

std::optional<Law> law_named(const std::string& name) {
  for (const Law l : all_laws)
    if (name == law_name(l)) return l;
  return std::nullopt;
}

std::optional<Parameter> parameter_named(const std::string& name) {
  for (const ParameterInfo& i : parameter_table)
    if (name == i.name) return i.id;
  return std::nullopt;
}

std::vector<double> observe(const WindowProfiles& model, const std::vector<double>& field,
                            const ProfileObservation& where, const KernelNormalisation normalisation) {
  return window_operator(model, where).apply(field, normalisation);
}

CalibrationData calibration_data(const DemRun& run, const std::vector<std::string>& fields_files) {
  CalibrationData d;
  d.run_id = run.run_id;
  d.cell_length = run.cell_length;
  d.pressure = run.pressure;
  d.shear_velocity = run.shear_velocity;
  d.mean_radius = run.mean_radius;
  d.initial_gap = run.initial_gap();
  d.strain_max = run.strain.back();
  d.mu_s = run.mu_s;
  d.mu_s_err = run.mu_s_err;
  d.probe = run.probe;
  constexpr double bin = 0.02;
  d.mu = bin_curve(run.strain, run.mu, bin, d.strain_max, run.critical_state_start_strain);
  std::vector<double> dh(run.gap.size());
  for (std::size_t i = 0; i < dh.size(); ++i) dh[i] = run.gap[i] - run.gap.front();
  d.dilation = bin_curve(run.strain, dh, bin, d.strain_max, run.critical_state_start_strain);
  if (d.mu.strain.size() < 5)
    throw io::InputError("file", "RUN.h5", run.path.string(), "a shear stage of at least 5 bins of strain 0.02");
  // The model's dilatancy is constant (β = sin ψ); a dense DEM packing dilates and then
  // stops, a loose one compacts and stops: the fit takes the whole h(γ) and finds the
  // constant ψ that fits it best; the transient it cannot follow shows in its residuals
  // (docs/coupling.md, "What the model cannot follow").
  d.dilation_fit_to = d.strain_max;
  d.critical_state_from = run.critical_state_start_strain;
  if (run.void_ratio.size() == run.strain.size()) {
    d.initial_void_ratio = run.void_ratio.front();
    // Over the second half of the shear (or from the critical state's start, if later): a
    // loose packing's void ratio still creeps down after μ* has become stationary.
    const double from = std::max(run.critical_state_start_strain, 0.5 * d.strain_max);
    std::vector<double> steady;
    for (std::size_t i = 0; i < run.strain.size(); ++i)
      if (run.strain[i] >= from) steady.push_back(run.void_ratio[i]);
    if (steady.size() >= 2) {
      double mean = 0;
      for (const double e : steady) mean += e;
      d.critical_void_ratio = mean / static_cast<double>(steady.size());
      d.critical_void_ratio_err = stationary_noise(steady).error_of_mean(static_cast<double>(steady.size()));
    }
  }
  for (const std::string& path : fields_files) {
    homogenization::FieldsFile f;
    try {
      f = homogenization::read_fields_file(path);
    } catch (const std::exception& e) {
      throw io::InputError("FIELDS.h5 " + path + ": " + e.what());
    }
    io::require_same_run({"RUN.h5", run.path.string(), run.run_id}, {"FIELDS.h5", path, f.run_id}, true);
    using homogenization::Field;
    homogenization::require_fields(
        f, {Field::velocity_x, Field::spin, Field::cosserat_rotation, Field::stress_antisymmetric}, path,
        "gouge calibrate");
    if (std::abs(f.grid.length - run.cell_length) > 1e-9 * run.cell_length)
      throw io::InputError("file", "FIELDS.h5", path,
                           "fields of the run's cell (L = " + number(run.cell_length) +
                               ", this file has L = " + number(f.grid.length) + ")");
    if (!f.has_profile_noise)
      throw io::InputError("file", "FIELDS.h5", path,
                           "fields with measured noise (/profile_error): run `gouge cg` with --bootstrap > 0 over "
                           "at least 2 snapshots");
    ProfileObservation o;
    o.strain_from = f.window.front().shear_strain;
    o.strain_to = f.window.back().shear_strain;
    if (!(o.strain_to > o.strain_from))
      throw io::InputError("file", "FIELDS.h5", path, "a window of the shear stage over a range of strain");
    o.mid_plane = run.mid_plane(o.strain_from, o.strain_to);
    o.gap = run.mean_gap(o.strain_from, o.strain_to);
    o.kernel = f.kernel;
    o.kernel_width = f.width;
    o.kernel_cutoff = f.gaussian_cutoff;
    const double rate = 2 * run.shear_velocity / o.gap;
    // The couple stress is optional (the bending check only): a file without it is used.
    const bool couple = f.fields.test(static_cast<std::size_t>(Field::couple_stress_y));
    const auto& mean = f.profile_mean;
    const auto& err = f.profile_noise.standard_error;
    const auto field = [](const homogenization::Fields& fs, Field which) -> const std::vector<double>& {
      return fs[static_cast<std::size_t>(which)];
    };
    // Bins two kernel widths apart are nearly independent; closer ones would count the
    // same grains twice in χ².
    double last = -std::numeric_limits<double>::infinity();
    const double bottom = o.mid_plane - 0.5 * o.gap, top_y = o.mid_plane + 0.5 * o.gap;
    for (std::size_t b = 0; b < f.profile_y.size(); ++b) {
      const double y = f.profile_y[b];
      if (y < bottom || y > top_y || y - last < 2 * f.width) continue;
      const double v = field(mean, Field::velocity_x)[b], ve = field(err, Field::velocity_x)[b];
      const double s = field(mean, Field::spin)[b], se = field(err, Field::spin)[b];
      const double c = field(mean, Field::cosserat_rotation)[b], ce = field(err, Field::cosserat_rotation)[b];
      const double k = field(mean, Field::stress_antisymmetric)[b], ke = field(err, Field::stress_antisymmetric)[b];
      const double m = couple ? field(mean, Field::couple_stress_y)[b] : nan;
      const double me = couple ? field(err, Field::couple_stress_y)[b] : nan;
      if (!(std::isfinite(v) && std::isfinite(s) && std::isfinite(c) && ve > 0 && se > 0 && ce > 0)) continue;
      last = y;
      o.y.push_back(y);
      o.velocity.push_back(v / run.shear_velocity);
      o.velocity_err.push_back(ve / run.shear_velocity);
      o.spin.push_back(s / rate);
      o.spin_err.push_back(se / rate);
      o.cosserat.push_back(c / rate);
      o.cosserat_err.push_back(ce / rate);
      o.skew_stress.push_back(std::isfinite(k) ? k / run.pressure : nan);
      o.skew_stress_err.push_back(std::isfinite(ke) ? ke / run.pressure : nan);
      o.couple_stress.push_back(std::isfinite(m) ? m / (run.pressure * run.mean_radius) : nan);
      o.couple_stress_err.push_back(std::isfinite(me) ? me / (run.pressure * run.mean_radius) : nan);
    }
    if (o.y.size() < 6)
      throw io::InputError("file", "FIELDS.h5", path, "a profile with at least 6 bins with errors inside the layer");
    d.profiles.push_back(std::move(o));
  }
  return d;
}

ForwardSettings forward_settings(const CalibrationData& data, const CalibrationSettings& settings) {
  ForwardSettings s;
  s.height = data.initial_gap;
  s.pressure = data.pressure;
  s.strain_max = data.strain_max;
  s.steps =
      settings.steps > 0 ? settings.steps : std::max(10u, static_cast<unsigned int>(std::ceil(data.strain_max / 0.04)));
  s.cells = settings.cells;
  s.degree = settings.degree;
  s.rotation_fixed = settings.plate_rotation != "free";
  if (std::isfinite(data.initial_void_ratio)) s.initial_void_ratio = data.initial_void_ratio;
  s.initial_void_ratio_profile = data.initial_void_ratio_profile;
  for (const ProfileObservation& o : data.profiles) s.windows.push_back({o.strain_from, o.strain_to});
  return s;
}

namespace {
// k_d from the DEM's void ratio, e = (1 + e0)(1 + Δh/h0) − 1 on the bins of h(γ): the
// weighted slope of ln |e − e_c| against γ over the bins where |e − e_c| exceeds three of
// its errors (the bin's and e_c's), slope = −(1 + e_c) k_d. NaN with fewer than 3 such bins.
Measured state_decay(const CalibrationData& d) {
  std::vector<double> x, sx, y, sy;
  const double e_c = d.critical_void_ratio;
  for (std::size_t i = 0; i < d.dilation.strain.size(); ++i) {
    const double e = (1 + d.initial_void_ratio) * (1 + d.dilation.value[i] / d.initial_gap) - 1;
    const double err =
        std::hypot((1 + d.initial_void_ratio) * d.dilation.error[i] / d.initial_gap, d.critical_void_ratio_err);
    const double psi = std::abs(e - e_c);
    if (!(psi > 3 * err) || d.dilation.strain[i] < 0.02) continue;
    x.push_back(d.dilation.strain[i]);
    sx.push_back(0.0);
    y.push_back(std::log(psi));
    sy.push_back(err / psi);
  }
  const Measured slope = york_slope(x, sx, y, sy);
  if (!(slope.value < 0))
    return {nan, nan, "no decay of |e − e_c| resolved in the DEM's void ratio (fewer than 3 bins 3σ from e_c)"};
  return {-slope.value / (1 + e_c), slope.error / (1 + e_c),
          "−(slope of ln |e − e_c| against γ) / (1 + e_c), bins where |e − e_c| > 3σ"};
}

DirectEstimates direct_estimates(const CalibrationData& d, MaterialParameters& start) {
  DirectEstimates e;
  auto unmeasured = [](const std::string& why) { return Measured{nan, nan, why}; };
  if (d.probe) {
    e.shear_modulus = {d.probe->shear_modulus, d.probe->shear_modulus_err, "elastic probe of the DEM run (/probe)"};
    e.poisson_ratio = {d.probe->poisson_ratio, d.probe->poisson_ratio_err, "elastic probe: ν = (M − 2G)/(2(M − G))"};
  } else {
    e.shear_modulus = unmeasured("no elastic probe in the run (Protocol/Elastic probe = true measures it)");
    e.poisson_ratio = unmeasured("no elastic probe in the run");
  }
  // Peak and residual of μ*(γ): the largest bin, and the run's critical-state mean.
  const auto peak = std::max_element(d.mu.value.begin(), d.mu.value.end()) - d.mu.value.begin();
  e.peak_mu = {d.mu.value[peak], d.mu.error[peak], "largest bin (Δγ = 0.02) of μ*(γ)"};
  e.peak_strain = {d.mu.strain[peak], 0.01, "strain of that bin (± half a bin)"};
  e.residual_mu = {d.mu_s, d.mu_s_err, "critical-state mean μ_s of the run (/summary)"};
  // Dilation rate of the critical state: the weighted least-squares slope of h(γ)/h0
  // over the bins from the start of the critical state.
  // York's line without x errors is the weighted least-squares slope (tested).
  std::vector<double> gx, gsx, gy, gsy;
  for (std::size_t i = 0; i < d.dilation.strain.size(); ++i) {
    if (d.dilation.strain[i] < d.critical_state_from) continue;
    gx.push_back(d.dilation.strain[i]);
    gsx.push_back(0.0);
    gy.push_back(d.dilation.value[i] / d.initial_gap);
    gsy.push_back(d.dilation.error[i] / d.initial_gap);
  }
  const Measured slope = york_slope(gx, gsx, gy, gsy);
  const double best = std::isfinite(slope.value) ? slope.value : 0.0, best_err = slope.error;
  e.dilation_rate = {best, best_err, "weighted slope of h(γ)/h0 over the critical state (bins from its start)"};

  // Through the model's own relation: the column in homogeneous simple shear.
  MaterialParameters m = start;
  if (d.probe) {
    m.shear_modulus = d.probe->shear_modulus;
    m.poisson_ratio = d.probe->poisson_ratio;
  }
  auto mu_of = [&](const double angle, const double dilatancy) {
    MaterialParameters t = m;
    t.friction_angle = angle;
    t.dilatancy_angle = std::min(dilatancy, angle);
    return plateau(t, d).mu;
  };
  auto dilation_of = [&](const double dilatancy) {
    MaterialParameters t = m;
    t.friction_angle = std::max(m.friction_angle, dilatancy);
    t.dilatancy_angle = dilatancy;
    return plateau(t, d).dilation_rate;
  };
  const double psi = best > 0 ? invert(dilation_of, best, minimum_dilatancy, 45.0) : minimum_dilatancy;
  e.dilatancy_angle = {std::isfinite(psi) ? psi : minimum_dilatancy, nan,
                       "ψ whose homogeneous column dilates at that rate"};
  if (best <= 0)
    e.dilatancy_angle.source = "the critical state does not dilate: ψ = 0.01°, the calibration's lower bound";
  if (std::isfinite(psi) && std::isfinite(best_err) && best > 0) {
    const double h = 0.5, up = dilation_of(psi + h), down = dilation_of(std::max(minimum_dilatancy, psi - h));
    const double slope = (up - down) / (psi + h - std::max(minimum_dilatancy, psi - h));
    if (slope > 0) e.dilatancy_angle.error = best_err / slope;
  }
  auto angle_for = [&](const Measured& mu, const double dilatancy, const char* what) {
    const double a = invert([&](double x) { return mu_of(x, dilatancy); }, mu.value, 1.0, 80.0);
    Measured out{a, nan, std::string("φ whose homogeneous column's steady μ* equals the ") + what};
    if (std::isfinite(a)) {
      const double h = 0.5, slope = (mu_of(a + h, dilatancy) - mu_of(a - h, dilatancy)) / (2 * h);
      if (slope > 0) out.error = mu.error / slope;
    }
    return out;
  };
  e.friction_angle = angle_for(e.peak_mu, e.dilatancy_angle.value, "DEM's peak μ*");
  // At the least ψ rather than 0: at ψ = 0 the perfectly plastic column's tangent is
  // singular (its rate problem is not unique) and the column refuses it.
  e.residual_friction_angle =
      angle_for(e.residual_mu, minimum_dilatancy, "DEM's μ_s (the least dilatancy: the DEM has stopped dilating)");
  // Softening: from the peak to the first bin back at μ_s (γ_p ≈ γ after the peak).
  e.friction_hardening = {0.0, nan, "no peak above μ_s: no softening"};
  if (e.peak_mu.value - e.residual_mu.value > 2 * std::hypot(e.peak_mu.error, e.residual_mu.error)) {
    for (std::size_t i = peak + 1; i < d.mu.value.size(); ++i)
      if (d.mu.value[i] <= e.residual_mu.value) {
        const double dg = d.mu.strain[i] - d.mu.strain[peak];
        const double sp = std::sin(e.friction_angle.value * std::numbers::pi / 180);
        const double sr = std::sin(e.residual_friction_angle.value * std::numbers::pi / 180);
        e.friction_hardening = {(sr - sp) / dg, nan,
                                "(sin φ_res − sin φ) over the strain from the peak back to μ_s (γ_p ≈ γ)"};
        break;
      }
  }
  // G_c: skew stress against the Cosserat rotation per unit strain, both noisy.
  std::vector<double> x, sx, y, sy;
  for (const ProfileObservation& o : d.profiles)
    for (std::size_t b = 0; b < o.y.size(); ++b)
      if (std::isfinite(o.skew_stress[b]) && o.skew_stress_err[b] > 0) {
        x.push_back(o.cosserat[b]);
        sx.push_back(o.cosserat_err[b]);
        y.push_back(o.skew_stress[b]);
        sy.push_back(o.skew_stress_err[b]);
      }
  e.skew_slope = york_slope(x, sx, y, sy);
  const CoupleCurvature bending = couple_curvature(d.profiles, d.mean_radius);
  e.couple_slope = bending.slope;
  e.couple_stress = bending.mean;
  // The critical state's void ratio, and the state dilatancy from the decay of the DEM's
  // state parameter, ψ_s ∝ exp(−(1 + e_c) k_d γ) (γ_p ≈ γ past the elastic rise).
  e.initial_void_ratio = {d.initial_void_ratio, nan, "void ratio of the DEM at the start of the shear"};
  e.critical_void_ratio = {d.critical_void_ratio, d.critical_void_ratio_err,
                           "mean void ratio of the DEM over the second half of the shear (error: correlated series)"};
  e.dilatancy_rate = unmeasured("the run has no void-ratio series");
  if (std::isfinite(d.critical_void_ratio)) {
    start.critical_void_ratio = d.critical_void_ratio;
    e.dilatancy_rate = state_decay(d);
    if (!std::isfinite(e.dilatancy_rate.value))  // the transient within a few bins: from its length
      e.dilatancy_rate = {std::log(20.0) / ((1 + d.critical_void_ratio) * std::max(d.critical_state_from, 0.05)), nan,
                          e.dilatancy_rate.source +
                              "; k_d = ln 20 / ((1 + e_c) γ_cs) instead, the transient down "
                              "to 5 % where the run's critical state starts"};
    if (std::isfinite(e.dilatancy_rate.value)) start.dilatancy_rate = e.dilatancy_rate.value;
  }
  // The starting point of the joint fit: the direct estimates where they exist.
  if (d.probe) {
    start.shear_modulus = d.probe->shear_modulus;
    start.poisson_ratio = std::clamp(d.probe->poisson_ratio, 0.0, 0.45);
  }
  if (std::isfinite(e.friction_angle.value)) start.friction_angle = e.friction_angle.value;
  if (std::isfinite(e.residual_friction_angle.value)) start.residual_friction_angle = e.residual_friction_angle.value;
  start.friction_hardening = std::clamp(e.friction_hardening.value, -50.0, 0.0);
  start.dilatancy_angle = std::clamp(e.dilatancy_angle.value, 0.0, start.friction_angle);
  return e;
}

// The secant stiffness of μ*(γ) before the peak, as the start for G without a probe.
double secant_shear_modulus(const CalibrationData& d) {
  for (std::size_t i = 0; i < d.mu.strain.size(); ++i)
    if (d.mu.value[i] > 0.5 * d.mu_s && d.mu.strain[i] > 0) return d.mu.value[i] * d.pressure / d.mu.strain[i];
  return 100 * d.pressure;
}
}  // namespace

namespace {

// calibrate()'s phases, in order (as compare()'s Comparison), over what they share: the
// data, the settings of one law, the start and its held values, the bounds, the column,
// and the fit one phase hands the next (docs/coupling.md, "Stages").
struct Calibration {
  CalibrationSettings settings;
  CalibrationData data;  // the data and, once estimated, the column's discretisation error
  CalibrationResult result;
  MaterialParameters start;  // the fit's start; a held parameter's stated value
  std::array<bool, parameter_count> held{};
  std::array<std::string, parameter_count> why{};  // each held parameter's reason
  std::array<Bound, parameter_count> bound{};
  ForwardSettings forward;
  bool softening = false;         // plastic-strain softening is fitted (the data show a peak)
  bool coupling_follows = false;  // G_c follows G
  Layout layout;
  Fit best;

  Calibration(const CalibrationData& measured, const CalibrationSettings& s);
  void say(const std::string& line) const {
    if (settings.progress) settings.progress(line);
  }
  void hold(const Parameter p, std::string reason) {
    held[index(p)] = true;
    why[index(p)] = std::move(reason);
  }

  // The phases of fit_law(), in order.
  void estimate_directly();
  void hold_the_elastic_moduli();
  void hold_what_the_law_lacks();
  void bound_the_parameters();
  void refuse_an_unsolvable_state();
  void choose_the_plate_rotation_and_the_length();
  void fit_and_hold_the_unidentified();
  void refine_the_column();
  void adopt();
  // The profile likelihoods, once the law is fitted (calibrate_laws: for the chosen law).
  void profile_likelihoods();
  void profile_likelihood(Parameter p);

  void fit_law() {
    estimate_directly();
    hold_the_elastic_moduli();
    hold_what_the_law_lacks();
    bound_the_parameters();
    forward = forward_settings(data, settings);
    result.residual_count = residual_count(data);
    refuse_an_unsolvable_state();
    choose_the_plate_rotation_and_the_length();
    fit_and_hold_the_unidentified();
    refine_the_column();
    adopt();
  }
  void say_done() const {
    say("done: χ² " + number(result.chi2) + " over " + std::to_string(result.residual_count) + " residuals, " +
        std::to_string(result.forward_solves) + " forward solves");
  }

  // Helpers of the phases.
  double scanned_length(int k) const;
  std::pair<double, double> scan_length(const ForwardSettings& f);
  Layout layout_of(const MaterialParameters& base, const std::array<bool, parameter_count>& h) const;
  std::vector<std::pair<double, double>> bounds_of(const Layout& l) const;
  Fit fit_from(const Layout& l, const unsigned int iterations, const bool with_covariance) {
    return fit(data, forward, l, bounds_of(l), iterations, result.forward_solves, with_covariance);
  }
  void record_identifiability();
  void record_parameters();
  void note_the_held_sensitivity();
};

Calibration::Calibration(const CalibrationData& measured, const CalibrationSettings& s) : settings(s), data(measured) {
  data.model_error.clear();
  coupling_follows = coupling_follows_default(settings);
}

void Calibration::estimate_directly() {
  start.shear_modulus = secant_shear_modulus(data);
  start.coupling_modulus = start.shear_modulus;
  start.internal_length = data.mean_radius;
  result.direct = direct_estimates(data, start);
  start.coupling_modulus = start.shear_modulus;  // G_c = G keeps the slip mode stable with a1 > a2
  say("direct estimates done; joint fit with the column in the loop");
}

// G: the probe's small-strain modulus, the secant of the loading curve, or fitted
// (docs/coupling.md, "Which G"); ν is the probe's wherever there is one; G_c = G.
void Calibration::hold_the_elastic_moduli() {
  result.shear_modulus_source =
      settings.shear_modulus == "probe" && !data.probe ? std::string("free") : settings.shear_modulus;
  if (data.probe) hold(Parameter::poisson_ratio, "held at the elastic probe's value");
  if (result.shear_modulus_source == "probe") {
    hold(Parameter::shear_modulus, "held at the elastic probe's value");
  } else if (result.shear_modulus_source == "secant") {
    start.shear_modulus = secant_shear_modulus(data);
    hold(Parameter::shear_modulus,
         "held at the secant of the loading curve, mu* p0 / gamma where mu* first "
         "passes mu_s / 2");
  } else if (result.shear_modulus_source != "free") {
    throw std::invalid_argument("calibrate: shear modulus source '" + settings.shear_modulus +
                                "': one of probe, secant, free");
  }
  hold(Parameter::coupling_modulus,
       "held at G_c = G (the data hold no elastic skew response; G_c >= G keeps the slip mode stable with a1 > a2)");
}

// The law (docs/coupling.md, "Which law"): a parameter the law does not have is held, and
// the softening law's peak comes from the state, not from the plastic strain; softening
// where the data show a peak; the length where a profile sees it; the user's holds.
void Calibration::hold_what_the_law_lacks() {
  result.law = settings.law;
  const bool state_law = settings.law != Law::constant;
  if (state_law && !std::isfinite(data.critical_void_ratio))
    throw io::InputError("option", "--law", law_name(settings.law),
                         "a law the run can carry: the critical-state laws need the DEM's void ratio over its "
                         "critical state (/timeseries/void_ratio), which this run does not have");
  start.critical_state = state_law;
  for (const ParameterInfo& i : parameter_table)
    if (!in_law(settings.law, i.id))
      hold(i.id, std::string("held: not a parameter of the ") + law_name(settings.law) + " law");
  // e_c is fitted from the DEM's (its start): the model's e follows the plastic volume
  // change, the DEM's the gap, and the two differ by the elastic lateral strain that the
  // confined layer stores in the transient (0.014 of 0.04 in the round trip's truth,
  // tests/coupling/physics_law_choice.cpp; docs/coupling.md, "Which law").
  if (state_law) start.dilatancy_angle = 0;
  if (!in_law(settings.law, Parameter::strength_rate)) start.strength_rate = 0;
  softening = settings.law != Law::critical_state_softening && result.direct.friction_hardening.value < 0.0;
  if (settings.law == Law::critical_state_softening) {
    hold(Parameter::friction_hardening, "held at 0: in this law the state strength carries the peak and its softening");
    hold(Parameter::residual_friction_angle, "no plastic-strain softening: equal to the friction angle");
    start.friction_hardening = 0;
  } else if (!softening) {
    hold(Parameter::friction_hardening,
         "held at 0: the data show no peak above μ_s (peak − μ_s below 2σ), so no softening");
    hold(Parameter::residual_friction_angle, "no softening: equal to the friction angle");
    start.friction_hardening = 0;
  } else {
    start.residual_friction_angle = std::min(start.residual_friction_angle, start.friction_angle - 0.5);
  }
  if (data.profiles.empty())
    hold(Parameter::internal_length, "held at the mean radius (no profiles given: nothing sees the length)");
  for (const auto& [p, v] : settings.hold) {
    hold(p, "held by the user (--hold)");
    value_of(start, p) = v;
  }
}

// The default bounds and the user's; bounds that exclude what the data say directly (by
// more than 3σ), an empty range, or a held value outside its range are refused before any
// fit; a free start is moved into its range.
void Calibration::bound_the_parameters() {
  for (const ParameterInfo& i : parameter_table) bound[index(i.id)] = default_bound(i.id, start, data);
  for (const auto& [p, b] : settings.bounds) {
    bound[index(p)].lower = b.first;
    bound[index(p)].upper = b.second;
  }
  for (const auto& [p, b] : settings.bounds) {
    if (!info(p).direct) continue;
    const Measured& e = result.direct.*info(p).direct;
    if (!std::isfinite(e.value) || !std::isfinite(e.error)) continue;
    if (e.value + 3 * e.error < b.first || e.value - 3 * e.error > b.second)
      throw io::InputError("option", std::string("bounds of ") + info(p).name, number(b.first) + ":" + number(b.second),
                           "a range that admits the direct estimate " + number(e.value) + " ± " + number(e.error) +
                               " within 3σ (these bounds exclude every solution the data allow)");
  }
  for (const ParameterInfo& i : parameter_table) {
    if (!in_law(settings.law, i.id)) continue;  // held at a value the law does not read
    const double v = value_of(start, i.id);
    const Bound& b = bound[index(i.id)];
    if (!(b.lower < b.upper))
      throw io::InputError("option", std::string("bounds of ") + i.name, number(b.lower) + ":" + number(b.upper),
                           "a lower bound below the upper one");
    if (held[index(i.id)] && (v < b.lower || v > b.upper))
      throw io::InputError("option", std::string("held ") + i.name, number(v),
                           "a value within its bounds " + number(b.lower) + ":" + number(b.upper));
    if (!held[index(i.id)]) value_of(start, i.id) = std::clamp(v, b.lower, b.upper);
  }
}

// The internal lengths of the scan (scan_length, and the state laws' start check): 7 on
// a log grid from a quarter radius (below it a softening column localises into one
// element) to the bound.
double Calibration::scanned_length(const int k) const {
  const Bound& b = bound[index(Parameter::internal_length)];
  const double lo = std::max(b.lower, 0.25 * data.mean_radius);
  return lo * std::pow(b.upper / lo, k / 6.0);
}

// A loose packing's compaction unloads the confined σ_xx and σ_zz faster than the state
// hardens it: the column's tangent is singular from the first plastic step, for every k_d
// and k_μ the law allows (docs/continuum.md, section 4b). Said here, once: the law is
// refused when the column fails at the start for every length of the scan.
void Calibration::refuse_an_unsolvable_state() {
  if (settings.law == Law::constant) return;
  const auto solvable = [&](ForwardResult& last) {
    for (int k = -1; k < 7; ++k) {
      MaterialParameters m = start;
      if (k >= 0) m.internal_length = scanned_length(k);
      if (coupling_follows) m.coupling_modulus = m.shear_modulus;
      ++result.forward_solves;
      last = simulate(m, forward);
      if (last.converged) return true;
      if (held[index(Parameter::internal_length)]) break;
    }
    return false;
  };
  ForwardResult first;
  result.initial_profile_used = !forward.initial_void_ratio_profile.empty();
  bool ok = solvable(first);
  if (!ok && result.initial_profile_used) {
    // The profile's levels yield one after another; where that leaves the column without a
    // unique rate (a zero-stiffness mode) the law is fitted from e0 everywhere instead, and
    // the result says so.
    result.initial_state_note =
        "uniform e0: the column from the packing's profile failed at the start (" + first.failure + ")";
    say(result.initial_state_note);
    data.initial_void_ratio_profile.clear();
    forward.initial_void_ratio_profile.clear();
    result.initial_profile_used = false;
    ok = solvable(first);
  }
  if (!ok)
    throw io::InputError("option", "--law", law_name(settings.law),
                         "a law the column can solve from this run's state (e0 − e_c = " +
                             number(data.initial_void_ratio - data.critical_void_ratio) +
                             ") for some internal length of the scan: " + first.failure +
                             (state_range(data, data.critical_void_ratio).second > 0
                                  ? "; a loose packing's compaction (here at e0 or at a level of the initial "
                                    "profile) unloads the confined layer faster than the state hardens it "
                                    "(docs/continuum.md, section 4b)"
                                  : ""));
}

// χ² need not have one minimum in the length (the boundary layers and the band trade
// against each other): the fit starts from the best of a log scan over its range.
std::pair<double, double> Calibration::scan_length(const ForwardSettings& f) {
  double best_chi2 = std::numeric_limits<double>::infinity(), best_length = start.internal_length;
  if (held[index(Parameter::internal_length)]) return std::pair{best_length, chi2_of(data, f, start)};
  for (int k = 0; k < 7; ++k) {
    MaterialParameters m = start;
    m.internal_length = scanned_length(k);
    if (coupling_follows) m.coupling_modulus = m.shear_modulus;
    ++result.forward_solves;
    const double chi2 = chi2_of(data, f, m);
    if (chi2 < best_chi2) best_chi2 = chi2, best_length = m.internal_length;
  }
  return std::pair{best_length, best_chi2};
}

Layout Calibration::layout_of(const MaterialParameters& base, const std::array<bool, parameter_count>& h) const {
  Layout l;
  l.base = base;
  l.coupling_follows = coupling_follows && h[index(Parameter::coupling_modulus)];
  for (const ParameterInfo& i : parameter_table)
    if (!h[index(i.id)]) {
      l.free.push_back(i.id);
      l.scale.push_back(bound[index(i.id)].scale);
    }
  return l;
}

std::vector<std::pair<double, double>> Calibration::bounds_of(const Layout& l) const {
  std::vector<std::pair<double, double>> b;
  for (const Parameter p : l.free) b.emplace_back(bound[index(p)].lower, bound[index(p)].upper);
  return b;
}

// The plates' rotation condition, where the data choose it: a fit from each one's own
// length scan, the lower χ² wins (both have the same parameters: ΔAIC = Δχ²). Otherwise
// the length's start is its scan's best.
void Calibration::choose_the_plate_rotation_and_the_length() {
  result.chi2_rotation_fixed = result.chi2_rotation_free = nan;
  if (settings.plate_rotation == "auto" && !data.profiles.empty()) {
    double best_chi2 = std::numeric_limits<double>::infinity();
    double best_length = start.internal_length;
    for (const bool fixed : {true, false}) {
      ForwardSettings f = forward;
      f.rotation_fixed = fixed;
      MaterialParameters m = start;
      m.internal_length = scan_length(f).first;
      const Layout l = layout_of(m, held);
      const double chi2 =
          fit(data, f, l, bounds_of(l), std::min(15u, settings.max_iterations), result.forward_solves, false).chi2;
      (fixed ? result.chi2_rotation_fixed : result.chi2_rotation_free) = chi2;
      if (chi2 < best_chi2) {
        best_chi2 = chi2;
        best_length = m.internal_length;
        forward.rotation_fixed = fixed;
      }
    }
    start.internal_length = best_length;
    say("plates' rotation: " + std::string(forward.rotation_fixed ? "fixed" : "free") + " (χ² from the same start " +
        number(result.chi2_rotation_fixed) + " fixed, " + number(result.chi2_rotation_free) + " free)");
  } else if (!held[index(Parameter::internal_length)]) {
    start.internal_length = scan_length(forward).first;
  }
  if (!held[index(Parameter::internal_length)])
    say("start of the internal length from a scan of its range: " + number(start.internal_length));
  result.plate_rotation = forward.rotation_fixed ? "fixed" : "free";
}

// Fit with every candidate free; then decide from the scaled Jacobian at the optimum which
// parameters the data cannot fix: while the smallest singular value is below 1e-8 of the
// largest, hold the parameter that dominates its direction; while a parameter's error
// relative to max(|value|, scale) exceeds the threshold, hold the worst. Held parameters go
// back to their stated start values and the rest is refitted (docs/coupling.md,
// "Identifiability"). The column's discretisation error at the start is estimated first,
// so that the fit does not chase what the column cannot resolve.
void Calibration::fit_and_hold_the_unidentified() {
  data.model_error = discretisation_error(data, forward, start);
  result.forward_solves += 2;
  layout = layout_of(start, held);
  best = fit_from(layout, settings.max_iterations, true);
  for (int round = 0; round < 4 && std::isfinite(best.chi2) && best.jacobian.size() > 0; ++round) {
    std::vector<std::size_t> active(layout.free.size());
    for (std::size_t i = 0; i < active.size(); ++i) active[i] = i;
    const double dof0 = std::max<double>(1, static_cast<double>(result.residual_count) - active.size());
    const double birge0 = std::max(1.0, std::sqrt(best.chi2 / dof0));
    bool changed = false;
    while (!active.empty()) {
      Eigen::MatrixXd J(best.jacobian.rows(), static_cast<Eigen::Index>(active.size()));
      for (std::size_t c = 0; c < active.size(); ++c) {
        const std::size_t i = active[c];
        const double value = best.x[i] * layout.scale[i];
        J.col(static_cast<Eigen::Index>(c)) = best.jacobian.col(static_cast<Eigen::Index>(i)) *
                                              std::max(std::abs(value), layout.scale[i]) / layout.scale[i];
      }
      const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
      const auto& sv = svd.singularValues();
      std::size_t weakest = active.size();
      std::string reason;
      if (sv.size() == 0 || !(sv(sv.size() - 1) > 1e-8 * sv(0))) {
        Eigen::Index k = 0;
        svd.matrixV().col(sv.size() - 1).cwiseAbs().maxCoeff(&k);
        weakest = static_cast<std::size_t>(k);
        reason = "not identified (it dominates a null direction of the scaled Jacobian)";
      } else {
        const Eigen::MatrixXd C = (J.transpose() * J).inverse();
        double worst = settings.identified_relative_error;
        for (std::size_t c = 0; c < active.size(); ++c) {
          const double rel = birge0 * std::sqrt(std::max(0.0, C(c, c)));
          if (rel > worst) {
            worst = rel;
            weakest = c;
            reason = "not identified (relative error " + number(rel) + " in the joint fit)";
          }
        }
      }
      if (weakest == active.size()) break;
      const Parameter p = layout.free[active[weakest]];
      hold(p, reason + ": held at its stated start value " + number(value_of(start, p)));
      say(std::string(info(p).name) + " " + why[index(p)]);
      active.erase(active.begin() + static_cast<std::ptrdiff_t>(weakest));
      changed = true;
    }
    if (!changed) break;
    MaterialParameters restart = layout.material(best.x.data());
    for (const ParameterInfo& i : parameter_table)
      if (held[index(i.id)]) value_of(restart, i.id) = value_of(start, i.id);
    layout = layout_of(restart, held);
    best = fit_from(layout, settings.max_iterations, true);
  }
}

// At the optimum: the cells the resolution rule asks at the fitted length (up to
// CalibrationSettings::most_cells), the discretisation error of that column, and a refit
// from the optimum with both (docs/coupling.md, "Stage 2").
void Calibration::refine_the_column() {
  if (std::isfinite(best.chi2)) {
    const MaterialParameters at = layout.material(best.x.data());
    ForwardSettings resolved = forward;
    resolved.cells = resolving_cells(data, at, settings.degree, settings.cells, settings.most_cells);
    std::vector<double> error = discretisation_error(data, resolved, at);
    result.forward_solves += 2;
    if (!error.empty()) {
      CalibrationData refined = data;
      refined.model_error = std::move(error);
      const Layout again = layout_of(at, held);
      Fit refit = fit(refined, resolved, again, bounds_of(again), settings.max_iterations, result.forward_solves, true);
      if (std::isfinite(refit.chi2)) {
        if (resolved.cells != forward.cells)
          say("column refined to " + std::to_string(resolved.cells) + " cells for the fitted length " +
              number(at.internal_length));
        data = std::move(refined);
        forward = resolved;
        layout = again;
        best = std::move(refit);
      }
    }
  }
  result.column_cells = forward.cells;
  result.column_steps = forward.steps;
  result.model_error = data.model_error;
}

// The result of `best` in `layout`: χ², its misfit verdict, the covariance, the
// identifiability, each parameter's row, the model at the optimum and the sensitivity to
// each held parameter (again when a held value is moved by its profile).
void Calibration::adopt() {
  result.free = layout.free;
  result.converged = best.converged;
  result.message = best.message;
  result.chi2 = best.chi2;
  result.chi2_initial = best.chi2_initial;
  result.iterations = best.iterations;
  result.material = layout.material(best.x.data());
  const std::size_t n = layout.free.size();
  const double dof = std::max<double>(1, static_cast<double>(result.residual_count) - n);
  result.birge_ratio = std::isfinite(best.chi2) ? std::max(1.0, std::sqrt(best.chi2 / dof)) : nan;
  // χ² beyond its 0.1 % quantile for the noise alone (normal approximation,
  // dof + 3.09 √(2 dof)): the model misses something the data show. The Birge ratio widens
  // the intervals for that misfit's scatter, not for the bias it puts on the parameters: a
  // truth with a feature the law lacks was covered in 1 of 12 cases at Birge 2.7
  // (docs/coupling.md, "Round trip").
  result.model_misfit.clear();
  if (std::isfinite(best.chi2) && best.chi2 > dof + 3.09 * std::sqrt(2 * dof))
    result.model_misfit = "chi2 " + number(best.chi2) + " over " + number(dof) +
                          " degrees of freedom (beyond the noise's 0.1 % quantile " +
                          number(dof + 3.09 * std::sqrt(2 * dof)) + ", Birge ratio " + number(result.birge_ratio) +
                          "): the model misses what the data show; the intervals are widened for its scatter, "
                          "not for the bias it puts on the parameters";
  record_identifiability();
  record_parameters();
  result.model = simulate(result.material, forward);
  ++result.forward_solves;
  result.residuals.resize(result.residual_count);
  weighted_residuals(data, result.model, result.residuals.data());
  const CoupleCurvature model_bending = model_couple_curvature(data, result.model);
  result.model_couple_slope = model_bending.slope.value;
  result.model_couple_stress = model_bending.mean.value;
  note_the_held_sensitivity();
}

// The covariance (Birge-inflated), the correlations, and the scaled Jacobian's singular
// values with its weakest direction.
void Calibration::record_identifiability() {
  const std::size_t n = layout.free.size();
  result.singular_values.clear();  // a second adoption replaces the first's
  result.weakest_direction.clear();
  if (best.covariance_ok) {
    result.covariance = best.covariance;
    for (double& c : result.covariance) c *= result.birge_ratio * result.birge_ratio;
    result.correlation.assign(n * n, nan);
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = 0; j < n; ++j)
        result.correlation[i * n + j] =
            result.covariance[i * n + j] / std::sqrt(result.covariance[i * n + i] * result.covariance[j * n + j]);
  }
  if (best.jacobian.size() > 0) {
    // Scaled Jacobian: the change of the weighted residuals per relative change of each
    // parameter (per scale where the value is near 0).
    Eigen::MatrixXd J = best.jacobian;
    for (std::size_t i = 0; i < n; ++i) {
      const double value = best.x[i] * layout.scale[i];
      J.col(i) *= std::max(std::abs(value), 0.01 * layout.scale[i]) / layout.scale[i];
    }
    const Eigen::JacobiSVD<Eigen::MatrixXd> svd(J, Eigen::ComputeThinV);
    for (Eigen::Index k = 0; k < svd.singularValues().size(); ++k)
      result.singular_values.push_back(svd.singularValues()(k));
    const Eigen::Index last = svd.matrixV().cols() - 1;
    for (Eigen::Index k = 0; k < svd.matrixV().rows(); ++k) result.weakest_direction.push_back(svd.matrixV()(k, last));
  }
}

// Each parameter's row: value, bounds, error, and why it is held or not identified.
void Calibration::record_parameters() {
  const std::size_t n = layout.free.size();
  for (const ParameterInfo& i : parameter_table) {
    ParameterResult& r = result.parameters[index(i.id)];
    r.value = value_of(result.material, i.id);
    r.lower = bound[index(i.id)].lower;
    r.upper = bound[index(i.id)].upper;
    r.error = nan;
    r.note = why[index(i.id)];
    r.profile_lower = r.profile_upper = nan;
  }
  for (std::size_t i = 0; i < n; ++i) {
    ParameterResult& r = result.parameters[index(layout.free[i])];
    r.fitted = true;
    r.identified = best.covariance_ok;
    r.error = best.covariance_ok ? std::sqrt(std::max(0.0, result.covariance[i * n + i])) : nan;
    r.note = "fitted";
    // At a bound the optimum is the bound, not a stationary point: its error is one-sided
    // and the value is not identified by the data (it would go beyond).
    const double margin = 1e-3 * (r.upper - r.lower);
    if (r.value <= r.lower + margin || r.value >= r.upper - margin) {
      r.identified = false;
      r.note = std::string("fitted, at its ") + (r.value <= r.lower + margin ? "lower" : "upper") + " bound " +
               number(r.value <= r.lower + margin ? r.lower : r.upper) +
               ": the data push it there (the error is one-sided)";
    }
  }
  if (result.material.friction_hardening == 0.0) {
    ParameterResult& r = result.parameters[index(Parameter::residual_friction_angle)];
    r.value = result.material.friction_angle;
    r.note = "held: no softening (friction hardening 0), the floor does not act; set equal to the friction angle";
  }
}

// The sensitivity of the fit to each held parameter: χ² with it moved by one scale (or by
// half its value), the others at the fit.
void Calibration::note_the_held_sensitivity() {
  for (const ParameterInfo& i : parameter_table) {
    if (result.parameters[index(i.id)].fitted || !in_law(settings.law, i.id)) continue;
    if (!softening && (i.id == Parameter::friction_hardening || i.id == Parameter::residual_friction_angle)) continue;
    const double v = value_of(result.material, i.id), s = bound[index(i.id)].scale;
    const double step = v != 0.0 ? std::min(s, 0.5 * std::abs(v)) : s;
    double worst = 0;
    int tried = 0, solved = 0;
    for (const double moved : {v - step, v + step}) {
      if (moved < bound[index(i.id)].lower || moved > bound[index(i.id)].upper) continue;
      MaterialParameters m = result.material;
      value_of(m, i.id) = moved;
      ++result.forward_solves;
      ++tried;
      const double chi2 = chi2_of(data, forward, m);
      if (std::isfinite(chi2)) worst = std::max(worst, chi2 - result.chi2), ++solved;
    }
    std::ostringstream w;
    w << "; moving it by " << number(step);
    if (tried > 0 && solved == 0)
      w << " fails the column on both sides (no χ² there)";
    else
      w << " changes χ² by " << number(worst) << (solved < tried ? " (the column fails on the other side)" : "");
    result.parameters[index(i.id)].note += w.str();
  }
}

// Profile likelihood for the length and the softening modulus: χ² minimised over the other
// free parameters with it held at each point of a grid.
void Calibration::profile_likelihoods() {
  if (settings.profile_points < 3) return;
  for (const Parameter p : {Parameter::internal_length, Parameter::friction_hardening}) {
    if (p == Parameter::friction_hardening && !softening) continue;  // nothing in the data to profile
    if (p == Parameter::internal_length && data.profiles.empty()) continue;
    profile_likelihood(p);
  }
}

void Calibration::profile_likelihood(const Parameter p) {
  ParameterResult& r = result.parameters[index(p)];
  const Bound& b = bound[index(p)];
  say(std::string("profile likelihood of ") + info(p).name);
  double lo = b.lower, hi = b.upper;
  if (std::isfinite(r.error) && r.error > 0) {
    lo = std::max(b.lower, r.value - 3 * r.error);
    hi = std::min(b.upper, r.value + 3 * r.error);
  } else if (p == Parameter::internal_length) {
    lo = b.lower;  // the whole range: the length's χ² need not have one minimum
    hi = b.upper;
  } else {
    lo = std::max(b.lower, -1.0);
    hi = b.upper;
  }
  std::array<bool, parameter_count> h = held;
  h[index(p)] = true;
  // The grid's refits are independent: they run on every core.
  const auto refits = [&](const std::vector<double>& values) {
    std::vector<double> chi2(values.size(), nan);
    std::vector<unsigned int> solves(values.size(), 0);
    std::vector<std::future<void>> tasks;
    const unsigned int cores = std::max(1u, std::thread::hardware_concurrency());
    for (std::size_t k = 0; k < values.size(); ++k) {
      MaterialParameters base = result.material;
      value_of(base, p) = values[k];
      const Layout l = layout_of(base, h);
      tasks.push_back(std::async(std::launch::async, [&, l, k] {
        chi2[k] = fit(data, forward, l, bounds_of(l), std::min(15u, settings.max_iterations), solves[k], false).chi2;
      }));
      if (tasks.size() == cores || k + 1 == values.size()) {
        for (auto& task : tasks) task.get();
        tasks.clear();
      }
    }
    for (const unsigned int n : solves) result.forward_solves += n;
    return chi2;
  };
  const unsigned int points = settings.profile_points;
  for (unsigned int k = 0; k < points; ++k) {
    const double t = static_cast<double>(k) / (points - 1);
    r.profile_values.push_back(p == Parameter::internal_length ? lo * std::pow(hi / lo, t) : lo + t * (hi - lo));
  }
  r.profile_chi2 = refits(r.profile_values);
  // The fit itself is a point of the profile (the others are at their optimum for its
  // value): without it a coarse grid can put the interval beside the value.
  const double at = value_of(result.material, p);
  const auto insert = [&r](const double v, const double chi2) {
    const auto place = std::lower_bound(r.profile_values.begin(), r.profile_values.end(), v);
    const auto offset = place - r.profile_values.begin();
    r.profile_values.insert(place, v);
    r.profile_chi2.insert(r.profile_chi2.begin() + offset, chi2);
  };
  insert(at, result.chi2);
  const double level_above_floor = result.birge_ratio * result.birge_ratio;
  // A crossing of the level between two grid points far apart in χ² is not resolved by
  // interpolation: the points between them are refitted (bisection, a few rounds), so that
  // a smooth profile's interval is read where it crosses and a jump is seen as a jump.
  for (int round = 0; round < 6; ++round) {
    double floor = result.chi2;
    for (const double c : r.profile_chi2)
      if (std::isfinite(c)) floor = std::min(floor, c);
    const double level = floor + level_above_floor;
    std::vector<double> between;
    for (std::size_t k = 0; k + 1 < r.profile_values.size(); ++k) {
      const double a = r.profile_chi2[k], c = r.profile_chi2[k + 1];
      const bool crossing = std::isfinite(a) && std::isfinite(c) && ((a <= level) != (c <= level));
      if (crossing && std::max(a, c) - floor > 10 * level_above_floor)
        between.push_back(p == Parameter::internal_length ? std::sqrt(r.profile_values[k] * r.profile_values[k + 1])
                                                          : 0.5 * (r.profile_values[k] + r.profile_values[k + 1]));
    }
    if (between.empty()) break;
    const std::vector<double> chi2 = refits(between);
    for (std::size_t k = 0; k < between.size(); ++k) insert(between[k], chi2[k]);
  }
  const ProfileShape shape = profile_shape(r.profile_values, r.profile_chi2, result.chi2, level_above_floor);
  r.profile_lower = shape.lower;
  r.profile_upper = shape.upper;
  if (shape.better_elsewhere) {
    // A better point than the fit's: its optimum is local. Said, not hidden.
    const std::string warning = "the profile found χ² lower by " + number(result.chi2 - shape.minimum_chi2) + " at " +
                                number(shape.minimum_at) + ": the joint fit's optimum is local";
    r.note += "; " + warning;
    say("warning: " + std::string(info(p).name) + ": " + warning);
  }
  // Identified only where the profile backs the linearised error: a smooth, single minimum
  // whose interval holds the value (docs/coupling.md, "Stage 3").
  std::string doubt = shape.defect;
  if (doubt.empty() && !shape.contains(at))
    doubt = "its value " + number(at) + " lies outside its profile interval [" + number(shape.lower) + ", " +
            number(shape.upper) + "]";
  if (!doubt.empty()) {
    if (r.identified) {
      r.identified = false;
      r.note += "; not identified: " + doubt;
    } else {
      r.note += "; profile: " + doubt;
    }
  }
  // A held parameter is held at a stated value; where its own smooth profile rejects that
  // value, it is held at the profile's minimum instead and the rest refitted (the profile's
  // point there is that refit). A value the profile still rejects makes the calibration a
  // failed fit, not a result.
  if (r.fitted || !shape.defect.empty() || shape.contains(at) || !std::isfinite(shape.minimum_at)) return;
  const std::array<ParameterResult, parameter_count> profiled = result.parameters;
  MaterialParameters moved = result.material;
  value_of(moved, p) = shape.minimum_at;
  value_of(start, p) = shape.minimum_at;
  why[index(p)] += "; moved from " + number(at) + " to its profile's minimum " + number(shape.minimum_at) +
                   " (the start lay outside the profile interval [" + number(shape.lower) + ", " + number(shape.upper) +
                   "])";
  say(std::string(info(p).name) + ": " + why[index(p)]);
  layout = layout_of(moved, held);
  best = fit_from(layout, settings.max_iterations, true);
  adopt();
  // The profiles already computed, and the verdicts drawn from them, stay what they were
  // (each point minimises over the others): adopt() reset both.
  for (std::size_t i = 0; i < parameter_count; ++i) {
    if (profiled[i].profile_values.empty()) continue;
    ParameterResult& now = result.parameters[i];
    now.profile_lower = profiled[i].profile_lower;
    now.profile_upper = profiled[i].profile_upper;
    if (i == index(p)) continue;  // its note now says where it was moved
    now.identified = profiled[i].identified;
    now.note = profiled[i].note;
  }
  // The refit at the profile's minimum is that profile point again, found from another
  // start: where it lands above the interval's level, the profile does not hold (a second
  // branch of the model), and the calibration is a failed fit, not a result.
  if (!(result.chi2 <= shape.minimum_chi2 + level_above_floor))
    result.failures.push_back(std::string(info(p).name) + " held at its profile's minimum " + number(shape.minimum_at) +
                              " refits to χ² " + number(result.chi2) + ", above that " + "profile point's " +
                              number(shape.minimum_chi2) + " + " + number(level_above_floor) +
                              ": its profile interval does not hold");
}

}  // namespace

void quiet_solver_log() { FLAGS_minloglevel = google::GLOG_FATAL; }

CalibrationResult calibrate(const CalibrationData& measured, const CalibrationSettings& settings) {
  Calibration c(measured, settings);
  c.fit_law();
  c.profile_likelihoods();
  c.say_done();
  return std::move(c.result);
}

CalibrationResult calibrate_laws(const CalibrationData& data, const CalibrationSettings& settings,
                                 const std::vector<Law>& laws) {
  if (laws.empty()) throw std::invalid_argument("calibrate_laws: no law to fit");
  std::vector<LawFit> fits;
  const auto record = [](LawFit& f, const CalibrationResult& r) {
    f.converged = r.converged;
    f.chi2 = r.chi2;
    f.birge_ratio = r.birge_ratio;
    f.fitted = r.free.size();
    f.aic = r.chi2 + 2.0 * static_cast<double>(f.fitted);
  };
  std::optional<Calibration> best;
  unsigned int total_solves = 0;  // of every law's fit: the result's count
  for (const Law law : laws) {
    LawFit f;
    f.law = law;
    if (law != Law::constant && !std::isfinite(data.critical_void_ratio)) {
      f.failure = "the run has no void-ratio series over its critical state";
      f.chi2 = f.aic = f.delta_aic = nan;
      fits.push_back(f);
      continue;
    }
    CalibrationSettings s = settings;
    s.law = law;
    if (settings.progress) settings.progress(std::string("law: ") + law_name(law));
    Calibration c(data, s);
    try {
      c.fit_law();
    } catch (const io::InputError& e) {
      if (laws.size() == 1) throw;
      f.failure = e.what();
      f.chi2 = f.aic = f.delta_aic = nan;
      fits.push_back(f);
      continue;
    }
    c.say_done();  // the profiles are the chosen law's alone, computed once it is chosen (below)
    const CalibrationResult& r = c.result;
    total_solves += r.forward_solves;
    record(f, r);
    if (!std::isfinite(f.aic)) f.failure = "the fit failed: " + r.message;
    fits.push_back(f);
    // A failed fit (r.failures) is not chosen while another law has a result, nor a fit
    // without χ² (its last iterate: the command stops with it, exit 3) while one has χ².
    const auto rank = [](const CalibrationResult& x) {
      const double aic = x.chi2 + 2.0 * static_cast<double>(x.free.size());
      return std::tuple{!std::isfinite(aic), !x.failures.empty(), std::isfinite(aic) ? aic : 0.0};
    };
    if (!best || rank(r) < rank(best->result)) best = std::move(c);
  }
  if (!best) {  // every law refused by its input
    std::string why;
    for (const LawFit& f : fits) why += std::string(why.empty() ? "" : "; ") + law_name(f.law) + ": " + f.failure;
    throw io::InputError("option", "--law", "the laws asked", "a law that fits this run (" + why + ")");
  }
  if (settings.profile_points > 0 && std::isfinite(best->result.chi2)) {
    // The chosen law's profile likelihoods, from its fit; a profile that moves a held value
    // changes its χ², so its row is taken from the result after them.
    const unsigned int before = best->result.forward_solves;
    if (settings.progress && laws.size() > 1)
      settings.progress(std::string("the chosen law, with its profiles: ") + law_name(best->settings.law));
    best->profile_likelihoods();
    best->say_done();
    total_solves += best->result.forward_solves - before;
    for (LawFit& f : fits)
      if (f.law == best->result.law) record(f, best->result);
  }
  double lowest = std::numeric_limits<double>::infinity();
  for (const LawFit& f : fits)
    if (std::isfinite(f.aic)) lowest = std::min(lowest, f.aic);
  for (LawFit& f : fits) f.delta_aic = f.aic - lowest;
  CalibrationResult result = std::move(best->result);
  result.laws = std::move(fits);
  result.forward_solves = total_solves;
  return result;
}

}  // namespace gouge::coupling
