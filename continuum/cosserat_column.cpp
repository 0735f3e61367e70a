#include "continuum/cosserat_column.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

namespace gouge::continuum {
namespace {
// Gauss–Legendre points and weights on [0, 1], n = 1..4 (the 2D model's QGauss<1>(n)).
void gauss(const unsigned int n, std::vector<double>& x, std::vector<double>& w) {
  static const std::vector<std::vector<double>> points = {
      {0.0},
      {-0.5773502691896257645, 0.5773502691896257645},
      {-0.7745966692414833770, 0.0, 0.7745966692414833770},
      {-0.8611363115940525752, -0.3399810435848562648, 0.3399810435848562648, 0.8611363115940525752}};
  static const std::vector<std::vector<double>> weights = {
      {2.0},
      {1.0, 1.0},
      {0.5555555555555555556, 0.8888888888888888889, 0.5555555555555555556},
      {0.3478548451374538574, 0.6521451548625461426, 0.6521451548625461426, 0.3478548451374538574}};
  if (n < 1 || n > 4) throw std::invalid_argument("CosseratColumn: quadrature of 1 to 4 points only");
  x.clear();
  w.clear();
  for (unsigned int k = 0; k < n; ++k) {
    x.push_back(0.5 * (points[n - 1][k] + 1.0));
    w.push_back(0.5 * weights[n - 1][k]);
  }
}

// Lagrange basis of degree p on equispaced nodes of [0, 1] (the polynomial space
// is that of FE_Q(p), whatever its nodes), values and derivatives at t.
void lagrange(const unsigned int p, const double t, std::vector<double>& value, std::vector<double>& derivative) {
  value.assign(p + 1, 0.0);
  derivative.assign(p + 1, 0.0);
  for (unsigned int i = 0; i <= p; ++i) {
    const double ti = static_cast<double>(i) / p;
    double v = 1.0;
    for (unsigned int j = 0; j <= p; ++j)
      if (j != i) v *= (t - static_cast<double>(j) / p) / (ti - static_cast<double>(j) / p);
    value[i] = v;
    double d = 0.0;
    for (unsigned int k = 0; k <= p; ++k) {
      if (k == i) continue;
      double term = 1.0 / (ti - static_cast<double>(k) / p);
      for (unsigned int j = 0; j <= p; ++j)
        if (j != i && j != k) term *= (t - static_cast<double>(j) / p) / (ti - static_cast<double>(j) / p);
      d += term;
    }
    derivative[i] = d;
  }
}

extern "C" {
void dgbtrf_(const int* m, const int* n, const int* kl, const int* ku, double* ab, const int* ldab, int* ipiv,
             int* info);
void dgbtrs_(const char* trans, const int* n, const int* kl, const int* ku, const int* nrhs, const double* ab,
             const int* ldab, const int* ipiv, double* b, const int* ldb, int* info, std::size_t trans_length);
}

struct BandEntry {
  int row, column;
  double value;
};
enum class BandSolve { solved, singular };

// Solves A x = b in place (b becomes x) for the banded A given by its entries (repeated
// ones summed), by LAPACK's LU with partial pivoting: the pivots of the dense LU, at
// O(n (kl + ku)²) instead of O(n³). A is singular where a pivot is below n ε of the
// largest: at ψ = 0 the perfectly plastic column's tangent has a zero-stiffness mode
// (pivots 1e-84 of the largest on the quick cell) that a solve would follow; at ψ = 0.01°
// the least is 1e-4 (tests/coupling/fast_calibration.cpp).
BandSolve solve_banded(const std::vector<BandEntry>& entries, const int n, std::vector<double>& b) {
  int kl = 0, ku = 0;
  for (const auto& [row, column, value] : entries) {
    kl = std::max(kl, row - column);
    ku = std::max(ku, column - row);
  }
  const int ldab = 2 * kl + ku + 1, nrhs = 1;
  std::vector<double> ab(static_cast<std::size_t>(ldab) * static_cast<std::size_t>(n), 0.0);
  for (const auto& [row, column, value] : entries)
    ab[static_cast<std::size_t>(kl + ku + row - column) +
       static_cast<std::size_t>(column) * static_cast<std::size_t>(ldab)] += value;
  std::vector<int> pivots(static_cast<std::size_t>(n));
  int info = 0;
  dgbtrf_(&n, &n, &kl, &ku, ab.data(), &ldab, pivots.data(), &info);
  if (info != 0) return BandSolve::singular;
  double least = std::numeric_limits<double>::infinity(), largest = 0;
  for (int j = 0; j < n; ++j) {
    const double d = std::abs(ab[static_cast<std::size_t>(kl + ku + j * ldab)]);
    least = std::min(least, d);
    largest = std::max(largest, d);
  }
  if (!(least > n * std::numeric_limits<double>::epsilon() * largest)) return BandSolve::singular;
  dgbtrs_("N", &n, &kl, &ku, &nrhs, ab.data(), &ldab, pivots.data(), b.data(), &n, &info, 1);
  return info == 0 ? BandSolve::solved : BandSolve::singular;
}
}  // namespace

CosseratColumn::CosseratColumn(const ConstitutiveLaw& law, const ColumnSettings& settings)
    : law_(law), settings_(settings) {
  const unsigned int pu = settings.displacement_degree, pw = settings.rotation_degree;
  if (settings.cells < 1 || pu < 1 || pu > 3 || pw < 1 || pw > 3 || !(settings.height > 0))
    throw std::invalid_argument("CosseratColumn: cells >= 1, degrees 1 to 3 and height > 0");
  n_u_ = settings.cells * pu + 1;
  n_w_ = settings.cells * pw + 1;
  std::vector<double> qx, qw;
  gauss(std::max(pu, pw) + 1, qx, qw);
  const double h = settings.height / settings.cells;
  for (unsigned int c = 0; c < settings.cells; ++c)
    for (std::size_t q = 0; q < qx.size(); ++q) {
      Point p;
      p.y = (c + qx[q]) * h;
      p.weight = qw[q] * h;
      lagrange(pu, qx[q], p.nu, p.du);
      lagrange(pw, qx[q], p.nw, p.dw);
      for (double& d : p.du) d /= h;
      for (double& d : p.dw) d /= h;
      for (unsigned int k = 0; k <= pu; ++k) p.u_nodes.push_back(c * pu + k);
      for (unsigned int k = 0; k <= pw; ++k) p.w_nodes.push_back(c * pw + k);
      points_.push_back(std::move(p));
    }
  for (const Point& p : points_) strength_.push_back(settings.strength ? settings.strength(p.y) : 1.0);
  const std::size_t n = 2 * n_u_ + n_w_;
  solution_.assign(n, 0.0);
  previous_.assign(n, 0.0);
  states_.assign(points_.size(), law_.initial_state());
  if (settings.initial_void_ratio)
    for (std::size_t q = 0; q < points_.size(); ++q) states_[q].void_ratio = settings.initial_void_ratio(points_[q].y);
  stresses_.assign(points_.size(), GeneralisedVector{});
  fixed_.assign(n, false);
  top_ux_ = n_u_ - 1;
  top_uy_ = 2 * n_u_ - 1;
  fixed_[0] = fixed_[n_u_] = true;  // u_x, u_y at the bottom
  fixed_[top_ux_] = true;           // u_x at the top
  if (settings.rotation_fixed) fixed_[2 * n_u_] = fixed_[n - 1] = true;
  // The free unknowns in the order of their nodes' heights, which makes the Jacobian
  // banded (an element couples only its own nodes).
  std::vector<double> height;
  for (std::size_t i = 0; i < n_u_; ++i) height.push_back(static_cast<double>(i) * h / pu);
  for (std::size_t i = 0; i < n_u_; ++i) height.push_back(static_cast<double>(i) * h / pu);
  for (std::size_t i = 0; i < n_w_; ++i) height.push_back(static_cast<double>(i) * h / pw);
  for (std::size_t i = 0; i < n; ++i)
    if (!fixed_[i]) free_.push_back(i);
  std::stable_sort(free_.begin(), free_.end(),
                   [&](const std::size_t a, const std::size_t b) { return height[a] < height[b]; });
  free_index_.assign(n, -1);
  for (std::size_t a = 0; a < free_.size(); ++a) free_index_[free_[a]] = static_cast<int>(a);
  pressure_load_norm_ = settings.normal_pressure;
}

GeneralisedVector CosseratColumn::strain(const Point& p, const std::vector<double>& u) const {
  double dux = 0, duy = 0, w = 0, dw = 0;
  for (std::size_t k = 0; k < p.u_nodes.size(); ++k) {
    dux += p.du[k] * u[p.u_nodes[k]];
    duy += p.du[k] * u[n_u_ + p.u_nodes[k]];
  }
  for (std::size_t k = 0; k < p.w_nodes.size(); ++k) {
    w += p.nw[k] * u[2 * n_u_ + p.w_nodes[k]];
    dw += p.dw[k] * u[2 * n_u_ + p.w_nodes[k]];
  }
  const double grad_u[2][2] = {{0.0, 0.0}, {dux, duy}};  // grad_u[i][j] = d_i u_j, d_x = 0
  const double grad_w[2] = {0.0, dw};
  return generalised_strain(grad_u, w, grad_w, law_.elasticity().internal_length);
}

std::vector<double> CosseratColumn::residual(const std::vector<double>& u, const Response response,
                                             std::vector<JacobianEntry>* jacobian, std::vector<PlasticState>* states,
                                             std::vector<GeneralisedVector>* stresses, double* fx, double* fy) const {
  const std::size_t n = u.size();
  const double l = law_.elasticity().internal_length;
  std::vector<double> r(n, 0.0);
  if (jacobian) {
    jacobian->clear();
    const std::size_t per_point = 2 * (settings_.displacement_degree + 1) + settings_.rotation_degree + 1;
    jacobian->reserve(points_.size() * per_point * per_point);
  }
  std::vector<std::size_t> index;
  std::vector<GeneralisedVector> B;
  for (std::size_t q = 0; q < points_.size(); ++q) {
    const Point& p = points_[q];
    const ReturnMappingResult m = law_.evaluate(strain(p, u), states_[q], strength_[q], response);
    for (double s : m.stress)
      if (!std::isfinite(s)) throw std::runtime_error("non-finite stress in the return map");
    if (states) (*states)[q] = m.state;
    if (stresses) (*stresses)[q] = m.stress;
    // The generalised strain of each shape function (the 2D model's B with d_x = 0).
    index.clear();
    B.clear();
    for (std::size_t k = 0; k < p.u_nodes.size(); ++k) {
      GeneralisedVector bx{}, by{};
      bx[yx] = p.du[k];
      by[yy] = p.du[k];
      index.push_back(p.u_nodes[k]);
      B.push_back(bx);
      index.push_back(n_u_ + p.u_nodes[k]);
      B.push_back(by);
    }
    for (std::size_t k = 0; k < p.w_nodes.size(); ++k) {
      GeneralisedVector bw{};
      bw[xy] = -p.nw[k];
      bw[yx] = p.nw[k];
      bw[my] = l * p.dw[k];
      index.push_back(2 * n_u_ + p.w_nodes[k]);
      B.push_back(bw);
    }
    for (std::size_t a = 0; a < index.size(); ++a) {
      r[index[a]] += dot(m.stress, B[a]) * p.weight;
      if (jacobian) {
        const GeneralisedVector CB = multiply(m.tangent, B[a]);
        for (std::size_t b = 0; b < index.size(); ++b)
          jacobian->push_back({index[b], index[a], dot(B[b], CB) * p.weight});
      }
    }
  }
  if (fx) *fx = r[top_ux_];
  if (fy) *fy = r[top_uy_];
  r[top_uy_] += settings_.normal_pressure;  // the traction t = (0, -p0) on the top
  return r;
}

bool CosseratColumn::solve_step(const double top_displacement, const Response response, unsigned int& iterations) {
  iterations = 0;
  last_failure_ = StepFailure::none;
  std::vector<double> u = solution_;
  if (has_previous_ && top_displacement_ != previous_top_)
    for (std::size_t i = 0; i < u.size(); ++i)
      u[i] +=
          (top_displacement - top_displacement_) / (top_displacement_ - previous_top_) * (solution_[i] - previous_[i]);
  u[top_ux_] = top_displacement;
  for (std::size_t i = 0; i < u.size(); ++i)
    if (fixed_[i] && i != top_ux_) u[i] = 0.0;

  const std::vector<std::size_t>& free = free_;
  const auto norm = [&](const std::vector<double>& r) {
    double m = 0;
    for (std::size_t i : free) m = std::max(m, std::abs(r[i]));
    return m;
  };
  std::vector<JacobianEntry> jacobian;
  try {
    std::vector<double> r = residual(u, response, &jacobian, nullptr, nullptr, nullptr, nullptr);
    const double tol =
        std::max(settings_.absolute_tolerance, settings_.relative_tolerance * std::max(norm(r), pressure_load_norm_));
    const std::size_t m = free.size();
    std::vector<BandEntry> entries;
    while (norm(r) > tol) {
      if (iterations >= settings_.max_newton_iterations) {
        last_failure_ = StepFailure::not_converged;
        return false;
      }
      entries.clear();
      for (const JacobianEntry& e : jacobian) {
        const int row = free_index_[e.row], column = free_index_[e.column];
        if (row >= 0 && column >= 0) entries.push_back({row, column, e.value});
      }
      std::vector<double> du(m);
      for (std::size_t a = 0; a < m; ++a) du[a] = -r[free[a]];
      if (solve_banded(entries, static_cast<int>(m), du) == BandSolve::singular) {
        last_failure_ = StepFailure::singular_tangent;
        return false;
      }
      // Backtracking on |R|_inf, as KINSOL's line search guards the 2D model's
      // steps where the return map switches between elastic and plastic points.
      const double before = norm(r);
      std::vector<double> trial(u);
      std::vector<JacobianEntry> trial_jacobian;
      std::vector<double> trial_r;
      double step = 1.0;
      bool descent = false;
      for (int halving = 0; halving < 20 && !descent; ++halving, step *= 0.5) {
        for (std::size_t a = 0; a < m; ++a) trial[free[a]] = u[free[a]] + step * du[a];
        trial_r = residual(trial, response, &trial_jacobian, nullptr, nullptr, nullptr, nullptr);
        descent = norm(trial_r) < before;
      }
      // No step along the Newton direction lowers |R|: the step is cut (KINSOL's line
      // search fails likewise), rather than iterated on to the limit from where it stands.
      if (!descent) {
        last_failure_ = StepFailure::not_converged;
        return false;
      }
      u = std::move(trial);
      r = std::move(trial_r);
      jacobian = std::move(trial_jacobian);
      ++iterations;
    }
  } catch (const std::runtime_error&) {
    last_failure_ = StepFailure::non_finite_stress;
    return false;  // the step is cut like a failed Newton
  }
  // Converged: commit the state at the solution.
  residual(u, response, nullptr, &states_, &stresses_, &force_x_, &force_y_);
  previous_ = solution_;
  previous_top_ = top_displacement_;
  has_previous_ = true;
  solution_ = std::move(u);
  top_displacement_ = top_displacement;
  return true;
}

double CosseratColumn::top_displacement_y() const { return solution_[top_uy_]; }

Profiles CosseratColumn::profiles() const {
  Profiles out;
  for (const Point& p : points_) out.y.push_back(p.y);
  const double l = law_.elasticity().internal_length;
  for (std::size_t q = 0; q < points_.size(); ++q) {
    const Point& p = points_[q];
    double ux = 0, uy = 0, dux = 0, w = 0;
    for (std::size_t k = 0; k < p.u_nodes.size(); ++k) {
      ux += p.nu[k] * solution_[p.u_nodes[k]];
      uy += p.nu[k] * solution_[n_u_ + p.u_nodes[k]];
      dux += p.du[k] * solution_[p.u_nodes[k]];
    }
    for (std::size_t k = 0; k < p.w_nodes.size(); ++k) w += p.nw[k] * solution_[2 * n_u_ + p.w_nodes[k]];
    const double Omega = -0.5 * dux;  // (d_x u_y - d_y u_x)/2
    const GeneralisedVector& s = stresses_[q];
    out[Profile::displacement_x].push_back(ux);
    out[Profile::displacement_y].push_back(uy);
    out[Profile::rotation].push_back(w);
    out[Profile::continuum_rotation].push_back(Omega);
    out[Profile::cosserat_rotation].push_back(w - Omega);
    out[Profile::shear_strain].push_back(dux);
    out[Profile::stress_xx].push_back(s[xx]);
    out[Profile::stress_yy].push_back(s[yy]);
    out[Profile::stress_xy].push_back(s[yx]);  // traction along x on planes y = const
    out[Profile::stress_yx].push_back(s[xy]);
    out[Profile::stress_zz].push_back(s[zz]);
    out[Profile::couple_stress].push_back(s[my] * l);
    out[Profile::plastic_strain].push_back(states_[q].equivalent_plastic_strain);
    out[Profile::void_ratio].push_back(states_[q].void_ratio);
  }
  return out;
}
}  // namespace gouge::continuum
