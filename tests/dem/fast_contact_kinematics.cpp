// Unit tests of the contact-kinematics decomposition (dem/contact_kinematics.hpp, paper
// section "Measure of rolling") and of its use in the engine's contact loop
// (dem/shear_cell.cpp): the identities s_ij = R_i W_ij, s_ji = -R_j W_ji,
// s_ij - s_ji = v_t; rigid-body motion; pure rolling; non-rotating disks; frame
// invariance; the frictional work Σ ½ kt (Δx_t before + after) V_slid dt; the per-disk
// mean Cosserat rotation. Every expected value is computed here from positions and
// velocities, independently of the engine.
//
// Tolerances: the quantities are sums of a few products of O(S) numbers, S the
// velocity scale of the draw (|v_i| + |v_j| + |ω_i| R_i + |ω_j| R_j, plus the rigid
// velocity where one is added), so round-off is a few ε S. We allow 64 ε S ≈ 1.4e-14 S:
// any mistake in a formula (a sign, a radius, a missing term) is O(S) and fails.
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>
#include <map>
#include <numbers>
#include <random>
#include <utility>
#include <vector>

#include "dem/contact_kinematics.hpp"
#include "dem/contact_law.hpp"
#include "dem/shear_cell.hpp"
#include "test_scenes.hpp"

namespace {

using namespace gouge::dem;

constexpr double eps = std::numeric_limits<double>::epsilon();
constexpr double pi = std::numbers::pi;

using test_scenes::bare_scene;
using test_scenes::free_state;

double uniform(std::mt19937_64& g, double a, double b) { return std::uniform_real_distribution<double>(a, b)(g); }

// --- The pure function ------------------------------------------------------------------

// A pair of disks in the plane with its geometry computed from the positions, the way
// the paper (Eq. n) and the contact law define it: n from i to j, t = z × n.
struct Pair {
  double ri = 1, rj = 1;
  double xi = 0, yi = 0, xj = 0, yj = 0;
  double vxi = 0, vyi = 0, vxj = 0, vyj = 0;
  double wi = 0, wj = 0;
  double nx = 0, ny = 0, tx = 0, ty = 0, r = 0;

  void finish() {
    const double dx = xj - xi, dy = yj - yi;
    r = std::sqrt(dx * dx + dy * dy);
    nx = dx / r;
    ny = dy / r;
    tx = -ny;
    ty = nx;
  }
  double vti() const { return vxi * tx + vyi * ty; }
  double vtj() const { return vxj * tx + vyj * ty; }
  double overlap() const { return ri + rj - r; }
  // The contact law's relative tangential velocity (contact_law.hpp), from the vectors.
  double contact_law_vt() const { return wi * ri + wj * rj + (vxi - vxj) * tx + (vyi - vyj) * ty; }
  // Scale of the velocities for the round-off tolerance.
  double scale() const { return std::hypot(vxi, vyi) + std::hypot(vxj, vyj) + std::abs(wi) * ri + std::abs(wj) * rj; }
  ContactKinematics kinematics(double slip = 0, double dt = 0.05) const {
    return contact_kinematics(ri, rj, wi, wj, vti(), vtj(), slip, dt);
  }
};

// Radii in [0.5, 1.5] R0, centres anywhere in a 20 × 20 box, any orientation, overlap
// up to `max_overlap` of the smaller radius, velocities and spins in [-1, 1].
Pair random_pair(std::mt19937_64& g, double max_overlap = 0.1) {
  Pair p;
  p.ri = uniform(g, 0.5, 1.5);
  p.rj = uniform(g, 0.5, 1.5);
  p.xi = uniform(g, -10, 10);
  p.yi = uniform(g, -10, 10);
  const double theta = uniform(g, 0, 2 * pi);
  const double d = p.ri + p.rj - uniform(g, 0, max_overlap) * std::min(p.ri, p.rj);
  p.xj = p.xi + d * std::cos(theta);
  p.yj = p.yi + d * std::sin(theta);
  p.vxi = uniform(g, -1, 1);
  p.vyi = uniform(g, -1, 1);
  p.vxj = uniform(g, -1, 1);
  p.vyj = uniform(g, -1, 1);
  p.wi = uniform(g, -1, 1);
  p.wj = uniform(g, -1, 1);
  p.finish();
  return p;
}

// The paper's definitions, written out from the vectors (Eqs. vc, rb, obj, cosserat,
// with the branch rotation rate of the header's documented sign).
struct Reference {
  double s_ij, s_ji, v_rb, omega, w_ij, w_ji, v_t;
};
Reference reference(const Pair& p) {
  Reference r;
  const double sum = p.ri + p.rj;
  const double vci = p.vxi * p.tx + p.vyi * p.ty + p.wi * p.ri;  // Eq. vc
  const double vcj = p.vxj * p.tx + p.vyj * p.ty - p.wj * p.rj;
  r.v_rb = ((p.vxi * p.rj + p.vxj * p.ri) * p.tx + (p.vyi * p.rj + p.vyj * p.ri) * p.ty) / sum;  // Eq. rb
  r.s_ij = vci - r.v_rb;
  r.s_ji = vcj - r.v_rb;
  r.omega = ((p.vxj - p.vxi) * p.tx + (p.vyj - p.vyi) * p.ty) / sum;
  r.w_ij = p.wi - r.omega;
  r.w_ji = p.wj - r.omega;
  r.v_t = p.contact_law_vt();
  return r;
}

constexpr int draws = 20000;
constexpr double tol = 64 * eps;  // × the velocity scale S

TEST(ContactKinematicsFunction, IdentitiesHoldOnRandomStates) {
  std::mt19937_64 g(11);
  for (int n = 0; n < draws; ++n) {
    const Pair p = random_pair(g);
    const ContactKinematics k = p.kinematics();
    const Reference ref = reference(p);
    const double S = p.scale();
    // Eq. theorem.
    ASSERT_NEAR(k.objective_i, p.ri * k.cosserat_i, tol * S) << "draw " << n;
    ASSERT_NEAR(k.objective_j, -p.rj * k.cosserat_j, tol * S) << "draw " << n;
    // V_dis = s_ij - s_ji is the contact law's v_t.
    ASSERT_NEAR(k.dislocation, k.objective_i - k.objective_j, tol * S) << "draw " << n;
    ASSERT_NEAR(k.dislocation, ref.v_t, tol * S) << "draw " << n;
    // Each output against the paper's definitions.
    ASSERT_NEAR(k.objective_i, ref.s_ij, tol * S) << "draw " << n;
    ASSERT_NEAR(k.objective_j, ref.s_ji, tol * S) << "draw " << n;
    ASSERT_NEAR(k.rigid_body, ref.v_rb, tol * S) << "draw " << n;
    ASSERT_NEAR(k.branch_rotation, ref.omega, tol * S) << "draw " << n;  // radii ≥ 0.5: |Ω| ≤ S
    ASSERT_NEAR(k.cosserat_i, ref.w_ij, tol * S) << "draw " << n;
    ASSERT_NEAR(k.cosserat_j, ref.w_ji, tol * S) << "draw " << n;
  }
}

TEST(ContactKinematicsFunction, RollingIsTheCommonPartOfAntitheticCouples) {
  std::mt19937_64 g(12);
  int antithetic = 0, homothetic = 0;
  for (int n = 0; n < draws; ++n) {
    const Pair p = random_pair(g);
    const ContactKinematics k = p.kinematics();
    const double si = k.objective_i, sj = k.objective_j;
    ASSERT_EQ(k.antithetic, si * sj > 0) << "draw " << n;
    // Antithetic ⇔ W_ij and W_ji of opposite sense (s_ij = R_i W_ij, s_ji = -R_j W_ji).
    if (std::abs(k.cosserat_i) > 1e-9 && std::abs(k.cosserat_j) > 1e-9) {
      ASSERT_EQ(k.antithetic, k.cosserat_i * k.cosserat_j < 0) << "draw " << n;
    }
    if (k.antithetic) {
      ++antithetic;
      ASSERT_EQ(std::abs(k.rolling), std::min(std::abs(si), std::abs(sj))) << "draw " << n;
      ASSERT_EQ(std::signbit(k.rolling), std::signbit(si)) << "draw " << n;
      ASSERT_EQ(std::signbit(k.rolling), std::signbit(sj)) << "draw " << n;
    } else {
      ++homothetic;
      ASSERT_EQ(k.rolling, 0.0) << "draw " << n;
    }
  }
  // Both classes occur among the draws.
  EXPECT_GT(antithetic, draws / 10);
  EXPECT_GT(homothetic, draws / 10);
}

TEST(ContactKinematicsFunction, ZeroObjectiveVelocityCountsAsHomothetic) {
  // ω_i = 0 and v_i = v_j: s_ij = 0 exactly, s_ji = -ω_j R_j.
  const ContactKinematics k = contact_kinematics(1.0, 0.7, 0.0, 0.3, 0.2, 0.2, 0.0, 0.05);
  EXPECT_EQ(k.objective_i, 0.0);
  EXPECT_DOUBLE_EQ(k.objective_j, -0.3 * 0.7);
  EXPECT_FALSE(k.antithetic);
  EXPECT_EQ(k.rolling, 0.0);
  EXPECT_DOUBLE_EQ(k.dislocation, 0.3 * 0.7);
}

TEST(ContactKinematicsFunction, SlidingIsSlipOverTheTimeStep) {
  const ContactKinematics k = contact_kinematics(1.0, 1.0, 0.0, 0.0, 0.0, 0.0, 3e-4, 0.05);
  EXPECT_DOUBLE_EQ(k.sliding, 3e-4 / 0.05);
}

// Rigid-body motion v = U + Ω0 z × (x - x_p), ω = Ω0, for touching disks
// (|x_j - x_i| = R_i + R_j): every relative measure vanishes, V_rb is the rigid velocity
// at the branch point x_c = (R_j x_i + R_i x_j)/(R_i + R_j), Ω = Ω0.
Pair rigid_pair(std::mt19937_64& g, double max_overlap, double& omega0, double& vrb_expected) {
  Pair p = random_pair(g, max_overlap);
  const double ux = uniform(g, -1, 1), uy = uniform(g, -1, 1);
  omega0 = uniform(g, -1, 1);
  const double px = uniform(g, -20, 20), py = uniform(g, -20, 20);  // any pivot
  p.vxi = ux - omega0 * (p.yi - py);
  p.vyi = uy + omega0 * (p.xi - px);
  p.vxj = ux - omega0 * (p.yj - py);
  p.vyj = uy + omega0 * (p.xj - px);
  p.wi = p.wj = omega0;
  const double sum = p.ri + p.rj;
  const double xc = (p.rj * p.xi + p.ri * p.xj) / sum, yc = (p.rj * p.yi + p.ri * p.yj) / sum;
  // (z × (x_c - x_p))·t = (x_c - x_p)·n.
  vrb_expected = ux * p.tx + uy * p.ty + omega0 * ((xc - px) * p.nx + (yc - py) * p.ny);
  return p;
}

TEST(ContactKinematicsFunction, RigidBodyMotionOfTouchingPairHasNoRelativeMotion) {
  std::mt19937_64 g(13);
  for (int n = 0; n < draws; ++n) {
    double omega0 = 0, vrb = 0;
    const Pair p = rigid_pair(g, 0.0, omega0, vrb);
    const ContactKinematics k = p.kinematics();
    const double S = p.scale();  // includes |Ω0| |x - x_p| ≲ 40
    ASSERT_NEAR(k.objective_i, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.objective_j, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.rolling, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.dislocation, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.cosserat_i, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.cosserat_j, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.branch_rotation, omega0, tol * S) << "draw " << n;
    ASSERT_NEAR(k.rigid_body, vrb, tol * S) << "draw " << n;
  }
}

// With an overlap δ = R_i + R_j - |x_j - x_i| > 0 the branch vector is shorter than
// R_i + R_j, so Ω = (v_j - v_i)·t/(R_i + R_j) = Ω0 |x_j - x_i|/(R_i + R_j) is not the
// branch's rotation rate Ω0, and the decomposition of a rigidly rotating pair is off by
// O(Ω0 δ): W_ij = W_ji = Ω0 δ/(R_i+R_j), s_ij = R_i Ω0 δ/(R_i+R_j),
// s_ji = -R_j Ω0 δ/(R_i+R_j), V_dis = Ω0 δ (the contact law's v_t, which loads the
// tangential spring). The paper makes the same approximation n ≈ (x_j - x_i)/(R_i+R_j)
// (Eq. n). This test pins the engine's actual behaviour in closed form.
TEST(ContactKinematicsFunction, RigidRotationOfOverlappingPairIsOffByOmegaTimesOverlap) {
  std::mt19937_64 g(14);
  for (int n = 0; n < draws; ++n) {
    double omega0 = 0, vrb = 0;
    const Pair p = rigid_pair(g, 0.2, omega0, vrb);
    const ContactKinematics k = p.kinematics();
    const double S = p.scale();
    const double sum = p.ri + p.rj, delta = p.overlap();
    const double w = omega0 * delta / sum;
    ASSERT_NEAR(k.cosserat_i, w, tol * S) << "draw " << n;
    ASSERT_NEAR(k.cosserat_j, w, tol * S) << "draw " << n;
    ASSERT_NEAR(k.objective_i, p.ri * w, tol * S) << "draw " << n;
    ASSERT_NEAR(k.objective_j, -p.rj * w, tol * S) << "draw " << n;
    ASSERT_NEAR(k.dislocation, omega0 * delta, tol * S) << "draw " << n;
    ASSERT_NEAR(k.branch_rotation, omega0 * p.r / sum, tol * S) << "draw " << n;
    ASSERT_NEAR(k.rigid_body, vrb, tol * S) << "draw " << n;
    ASSERT_FALSE(k.antithetic) << "draw " << n;  // s_ij s_ji = -R_i R_j w² ≤ 0
    ASSERT_EQ(k.rolling, 0.0) << "draw " << n;
  }
}

// Pure rolling: ω_j chosen so that R_i W_ij + R_j W_ji = 0, i.e. s_ij = s_ji:
// ω_j = ((R_i + R_j) Ω - R_i ω_i)/R_j. Then V_dis = 0 and V_roll = s_ij, antithetic.
void make_pure_rolling(Pair& p) {
  const double omega = ((p.vxj - p.vxi) * p.tx + (p.vyj - p.vyi) * p.ty) / (p.ri + p.rj);
  p.wj = ((p.ri + p.rj) * omega - p.ri * p.wi) / p.rj;
}

TEST(ContactKinematicsFunction, PureRollingHasNoDislocation) {
  std::mt19937_64 g(16);
  int checked = 0;
  for (int n = 0; n < draws; ++n) {
    Pair p = random_pair(g);
    make_pure_rolling(p);
    const ContactKinematics k = p.kinematics();
    const double S = p.scale();
    ASSERT_NEAR(k.objective_i, k.objective_j, tol * S) << "draw " << n;
    ASSERT_NEAR(k.dislocation, 0, tol * S) << "draw " << n;
    ASSERT_NEAR(p.contact_law_vt(), 0, tol * S) << "draw " << n;
    ASSERT_NEAR(p.ri * k.cosserat_i + p.rj * k.cosserat_j, 0, tol * S) << "draw " << n;
    if (std::abs(k.objective_i) < 1e-6 * S) continue;  // s = 0 would be homothetic
    ++checked;
    ASSERT_TRUE(k.antithetic) << "draw " << n;
    ASSERT_NEAR(k.rolling, k.objective_i, tol * S) << "draw " << n;
  }
  EXPECT_GT(checked, draws * 9 / 10);
}

// Non-rotating disks: W_ij = W_ji = -Ω, s_ij = -R_i Ω and s_ji = R_j Ω have opposite
// signs: every couple is homothetic and the rolling is exactly 0.
TEST(ContactKinematicsFunction, NonRotatingDisksOnlyMakeHomotheticCouples) {
  std::mt19937_64 g(17);
  for (int n = 0; n < draws; ++n) {
    Pair p = random_pair(g);
    p.wi = p.wj = 0;
    const ContactKinematics k = p.kinematics();
    ASSERT_FALSE(k.antithetic) << "draw " << n;
    ASSERT_EQ(k.rolling, 0.0) << "draw " << n;
    ASSERT_LE(k.objective_i * k.objective_j, 0.0) << "draw " << n;
    ASSERT_EQ(k.cosserat_i, -k.branch_rotation) << "draw " << n;
    ASSERT_EQ(k.cosserat_j, -k.branch_rotation) << "draw " << n;
  }
}

// --- Through the engine ---------------------------------------------------------------------

// A random packing of free disks: a perturbed triangular lattice of spacing 1.92 with
// radii in [0.92, 1.04], so that about half of the neighbours overlap (by at most
// 0.22 < 0.3 × the smaller radius), centred on (cx, cy), x wrapped into [0, L).
std::vector<std::array<double, 3>> random_cluster(std::mt19937_64& g, int nx, int ny, double cx, double cy,
                                                  double length) {
  std::vector<std::array<double, 3>> disks;
  const double a = 1.92, h = a * std::sqrt(3.0) / 2;
  for (int l = 0; l < ny; ++l)
    for (int k = 0; k < nx; ++k) {
      double x = cx + (k - 0.5 * nx + 0.5 * (l % 2)) * a + uniform(g, -0.03, 0.03);
      const double y = cy + (l - 0.5 * ny) * h + uniform(g, -0.03, 0.03);
      x = std::fmod(x + 10 * length, length);
      disks.push_back({x, y, uniform(g, 0.92, 1.04)});
    }
  return disks;
}

void randomise_motion(CellState& st, std::mt19937_64& g, double v, double w) {
  for (std::size_t i = 0; i < st.particles.size(); ++i) {
    st.particles.vx[i] = uniform(g, -v, v);
    st.particles.vy[i] = uniform(g, -v, v);
    st.particles.spin[i] = w > 0 ? uniform(g, -w, w) : 0.0;
  }
}

// Random histories of the touching pairs, in [-1.3, 1.3] × their Coulomb limit, so that
// about a quarter of the contacts slide at the next force evaluation.
void randomise_histories(ShearCell& cell, std::mt19937_64& g) {
  const Particles& p = cell.state().particles;
  NeighborList& list = cell.state().list;
  const ContactParameters& law = cell.scene().material.contact;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) {
      const std::uint32_t j = list.partner[k];
      const double dx = cell.cell().minimum_image(p.x[j] - p.x[i]), dy = p.y[j] - p.y[i];
      const double overlap = p.radius[i] + p.radius[j] - std::sqrt(dx * dx + dy * dy);
      if (overlap <= 0) continue;
      const double limit = law.friction * law.normal_stiffness * overlap / law.tangential_stiffness;
      list.history[k] = uniform(g, -1.3, 1.3) * limit;
    }
}

// The pair of a record, with the geometry recomputed from the cell's positions (minimum
// image along x) and the cell's current velocities.
Pair pair_of(const ShearCell& cell, const ContactRecord& c) {
  const Particles& p = cell.state().particles;
  Pair q;
  q.ri = p.radius[c.i];
  q.rj = p.radius[c.j];
  q.xi = p.x[c.i];
  q.yi = p.y[c.i];
  q.xj = p.x[c.i] + cell.cell().minimum_image(p.x[c.j] - p.x[c.i]);
  q.yj = p.y[c.j];
  q.vxi = p.vx[c.i];
  q.vyi = p.vy[c.i];
  q.vxj = p.vx[c.j];
  q.vyj = p.vy[c.j];
  q.wi = p.spin[c.i];
  q.wj = p.spin[c.j];
  q.finish();
  return q;
}

std::map<std::pair<std::uint32_t, std::uint32_t>, double> histories(const ShearCell& cell) {
  std::map<std::pair<std::uint32_t, std::uint32_t>, double> h;
  const NeighborList& list = cell.state().list;
  for (std::uint32_t i = 0; i + 1 < list.offsets.size(); ++i)
    for (std::uint32_t k = list.offsets[i]; k < list.offsets[i + 1]; ++k) h[{i, list.partner[k]}] = list.history[k];
  return h;
}

// Identities and the contact law's tangential update, record by record, on a random
// packing straddling the periodic seam with random velocities, spins and histories.
TEST(ContactKinematicsEngine, RecordedContactsSatisfyTheIdentities) {
  SceneParameters scene = bare_scene(30);
  scene.material.contact.friction = 0.2;
  const auto& law = scene.material.contact;
  const double dt = scene.integration.time_step;
  std::mt19937_64 g(21);
  CellState st = free_state(random_cluster(g, 10, 8, 0.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.1, 0.1);
  ShearCell cell(scene, std::move(st));
  randomise_histories(cell, g);
  const auto before = histories(cell);
  cell.compute_forces(Recording::contacts);

  std::size_t sliding = 0, across_seam = 0, antithetic = 0;
  double abs_rolling = 0, abs_dislocation = 0, abs_sliding = 0, abs_rigid_body = 0;
  const Particles& p = cell.state().particles;
  for (const ContactRecord& c : cell.contacts()) {
    const Pair q = pair_of(cell, c);
    const ContactKinematics& k = c.kinematics;
    const Reference ref = reference(q);
    const double S = q.scale();
    ASSERT_GT(q.overlap(), 0);
    if (std::abs(p.x[c.j] - p.x[c.i]) > 0.5 * scene.cell.length) ++across_seam;
    EXPECT_NEAR(k.objective_i, q.ri * k.cosserat_i, tol * S);
    EXPECT_NEAR(k.objective_j, -q.rj * k.cosserat_j, tol * S);
    EXPECT_NEAR(k.dislocation, k.objective_i - k.objective_j, tol * S);
    EXPECT_NEAR(k.dislocation, ref.v_t, tol * S);
    EXPECT_NEAR(k.objective_i, ref.s_ij, tol * S);
    EXPECT_NEAR(k.objective_j, ref.s_ji, tol * S);
    EXPECT_NEAR(k.rigid_body, ref.v_rb, tol * S);
    EXPECT_NEAR(k.cosserat_i, ref.w_ij, tol * S);
    EXPECT_NEAR(k.cosserat_j, ref.w_ji, tol * S);
    // The tangential update of the contact law, redone here: predictor, Coulomb
    // correction; V_slid = slip/dt = V_dis - (Δx_t after - before)/dt (Eq. disl3).
    const double h0 = before.at({c.i, c.j});
    const double predicted = h0 + ref.v_t * dt;
    const double limit = law.friction * law.normal_stiffness * q.overlap() / law.tangential_stiffness;
    const double corrected = std::copysign(std::min(limit, std::abs(predicted)), predicted);
    const double htol = tol * (std::abs(h0) + S * dt);
    EXPECT_NEAR(c.tangential_displacement, corrected, htol);
    EXPECT_NEAR(k.sliding, (predicted - corrected) / dt, htol / dt);
    EXPECT_NEAR(k.sliding, k.dislocation - (c.tangential_displacement - h0) / dt, htol / dt);
    EXPECT_EQ(c.sliding, std::abs(predicted) > limit);
    if (!c.sliding) {
      EXPECT_EQ(k.sliding, 0.0);
    }
    sliding += c.sliding ? 1 : 0;
    antithetic += k.antithetic ? 1 : 0;
    abs_rolling += std::abs(k.rolling);
    abs_dislocation += std::abs(k.dislocation);
    abs_sliding += std::abs(k.sliding);
    abs_rigid_body += std::abs(k.rigid_body);
  }
  // The scenario exercises what it claims to.
  const std::size_t n = cell.contacts().size();
  EXPECT_GT(n, 80u);
  EXPECT_GT(sliding, n / 10);
  EXPECT_LT(sliding, n);
  EXPECT_GT(across_seam, 3u);
  EXPECT_GT(antithetic, n / 10);
  // The statistics are the sums over the same contacts, in the same order.
  const ContactStatistics& s = cell.statistics();
  EXPECT_EQ(s.contacts, n);
  EXPECT_EQ(s.antithetic, antithetic);
  EXPECT_NEAR(s.abs_rolling, abs_rolling, 1e-14 * abs_rolling);
  EXPECT_NEAR(s.abs_dislocation, abs_dislocation, 1e-14 * abs_dislocation);
  EXPECT_NEAR(s.abs_sliding, abs_sliding, 1e-14 * abs_sliding);
  EXPECT_NEAR(s.abs_rigid_body, abs_rigid_body, 1e-14 * abs_rigid_body);
  EXPECT_GT(abs_sliding, 0);
}

// The same after the packing has evolved: records of a step() are taken with the
// half-step velocities v_h = v - (dt/2) F/m (the closing half kick comes after).
TEST(ContactKinematicsEngine, RecordsOfAStepUseTheHalfStepVelocities) {
  SceneParameters scene = bare_scene(30);
  scene.material.contact.friction = 0.2;
  scene.material.contact.normal_damping = 0.05;
  scene.material.contact.tangential_damping = 0.01;
  const double h = 0.5 * scene.integration.time_step;
  std::mt19937_64 g(22);
  CellState st = free_state(random_cluster(g, 8, 6, 15.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.05, 0.05);
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  for (int s = 0; s < 30; ++s) cell.step();
  cell.step(Recording::contacts);
  // Undo the closing half kick: half-step velocities.
  ShearCell half = cell;
  Particles& p = half.state().particles;
  for (std::size_t i = 0; i < p.size(); ++i) {
    p.vx[i] -= h * p.fx[i] / p.mass[i];
    p.vy[i] -= h * p.fy[i] / p.mass[i];
    p.spin[i] -= h * p.torque[i] / p.inertia[i];
  }
  ASSERT_GT(cell.contacts().size(), 20u);
  for (const ContactRecord& c : cell.contacts()) {
    const Pair q = pair_of(half, c);
    const Reference ref = reference(q);
    const double S = q.scale();
    // v_h is recovered with a round-off of ε |v|; forces are O(0.1 m): 1e3 ε S covers it.
    const double t = 1e3 * eps * S + 1e-17;
    EXPECT_NEAR(c.kinematics.objective_i, ref.s_ij, t);
    EXPECT_NEAR(c.kinematics.objective_j, ref.s_ji, t);
    EXPECT_NEAR(c.kinematics.dislocation, ref.v_t, t);
    EXPECT_NEAR(c.kinematics.rigid_body, ref.v_rb, t);
    EXPECT_NEAR(c.kinematics.cosserat_i, ref.w_ij, t);
  }
}

// Pure rolling in the engine: no dislocation, no sliding, the tangential spring stays
// unloaded, V_roll = s_ij.
TEST(ContactKinematicsEngine, PureRollingPairLoadsNoSpring) {
  SceneParameters scene = bare_scene(30);
  CellState st = free_state({{10.0, 5.0, 1.0}, {11.1, 6.3, 0.8}}, 1.0);  // r = 1.703: overlap 0.097
  ShearCell cell(scene, std::move(st));
  Particles& p = cell.state().particles;
  p.vx[0] = 0.01;
  p.vy[0] = -0.02;
  p.vx[1] = -0.015;
  p.vy[1] = 0.005;
  p.spin[0] = 0.03;
  Pair q;
  q.ri = p.radius[0];
  q.rj = p.radius[1];
  q.xi = p.x[0];
  q.yi = p.y[0];
  q.xj = p.x[1];
  q.yj = p.y[1];
  q.vxi = p.vx[0];
  q.vyi = p.vy[0];
  q.vxj = p.vx[1];
  q.vyj = p.vy[1];
  q.wi = p.spin[0];
  q.finish();
  ASSERT_GT(q.overlap(), 0);
  make_pure_rolling(q);
  p.spin[1] = q.wj;
  cell.compute_forces(Recording::contacts);
  ASSERT_EQ(cell.contacts().size(), 1u);
  const ContactRecord& c = cell.contacts()[0];
  const double S = q.scale();
  EXPECT_NEAR(c.kinematics.dislocation, 0, tol * S);
  EXPECT_TRUE(c.kinematics.antithetic);
  EXPECT_NEAR(c.kinematics.rolling, c.kinematics.objective_i, tol * S);
  EXPECT_GT(std::abs(c.kinematics.rolling), 1e-3);
  EXPECT_NEAR(c.tangential_displacement, 0, tol * S * scene.integration.time_step);
  EXPECT_EQ(c.kinematics.sliding, 0.0);
  EXPECT_FALSE(c.sliding);
}

// Rotation off: spins stay 0, every recorded couple is homothetic, rolling exactly 0.
TEST(ContactKinematicsEngine, NonRotatingPackingRecordsOnlyHomotheticCouples) {
  SceneParameters scene = bare_scene(30);
  scene.material.rotation = false;
  scene.material.contact.friction = 0.2;
  std::mt19937_64 g(23);
  CellState st = free_state(random_cluster(g, 8, 6, 15.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.05, 0.0);
  ShearCell cell(scene, std::move(st));
  cell.compute_forces();
  std::size_t records = 0;
  for (int s = 0; s < 100; ++s) {
    cell.step(Recording::contacts);
    for (const ContactRecord& c : cell.contacts()) {
      ASSERT_FALSE(c.kinematics.antithetic) << "step " << s;
      ASSERT_EQ(c.kinematics.rolling, 0.0) << "step " << s;
    }
    ASSERT_EQ(cell.statistics().antithetic, 0u);
    ASSERT_EQ(cell.statistics().abs_rolling, 0.0);
    records += cell.contacts().size();
  }
  EXPECT_GT(records, 1000u);
}

// --- Frame invariance ---------------------------------------------------------------------
// Two cells, identical positions and histories; the second has a uniform velocity U and
// a rigid rotation Ω0 added: v → v + U + Ω0 z × (x - x_p), ω → ω + Ω0. The cluster sits
// in the middle of the cell so that the rotation field is continuous over it.
struct FrameChange {
  double ux, uy, omega0, px, py;
};

void check_frame_change(const FrameChange& f, bool expect_exact) {
  SceneParameters scene = bare_scene(60);
  scene.material.contact.friction = 0.2;
  std::mt19937_64 g(24);
  CellState st = free_state(random_cluster(g, 9, 8, 30.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.05, 0.05);
  CellState moved = st;
  Particles& m = moved.particles;
  for (std::size_t i = 0; i < m.size(); ++i) {
    m.vx[i] += f.ux - f.omega0 * (m.y[i] - f.py);
    m.vy[i] += f.uy + f.omega0 * (m.x[i] - f.px);
    m.spin[i] += f.omega0;
  }
  ShearCell a(scene, std::move(st));
  ShearCell b(scene, std::move(moved));
  randomise_histories(a, g);
  b.state().list.history = a.state().list.history;
  a.compute_forces(Recording::contacts);
  b.compute_forces(Recording::contacts);
  ASSERT_EQ(a.contacts().size(), b.contacts().size());
  ASSERT_GT(a.contacts().size(), 80u);
  std::size_t sliding = 0;
  double max_rb_change = 0, max_omega_change = 0;
  for (std::size_t n = 0; n < a.contacts().size(); ++n) {
    const ContactRecord& ca = a.contacts()[n];
    const ContactRecord& cb = b.contacts()[n];
    ASSERT_EQ(ca.i, cb.i);
    ASSERT_EQ(ca.j, cb.j);
    const Pair q = pair_of(a, ca);
    const Pair qb = pair_of(b, cb);
    const double S = qb.scale();
    const double sum = q.ri + q.rj, delta = q.overlap();
    // Expected changes: 0 for a pure translation; with a rotation, the O(Ω0 δ) terms of
    // RigidRotationOfOverlappingPairIsOffByOmegaTimesOverlap.
    const double dw = f.omega0 * delta / sum;
    const ContactKinematics& ka = ca.kinematics;
    const ContactKinematics& kb = cb.kinematics;
    EXPECT_NEAR(kb.objective_i - ka.objective_i, q.ri * dw, tol * S);
    EXPECT_NEAR(kb.objective_j - ka.objective_j, -q.rj * dw, tol * S);
    EXPECT_NEAR(kb.dislocation - ka.dislocation, f.omega0 * delta, tol * S);
    EXPECT_NEAR(kb.cosserat_i - ka.cosserat_i, dw, tol * S);
    EXPECT_NEAR(kb.cosserat_j - ka.cosserat_j, dw, tol * S);
    // The rigid-body velocity and the branch rotation do change, by the frame's.
    const double xc = (q.rj * q.xi + q.ri * q.xj) / sum, yc = (q.rj * q.yi + q.ri * q.yj) / sum;
    const double drb = f.ux * q.tx + f.uy * q.ty + f.omega0 * ((xc - f.px) * q.nx + (yc - f.py) * q.ny);
    EXPECT_NEAR(kb.rigid_body - ka.rigid_body, drb, tol * S);
    EXPECT_NEAR(kb.branch_rotation - ka.branch_rotation, f.omega0 * q.r / sum, tol * S);
    max_rb_change = std::max(max_rb_change, std::abs(kb.rigid_body - ka.rigid_body));
    max_omega_change = std::max(max_omega_change, std::abs(kb.branch_rotation - ka.branch_rotation));
    // Sliding: slip = x - clamp(x) of the predictor x, which moves by ΔV_dis dt, is
    // 1-Lipschitz: |ΔV_slid| ≤ |ΔV_dis|.
    const double dt = scene.integration.time_step;
    const double htol = tol * (std::abs(ca.tangential_displacement) + S * dt) / dt;
    EXPECT_LE(std::abs(kb.sliding - ka.sliding), std::abs(f.omega0) * delta + htol);
    if (expect_exact) {
      EXPECT_NEAR(kb.objective_i, ka.objective_i, tol * S);
      EXPECT_NEAR(kb.objective_j, ka.objective_j, tol * S);
      EXPECT_NEAR(kb.dislocation, ka.dislocation, tol * S);
      EXPECT_NEAR(kb.cosserat_i, ka.cosserat_i, tol * S);
      EXPECT_NEAR(kb.cosserat_j, ka.cosserat_j, tol * S);
      EXPECT_NEAR(kb.rolling, ka.rolling, tol * S);
      EXPECT_NEAR(kb.sliding, ka.sliding, htol);
      EXPECT_NEAR(cb.tangential_displacement, ca.tangential_displacement, htol * dt);
    }
    // The class is unchanged wherever the objective velocities are not ~0.
    const double margin = 100 * tol * S + std::abs(f.omega0) * delta * std::max(q.ri, q.rj);
    if (std::abs(ka.objective_i) > margin && std::abs(ka.objective_j) > margin) {
      EXPECT_EQ(ka.antithetic, kb.antithetic);
      EXPECT_NEAR(kb.rolling, ka.rolling, std::abs(f.omega0) * delta * std::max(q.ri, q.rj) + tol * S);
    }
    sliding += ca.sliding ? 1 : 0;
  }
  EXPECT_GT(sliding, a.contacts().size() / 10);
  EXPECT_GT(max_rb_change, 1e-3);
  if (f.omega0 != 0) {
    EXPECT_GT(max_omega_change, 0.5 * std::abs(f.omega0));
  }
}

TEST(ContactKinematicsEngine, UniformTranslationChangesOnlyTheRigidBodyVelocity) {
  check_frame_change({0.07, -0.04, 0.0, 0.0, 0.0}, true);
}

// With the rotation the relative measures change by the closed-form O(Ω0 δ) terms
// (|Ω0 δ| ≤ 2e-3 × 0.22 here, against velocities of 0.05): the lever arms R_i, R_j of
// the paper (n ≈ (x_j - x_i)/(R_i+R_j)) make the measures objective to O(δ/(R_i+R_j)).
TEST(ContactKinematicsEngine, RigidRotationChangesTheMeasuresOnlyByOmegaTimesOverlap) {
  check_frame_change({0.07, -0.04, 2e-3, 25.0, 3.0}, false);
}

// --- Frictional work = Σ ½ kt (Δx_t before + after) V_slid dt ------------------------------
// A dense cluster with random histories flies apart: contacts slide, stick and open.
// At every step the increment of the total frictional dissipation equals the sum over
// the recorded contacts of ½ kt (Δx_t before + after) V_slid dt (Δx_t before: the
// record of the same pair on the previous step, 0 for a new contact) plus ½ kt Δx_t²
// of the pairs recorded on the previous step and not now (their spring's energy is
// released as heat). Tolerance: 1e-12 of the increment, plus the round-off of the
// difference of two totals, 4 ε × the total.
struct PowerCheck {
  std::size_t steps_with_heat = 0, sliding = 0, released = 0;
};

using RecordMap = std::map<std::pair<std::uint32_t, std::uint32_t>, double>;

RecordMap record_map(const ShearCell& cell) {
  RecordMap r;
  for (const ContactRecord& c : cell.contacts()) r[{c.i, c.j}] = c.tangential_displacement;
  return r;
}

PowerCheck check_frictional_power(ShearCell& cell, int steps) {
  PowerCheck out;
  const double kt = cell.scene().material.contact.tangential_stiffness;
  const double dt = cell.scene().integration.time_step;
  cell.step(Recording::contacts);  // the first records
  RecordMap previous = record_map(cell);
  for (int s = 0; s < steps; ++s) {
    const double heat_before = cell.state().totals.frictional_dissipation;
    cell.step(Recording::contacts);
    const double increment = cell.state().totals.frictional_dissipation - heat_before;
    double expected = 0;
    RecordMap now;
    for (const ContactRecord& c : cell.contacts()) {
      const auto it = previous.find({c.i, c.j});
      const double h0 = it == previous.end() ? 0.0 : it->second;
      expected += 0.5 * kt * (h0 + c.tangential_displacement) * c.kinematics.sliding * dt;
      now[{c.i, c.j}] = c.tangential_displacement;
      out.sliding += c.sliding ? 1 : 0;
    }
    for (const auto& [key, h] : previous)
      if (!now.count(key) && h != 0) {
        expected += 0.5 * kt * h * h;
        ++out.released;
      }
    const double total = cell.state().totals.frictional_dissipation;
    EXPECT_NEAR(increment, expected, 1e-12 * std::abs(expected) + 4 * eps * total) << "step " << s;
    if (expected > 0) ++out.steps_with_heat;
    previous = std::move(now);
  }
  return out;
}

TEST(ContactKinematicsEngine, FrictionalWorkIsTangentialForceTimesSlidingVelocity) {
  SceneParameters scene = bare_scene(30);
  scene.material.contact.friction = 0.2;
  scene.material.contact.normal_damping = 0.05;
  scene.material.contact.tangential_damping = 0.01;
  std::mt19937_64 g(25);
  CellState st = free_state(random_cluster(g, 8, 6, 15.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.05, 0.1);
  ShearCell cell(scene, std::move(st));
  randomise_histories(cell, g);
  cell.compute_forces();
  const PowerCheck r = check_frictional_power(cell, 300);
  EXPECT_GT(r.steps_with_heat, 50u);
  EXPECT_GT(r.sliding, 100u);
  EXPECT_GT(r.released, 10u);
}

// --- Mean Cosserat rotation per disk -------------------------------------------------------
TEST(ContactKinematicsEngine, MeanCosseratRotationIsTheMeanOverEachDisksContacts) {
  SceneParameters scene = bare_scene(20);
  // Five contacts: 0-1 (across the seam), 0-2, 0-3, 1-4, 2-6; disk 5 alone.
  CellState st = free_state({{0.4, 5.0, 1.0},
                             {18.8, 5.7, 0.9},
                             {1.9, 6.3, 1.0},
                             {1.4, 3.6, 0.8},
                             {18.6, 3.9, 0.95},
                             {10.0, 10.0, 1.0},
                             {3.3, 7.6, 1.0}},
                            1.0);
  std::mt19937_64 g(26);
  randomise_motion(st, g, 0.05, 0.05);
  ShearCell cell(scene, std::move(st));
  cell.compute_forces(Recording::contacts);

  // Independently: all pairs, minimum image, r < R_i + R_j.
  const Particles& p = cell.state().particles;
  const double L = scene.cell.length;
  std::vector<double> sum(p.size(), 0.0);
  std::vector<int> count(p.size(), 0);
  int seam_contacts = 0;
  for (std::size_t i = 0; i < p.size(); ++i)
    for (std::size_t j = i + 1; j < p.size(); ++j) {
      double dx = p.x[j] - p.x[i];
      if (dx > 0.5 * L) dx -= L;
      if (dx < -0.5 * L) dx += L;
      const double dy = p.y[j] - p.y[i];
      const double r = std::hypot(dx, dy);
      if (r >= p.radius[i] + p.radius[j]) continue;
      if (std::abs(p.x[j] - p.x[i]) > 0.5 * L) ++seam_contacts;
      const double tx = -dy / r, ty = dx / r;
      const double omega = ((p.vx[j] - p.vx[i]) * tx + (p.vy[j] - p.vy[i]) * ty) / (p.radius[i] + p.radius[j]);
      sum[i] += p.spin[i] - omega;
      sum[j] += p.spin[j] - omega;
      ++count[i];
      ++count[j];
    }
  ASSERT_EQ(seam_contacts, 1);
  ASSERT_EQ(cell.contacts().size(), 5u);
  const std::vector<double>& w = cell.mean_cosserat_rotation();
  ASSERT_EQ(w.size(), p.size());
  int many = 0;
  for (std::size_t i = 0; i < p.size(); ++i) {
    const double expected = count[i] > 0 ? sum[i] / count[i] : 0.0;
    EXPECT_NEAR(w[i], expected, 1e-15) << "disk " << i;  // velocities ≤ 0.07: tolerance 64 ε × 0.07
    if (count[i] >= 2) ++many;
  }
  EXPECT_EQ(w[5], 0.0);  // the lone disk
  EXPECT_GE(many, 3);

  // Only steps that list contacts update it.
  const std::vector<double> listed = w;
  cell.state().particles.spin[2] += 0.5;
  cell.compute_forces(Recording::statistics);
  EXPECT_EQ(cell.mean_cosserat_rotation(), listed);
  cell.compute_forces(Recording::contacts);
  EXPECT_NEAR(cell.mean_cosserat_rotation()[2] - listed[2], 0.5, 1e-15);
}

// --- Kinematics off --------------------------------------------------------------------------
TEST(ContactKinematicsEngine, OffLeavesRecordsAndStatisticsAtZero) {
  SceneParameters scene = bare_scene(30);
  scene.output.contact_kinematics = false;
  std::mt19937_64 g(27);
  CellState st = free_state(random_cluster(g, 8, 6, 15.0, 0.0, scene.cell.length), 1.0);
  randomise_motion(st, g, 0.05, 0.05);
  ShearCell cell(scene, std::move(st));
  randomise_histories(cell, g);
  cell.compute_forces(Recording::contacts);
  ASSERT_GT(cell.contacts().size(), 20u);
  EXPECT_GT(cell.statistics().sliding, 0u);
  for (const ContactRecord& c : cell.contacts()) {
    const ContactKinematics& k = c.kinematics;
    EXPECT_EQ(k.objective_i, 0.0);
    EXPECT_EQ(k.objective_j, 0.0);
    EXPECT_EQ(k.rigid_body, 0.0);
    EXPECT_EQ(k.cosserat_i, 0.0);
    EXPECT_EQ(k.rolling, 0.0);
    EXPECT_EQ(k.dislocation, 0.0);
    EXPECT_EQ(k.sliding, 0.0);
    EXPECT_FALSE(k.antithetic);
  }
  const ContactStatistics& s = cell.statistics();
  EXPECT_EQ(s.abs_rolling, 0.0);
  EXPECT_EQ(s.abs_dislocation, 0.0);
  EXPECT_EQ(s.abs_sliding, 0.0);
  EXPECT_EQ(s.abs_rigid_body, 0.0);
  EXPECT_EQ(s.antithetic, 0u);
}

}  // namespace
