// The shear layer as a one-dimensional column: the same Cosserat law, element
// and boundary conditions as the deal.II model (shear_layer.hpp), for fields
// that depend on y alone. The layer is periodic in x and its loads are uniform
// in x, so the 2D model's solution is x-independent and equals this one: the
// column is its exact reduction, not an approximation, and costs a few
// milliseconds per load step instead of seconds, which is what a calibration
// with hundreds of forward solves needs (docs/coupling.md, "The forward model").
//
// Unknowns u_x(y), u_y(y), ω(y) on `cells` elements with Lagrange polynomials of
// the 2D model's degrees, Gauss quadrature of its order. With ∂_x = 0 the
// generalised strain (cosserat_elasticity.hpp) is
//   ε_yy = ∂_y u_y,  ε_xy = −ω,  ε_yx = ∂_y u_x + ω,  l κ_y = l ∂_y ω,
// the rest zero; the weak form is the 2D one per unit length of the layer:
//   R_i = ∫ S(E(u))·B_i dy + p0 [i = u_y at the top],  B_i = E(φ_i).
// Boundary conditions: u = 0 at the bottom, u_x prescribed at the top, u_y free
// under the pressure p0, ω = 0 at both plates when the rotation is fixed.
// Plain C++ over LAPACK: no deal.II.
#pragma once

#include "continuum/constitutive_law.hpp"
#include "continuum/fe_records.hpp"

#include <functional>
#include <vector>

namespace gouge::continuum {
struct ColumnSettings {
  double height = 80.0;
  unsigned int cells = 16;
  unsigned int displacement_degree = 2, rotation_degree = 2;  // 1 to 3
  double normal_pressure = 0.001;
  bool rotation_fixed = true;
  // The imperfection: the strength factor at height y (1 everywhere by default).
  std::function<double(double)> strength;
  // The void ratio e at height y before shear (the critical-state law's initial state);
  // empty: the law's 'Initial void ratio' everywhere.
  std::function<double(double)> initial_void_ratio;
  // Newton: |R|_inf <= max(absolute, relative max(|R_0|_inf, |pressure load|_inf)), as the 2D model.
  unsigned int max_newton_iterations = 30;
  double relative_tolerance = 1e-9, absolute_tolerance = 1e-14;
};

// Why the last solve_step failed.
enum class StepFailure {
  none,
  not_converged,      // Newton's iterations ran out
  singular_tangent,   // a zero-stiffness mode: the rate problem is not unique
  non_finite_stress,  // the return map met an overflow
};

class CosseratColumn {
 public:
  CosseratColumn(const ConstitutiveLaw& law, const ColumnSettings& settings);

  // Newton from the last converged state (with the previous increment as the
  // predictor) to `top_displacement` of the top plate; on success the state is
  // committed, otherwise it is left unchanged and false returned.
  bool solve_step(double top_displacement, Response response, unsigned int& iterations);
  StepFailure last_failure() const { return last_failure_; }

  // Per unit length of the layer: the x and y forces of the layer on the top plate's
  // degrees of freedom (the 2D model's force_x / L, force_y / L; force_y = −p0 in equilibrium).
  double force_x() const { return force_x_; }
  double force_y() const { return force_y_; }
  double top_displacement() const { return top_displacement_; }
  double top_displacement_y() const;
  // The state's profiles at the Gauss levels, named as the 2D model's (rates excluded).
  Profiles profiles() const;
  std::size_t n_dofs() const { return solution_.size(); }

 private:
  // One element's contribution to the Jacobian, in the order of the unknowns; summed
  // where entries repeat.
  struct JacobianEntry {
    std::size_t row, column;
    double value;
  };
  struct Point {
    double y, weight;                    // position, weight × Jacobian
    std::vector<double> nu, du, nw, dw;  // shape values and y-derivatives of u and ω
    std::vector<std::size_t> u_nodes, w_nodes;
  };
  std::vector<double> residual(const std::vector<double>& u, Response response, std::vector<JacobianEntry>* jacobian,
                               std::vector<PlasticState>* states, std::vector<GeneralisedVector>* stresses, double* fx,
                               double* fy) const;
  GeneralisedVector strain(const Point& p, const std::vector<double>& u) const;

  ConstitutiveLaw law_;
  ColumnSettings settings_;
  std::size_t n_u_ = 0, n_w_ = 0;  // nodes of u and of ω
  std::vector<Point> points_;
  std::vector<double> strength_;
  std::vector<double> solution_, previous_;
  std::vector<PlasticState> states_;
  std::vector<GeneralisedVector> stresses_;
  std::vector<bool> fixed_;
  std::vector<std::size_t> free_;  // the free unknowns, by their nodes' heights (a banded Jacobian)
  std::vector<int> free_index_;    // each unknown's place in free_ (-1: fixed)
  std::size_t top_ux_ = 0, top_uy_ = 0;
  double force_x_ = 0, force_y_ = 0, top_displacement_ = 0, previous_top_ = 0;
  bool has_previous_ = false;
  StepFailure last_failure_ = StepFailure::none;
  double pressure_load_norm_ = 0;
};
}  // namespace gouge::continuum
