// The simulator's own solver settings: the inline vector operations against SUNDIALS's serial ones, the
// fixed-point iteration limit, and the state-only recording of Options::record_torques.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::VectorXd;

namespace {

/// A serial vector of length n with its own data, filled with numbers of mixed sign and magnitude.
struct Vec {
  Vec(sunindextype n, std::mt19937& rng, SUNContext ctx) : v(N_VNew_Serial(n, ctx)) {
    std::uniform_real_distribution<double> u(-1, 1);
    for (sunindextype i = 0; i < n; ++i) NV_Ith_S(v, i) = u(rng) * std::pow(10.0, 3 * u(rng));
  }
  ~Vec() { N_VDestroy(v); }
  Vec(const Vec&) = delete;
  Vec& operator=(const Vec&) = delete;
  double operator[](sunindextype i) const { return NV_Ith_S(v, i); }
  N_Vector v;
};

/// |a - b| within 4 ulps of the terms' magnitude `scale` (the loops may fuse a multiply and an add).
void check_close(double a, double b, double scale) {
  REQUIRE(std::abs(a - b) <= 4 * std::numeric_limits<double>::epsilon() * scale);
}

struct Context {
  Context() { REQUIRE(SUNContext_Create(nullptr, &ctx) == 0); }
  ~Context() { SUNContext_Free(&ctx); }
  SUNContext ctx = nullptr;
};

/// The paper's example 1: a 5-R arm along a line under control (16), 10 s (the run of bench/sim_loop).
struct Line5r {
  Modeld model = Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  VectorXd q0 = (VectorXd(5) << 1.4, -0.5, -0.6, -0.5, -0.4).finished();
  LineTask<double> task{line(model, q0)};
  PseudoinverseControl<double> control{model, gains()};

  static LineParams<double> line(const Modeld& model, const VectorXd& q0) {
    Data<double> data(model);
    LineParams<double> p;
    p.x0 = fast_kinematics(model, data, q0, VectorXd::Zero(5)).x;
    p.x1 = Eigen::Vector2d(0.75, 0.55);
    p.T = 2.0;
    p.t0 = 0.25;
    return p;
  }
  static PseudoinverseParams<double> gains() {
    PseudoinverseParams<double> p;
    p.Kp = 400.0;
    p.Kv = 40.0;
    p.null_damping = 2.0;
    return p;
  }
  sim::Result run(const sim::Options& o) {
    return sim::simulate(
        model,
        [this](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& ref, VectorXd& tau) {
          control.compute(t, q, qd, ref, tau);
        },
        [this](double t, sim::Reference& ref) { task(t, ref); }, q0, VectorXd::Zero(5), o);
  }
};

sim::Options ten_seconds() {
  sim::Options o;
  o.t_end = 10.0;
  o.dt = 0.01;
  return o;
}

}  // namespace

TEST_CASE("the inline vector operations equal SUNDIALS's serial ones, also in place", "[sim][solver]") {
  Context c;
  std::mt19937 rng(7);
  for (const sunindextype n : {1, 4, 10, 61}) {
    Vec x(n, rng, c.ctx), y(n, rng, c.ctx), w(n, rng, c.ctx), z(n, rng, c.ctx), ref(n, rng, c.ctx);
    for (const auto& [a, b] : std::vector<std::pair<double, double>>{{1, 1}, {1, -1}, {-1, 1}, {0.3, -2.5}, {0, 7}}) {
      N_VLinearSum_Serial(a, x.v, b, y.v, ref.v);
      sim::detail::linear_sum(a, x.v, b, y.v, z.v);
      for (sunindextype i = 0; i < n; ++i) check_close(z[i], ref[i], std::abs(a * x[i]) + std::abs(b * y[i]));
      N_VScale_Serial(1.0, y.v, z.v);  // z = y, then z = a x + b z in place
      sim::detail::linear_sum(a, x.v, b, z.v, z.v);
      for (sunindextype i = 0; i < n; ++i) check_close(z[i], ref[i], std::abs(a * x[i]) + std::abs(b * y[i]));
    }
    N_VScale_Serial(-0.7, x.v, ref.v);
    sim::detail::scale(-0.7, x.v, z.v);
    for (sunindextype i = 0; i < n; ++i) REQUIRE(z[i] == ref[i]);
    const double norm = N_VWrmsNorm_Serial(x.v, w.v);
    double scale = 0;
    for (sunindextype i = 0; i < n; ++i) scale += (x[i] * w[i]) * (x[i] * w[i]);
    check_close(sim::detail::wrms_norm(x.v, w.v), norm, n * std::sqrt(scale / n));

    // linear combination of 3 vectors, into a fresh vector and into X[0]; scale-add-multi into Z and into Y
    std::vector<double> k{0.5, -1.25, 3.0};
    N_Vector X[3] = {x.v, y.v, w.v};
    N_VLinearCombination_Serial(3, k.data(), X, ref.v);
    sim::detail::linear_combination(3, k.data(), X, z.v);
    auto bound = [&](sunindextype i) { return std::abs(k[0] * x[i]) + std::abs(k[1] * y[i]) + std::abs(k[2] * w[i]); };
    for (sunindextype i = 0; i < n; ++i) check_close(z[i], ref[i], 2 * bound(i));
    N_VScale_Serial(1.0, x.v, z.v);
    N_Vector Xz[3] = {z.v, y.v, w.v};
    sim::detail::linear_combination(3, k.data(), Xz, z.v);
    for (sunindextype i = 0; i < n; ++i) check_close(z[i], ref[i], 2 * bound(i));

    Vec y2(n, rng, c.ctx), r2(n, rng, c.ctx), z2(n, rng, c.ctx);
    N_Vector Y[2] = {y.v, y2.v}, R[2] = {ref.v, r2.v}, Z[2] = {z.v, z2.v};
    N_VScaleAddMulti_Serial(2, k.data(), x.v, Y, R);
    sim::detail::scale_add_multi(2, k.data(), x.v, Y, Z);
    for (sunindextype i = 0; i < n; ++i) {
      check_close(z[i], ref[i], std::abs(k[0] * x[i]) + std::abs(y[i]));
      check_close(z2[i], r2[i], std::abs(k[1] * x[i]) + std::abs(y2[i]));
    }
    sim::detail::scale_add_multi(2, k.data(), x.v, Y, Y);  // in place
    for (sunindextype i = 0; i < n; ++i) check_close(y2[i], r2[i], std::abs(k[1] * x[i]) + std::abs(r2[i]));
  }
}

TEST_CASE("the augmented state's norm is the largest of its blocks' norms, only while an integration sets it",
          "[sim][solver]") {
  Context c;
  std::mt19937 rng(11);
  const sunindextype d = 10, blocks = 4;
  Vec x(d * blocks, rng, c.ctx), w(d * blocks, rng, c.ctx);
  double largest = 0;
  for (sunindextype b = 0; b < blocks; ++b) {  // each block's norm, by SUNDIALS's serial norm on a copy
    Vec xb(d, rng, c.ctx), wb(d, rng, c.ctx);
    for (sunindextype i = 0; i < d; ++i) {
      NV_Ith_S(xb.v, i) = x[b * d + i];
      NV_Ith_S(wb.v, i) = w[b * d + i];
    }
    largest = std::max(largest, N_VWrmsNorm_Serial(xb.v, wb.v));
  }
  const double whole = N_VWrmsNorm_Serial(x.v, w.v);
  REQUIRE(largest > 1.1 * whole);  // the blocks differ: the two norms are told apart
  CHECK(sim::detail::block_wrms_norm(x.v, w.v) == Approx(whole).epsilon(1e-14));  // no integration under way
  {
    const sim::detail::NormBlocks outer(d);
    CHECK(sim::detail::block_wrms_norm(x.v, w.v) == Approx(largest).epsilon(1e-14));
    {
      const sim::detail::NormBlocks inner(0);  // a plain integration inside a right-hand side
      CHECK(sim::detail::block_wrms_norm(x.v, w.v) == Approx(whole).epsilon(1e-14));
    }
    CHECK(sim::detail::block_wrms_norm(x.v, w.v) == Approx(largest).epsilon(1e-14));
  }
  CHECK(sim::detail::block_wrms_norm(x.v, w.v) == Approx(whole).epsilon(1e-14));
}

TEST_CASE("the block linear solver solves every block with the one factorisation of its matrix", "[sim][solver]") {
  Context c;
  const sunindextype d = 6;
  const int blocks = 3;
  Eigen::MatrixXd M = Eigen::MatrixXd::Random(d, d) + 4 * Eigen::MatrixXd::Identity(d, d);
  SUNMatrix A = SUNDenseMatrix(d, d, c.ctx);
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(A), d, d) = M;
  SUNLinearSolver S = sim::detail::make_dense_solver(d, c.ctx);
  REQUIRE(S);
  std::mt19937 rng(3);
  Vec b(d * blocks, rng, c.ctx), x(d * blocks, rng, c.ctx);
  REQUIRE(SUNLinSolSetup(S, A) == SUNLS_SUCCESS);
  REQUIRE(SUNLinSolSolve(S, A, x.v, b.v, 0.0) == SUNLS_SUCCESS);
  const Eigen::Map<const Eigen::MatrixXd> B(NV_DATA_S(b.v), d, blocks), X(NV_DATA_S(x.v), d, blocks);
  CHECK((M * X - B).norm() <= 1e-13 * B.norm());
  Vec odd(d * blocks + 1, rng, c.ctx);  // not a whole number of blocks: refused, nothing written
  CHECK(SUNLinSolSolve(S, A, odd.v, odd.v, 0.0) == SUNLS_ILL_INPUT);
  M.col(2).setZero();  // singular: SUNDIALS's recoverable failure, naming the column
  Eigen::Map<Eigen::MatrixXd>(SUNDenseMatrix_Data(A), d, d) = M;
  CHECK(SUNLinSolSetup(S, A) == SUNLS_LUFACT_FAIL);
  CHECK(SUNLinSolLastFlag(S) == 3);
  SUNLinSolFree(S);
  SUNMatDestroy(A);
}

TEST_CASE("record_torques = false records the same states and leaves tau, tau_applied, qdd empty", "[sim][solver]") {
  Line5r s;
  sim::Options o = ten_seconds();
  const sim::Result full = s.run(o);
  o.record_torques = false;
  const sim::Result states = s.run(o);
  // the samples do not touch the integration: the same steps, the same states bit for bit
  REQUIRE(states.stats.steps == full.stats.steps);
  REQUIRE(states.stats.rhs_evals == full.stats.rhs_evals);
  REQUIRE(states.size() == 1001);
  REQUIRE(states.t == full.t);
  REQUIRE(states.q == full.q);
  REQUIRE(states.qd == full.qd);
  REQUIRE(states.x == full.x);
  REQUIRE(states.xd == full.xd);
  REQUIRE(states.x_ref == full.x_ref);
  REQUIRE(states.error == full.error);
  REQUIRE(states.tau.cols() == 0);
  REQUIRE(states.qdd.cols() == 0);
  REQUIRE(states.tau_applied.cols() == 0);
  REQUIRE(full.tau.cols() == 5);
  REQUIRE(states.stats.controller_calls == full.stats.controller_calls - 1001);  // none at the samples
}

TEST_CASE("fixed_point_iterations bounds CVODE's iterations per step and is checked", "[sim][solver]") {
  Line5r s;
  sim::Options o = ten_seconds();
  // the reference: the same run at tolerances 1e5 times tighter
  sim::Options tight = o;
  tight.rtol = 1e-13;
  tight.atol = 1e-15;
  const sim::Result ref = s.run(tight);
  for (const long k : {2L, 3L, 5L}) {
    o.fixed_point_iterations = k;
    const sim::Result r = s.run(o);
    const long attempts = r.stats.steps + r.stats.error_test_failures + r.stats.nonlinear_conv_failures;
    CHECK(r.stats.nonlinear_iterations <= k * attempts);
    // every setting meets the tolerances: rtol 1e-8 on angles of order 1 rad, over 10 s (1 iteration does not:
    // it needs 400 000 steps and still misses by 8e-7)
    INFO("fixed_point_iterations " << k << ": steps " << r.stats.steps << ", error " << (r.q - ref.q).cwiseAbs().maxCoeff());
    CHECK((r.q - ref.q).cwiseAbs().maxCoeff() < 1e-8);
  }
  o.fixed_point_iterations = 0;
  REQUIRE_THROWS_WITH(s.run(o), Catch::Contains("fixed_point_iterations"));
}
