// Saturation in the null space: the torque goes through an independent forward-dynamics route (a full-pivot LU of
// dynmodel's H), the task through the tip Jacobian of kinmodel; without limits SNS is (16) with its null-space term
// (explicit pseudoinverse and projector); with them every bound holds, the task is met in full while it fits and
// scaled down (J qdd = s a) when it does not; a simulated run stays inside its limits on a fine re-sampling while the
// plain control (16) leaves them. One instantiation: double, dynamic N.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/control/sns.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using Params = SnsParams<double>;

namespace {

struct State {
  Modeld model;
  VectorXd q, qd;
  TaskReference<double> ref;
  MatrixXd H, J;
  VectorXd nle;
  Vector2d a;  ///< the bracket of (16) with Kp = 64, Kv = 16
};

State random_state(int n, std::mt19937& rng) {
  State s{harness::random_model(n, rng), harness::random_vector(n, rng, 1.5), harness::random_vector(n, rng, 1.0), {},
      {}, {},
          {}, {}};
  s.ref.x = harness::random_vector(2, rng, 1.0);
  s.ref.xd = harness::random_vector(2, rng, 1.0);
  s.ref.xdd = harness::random_vector(2, rng, 1.0);
  Data<double> d(s.model);
  dynmodel(s.model, d, s.q, s.qd);
  s.H = d.H;
  s.nle = d.h + s.model.B() * s.qd + d.g;
  s.J = d.J;
  const Vector2d x = harness::joint<double>(s.model, s.q, n);
  s.a = s.ref.xdd + 16 * (s.ref.xd - d.J * s.qd) + 64 * (s.ref.x - x) - d.Jd * s.qd;
  return s;
}

Params gains() {
  Params p;
  p.Kp = 64;
  p.Kv = 16;
  return p;
}

VectorXd applied_qdd(const State& s, SnsControl<double>& c) {
  VectorXd tau(s.model.n());
  c.compute(0.0, s.q, s.qd, s.ref, tau);
  return s.H.fullPivLu().solve(tau - s.nle);
}

/// The largest amount by which qdd leaves [lower, upper] (0 inside).
double excess(const VectorXd& qdd, const VectorXd& lower, const VectorXd& upper) {
  return std::max(0.0, std::max((qdd - upper).maxCoeff(), (lower - qdd).maxCoeff()));
}

}  // namespace

TEST_CASE("SNS without limits is (16) with its null-space term") {
  std::mt19937 rng(5);
  for (int n : {3, 6}) {
    const State s = random_state(n, rng);
    Params p = gains();
    p.null_damping = 1.5;
    SnsControl<double> c(s.model, p);
    const VectorXd qdd = applied_qdd(s, c);
    const MatrixXd Jp = s.J.completeOrthogonalDecomposition().pseudoInverse();
    const VectorXd expected = Jp * s.a + (MatrixXd::Identity(n, n) - Jp * s.J) * (-1.5 * s.qd);
    CHECK((qdd - expected).norm() <= 1e-9 * (1 + expected.norm()));
    CHECK(c.scale() == 1.0);
    CHECK(c.saturated() == 0);
  }
}

TEST_CASE("SNS: acceleration and torque limits hold; the task is met while it fits and scaled when it does not") {
  std::mt19937 rng(9);
  int saturating = 0, scaled = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 4 + trial % 4;
    const State s = random_state(n, rng);
    const MatrixXd Jp = s.J.completeOrthogonalDecomposition().pseudoInverse();
    const VectorXd plain = Jp * s.a;
    Params p = gains();
    // a budget below the least-norm solution's largest joint: some joint must saturate
    p.qdd_max = VectorXd::Constant(n, (0.3 + 0.6 * (trial % 5) / 4.0) * plain.cwiseAbs().maxCoeff());
    SnsControl<double> c(s.model, p);
    const VectorXd qdd = applied_qdd(s, c);
    CHECK(excess(qdd, -p.qdd_max, p.qdd_max) <= 1e-9 * p.qdd_max(0));
    CHECK(c.scale() >= 0.0);
    CHECK(c.scale() <= 1.0);
    CHECK((s.J * qdd - c.scale() * s.a).norm() <= 1e-9 * (1 + s.a.norm()));
    CHECK(c.saturated() >= 1);
    saturating += c.scale() == 1.0;
    scaled += c.scale() < 1.0;
    // torque limits: the torque never exceeds them, the task still met or scaled
    const VectorXd tau_plain = s.H * plain + s.nle;
    Params pt = gains();
    // below the plain torque, above what holds the arm (qdd = 0 fits: a scaled task always exists)
    pt.tau_max = (0.8 * tau_plain.cwiseAbs()).cwiseMax(1.2 * s.nle.cwiseAbs()) + VectorXd::Constant(n, 1e-3);
    SnsControl<double> ct(s.model, pt);
    VectorXd tau(n);
    ct.compute(0.0, s.q, s.qd, s.ref, tau);
    CHECK((tau.cwiseAbs() - pt.tau_max).maxCoeff() <= 1e-9 * pt.tau_max.maxCoeff());
    const VectorXd qdd_t = s.H.fullPivLu().solve(tau - s.nle);
    CHECK((s.J * qdd_t - ct.scale() * s.a).norm() <= 1e-9 * (1 + s.a.norm()));
  }
  CHECK(saturating > 0);  // both branches were taken
  CHECK(scaled > 0);
}

TEST_CASE("SNS: a simulated run never crosses its position and speed limits; the tip error stays zero") {
  const Modeld arm = Modeld::uniform(4, 0.5, 1.0, 0.0);
  VectorXd q0(4);
  q0 << 0.6, 0.5, 0.4, 0.3;
  const VectorXd zero = VectorXd::Zero(4);
  Data<double> d(arm);
  kinmodel(arm, d, q0, zero);
  LineParams<double> lp;
  lp.x0 = d.x;
  lp.x1 = d.x + Vector2d(-0.6, -0.5);
  lp.T = 1.5;
  const sim::TaskFunction task = LineTask<double>(lp);
  sim::Options o;
  o.t_end = 2.0;
  o.dt = 5e-4;  // 4001 samples: the fine re-sampling
  Params p = gains();
  p.q_min = VectorXd::Constant(4, -2.0);
  p.q_max = VectorXd::Constant(4, 2.0);
  p.q_max(1) = 0.7;  // (16) bends joint 2 beyond this one
  p.q_min(3) = 0.05;
  p.qd_max = VectorXd::Constant(4, 2.0);
  p.qdd_max = VectorXd::Constant(4, 40.0);
  p.null_damping = 2.0;
  PseudoinverseParams<double> pp;
  pp.Kp = 64;
  pp.Kv = 16;
  pp.null_damping = 2.0;
  PseudoinverseControl<double> plain_c(arm, pp);
  const sim::Result plain = sim::simulate(
      arm, [&](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& r, VectorXd& tau) {
        plain_c.compute(t, q, qd, r, tau);
      },
      task, q0, zero, o);
  REQUIRE(plain.q.col(1).maxCoeff() > p.q_max(1) + 0.05);  // the limits matter
  SnsControl<double> c(arm, p);
  double min_scale = 1.0;
  const sim::Result r = sim::simulate(
      arm, [&](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& ref, VectorXd& tau) {
        c.compute(t, q, qd, ref, tau);
        min_scale = std::min(min_scale, c.scale());
      },
      task, q0, zero, o);
  REQUIRE(r.t.size() == 4001);
  for (int i = 0; i < 4; ++i) {
    CHECK(r.q.col(i).maxCoeff() <= p.q_max(i));
    CHECK(r.q.col(i).minCoeff() >= p.q_min(i));
    CHECK(r.qd.col(i).cwiseAbs().maxCoeff() <= p.qd_max(i));
  }
  CHECK(min_scale == 1.0);  // the task fits all along: then its error stays at the integrator's level
  CHECK(r.error.rowwise().norm().maxCoeff() <= 1e-7);
  CHECK(r.q.col(1).maxCoeff() > p.q_max(1) - 0.05);  // the limit was reached, not avoided by luck
}

TEST_CASE("SNS: bad limits are refused by name") {
  const Modeld arm = Modeld::uniform(3, 0.5, 1.0, 0.0);
  Params p;
  p.q_min = VectorXd::Constant(3, -1.0);
  p.q_max = VectorXd::Constant(3, 1.0);
  p.q_max(2) = -1.5;
  CHECK_THROWS_WITH(SnsControl<double>(arm, p), Catch::Contains("q_max[2]"));
  p = Params{};
  p.qd_max = VectorXd::Constant(3, -1.0);
  CHECK_THROWS_WITH(SnsControl<double>(arm, p), Catch::Contains("qd_max"));
  p = Params{};
  p.tau_max = VectorXd::Constant(2, 1.0);
  CHECK_THROWS_WITH(SnsControl<double>(arm, p), Catch::Contains("tau_max"));
}
