// Controllers: each one checked against the law it claims, through an independent forward-dynamics route
// (the torque applied to the arm, qdd = H^{-1}(tau - h - B qd - g) by a full-pivot LU) and, where the controller
// solves an optimisation, against the KKT system of that optimisation.
#include <catch2/catch.hpp>

#include <random>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

struct State {
  VectorXd q, qd;
  TaskReference<double> ref;
};

State random_state(int n, std::mt19937& rng) {
  State s{harness::random_vector(n, rng, 1.5), harness::random_vector(n, rng, 1.0), {}};
  s.ref.x = harness::random_vector(2, rng, 1.0);
  s.ref.xd = harness::random_vector(2, rng, 1.0);
  s.ref.xdd = harness::random_vector(2, rng, 1.0);
  return s;
}

/// The arm's answer to tau.
VectorXd arm_qdd(const Modeld& model, const State& s, const VectorXd& tau) {
  Data<double> d(model);
  dynmodel(model, d, s.q, s.qd);
  return d.H.fullPivLu().solve(tau - d.h - model.B() * s.qd - d.g);
}

/// The bracket of eq. (16), from the reference routes: x by summing links, J and Jd by kinmodel.
Vector2d task_accel(const Modeld& model, const State& s, double kp, double kv) {
  Data<double> d(model);
  kinmodel(model, d, s.q, s.qd);
  const Vector2d x = harness::joint<double>(model, s.q, model.n());
  return s.ref.xdd + kv * (s.ref.xd - d.J * s.qd) + kp * (s.ref.x - x) - d.Jd * s.qd;
}

MatrixXd jacobian(const Modeld& model, const VectorXd& q) {
  Data<double> d(model);
  kinmodel(model, d, q, VectorXd::Zero(model.n()));
  return d.J;
}

}  // namespace

TEST_CASE("control (16) realises the commanded task acceleration; the null-space term does not disturb it") {
  std::mt19937 rng(1);
  for (int n : {2, 3, 5, 8}) {
    const Modeld model = harness::random_model(n, rng);
    const State s = random_state(n, rng);
    const Vector2d a = task_accel(model, s, 64, 16);
    const MatrixXd J = jacobian(model, s.q);
    VectorXd tau(n);
    PseudoinverseControl<double> c(model, harness::gains<PseudoinverseParams<double>>(64, 16));
    c.compute(0.0, s.q, s.qd, s.ref, tau);
    const VectorXd qdd = arm_qdd(model, s, tau);
    CHECK((J * qdd - a).norm() <= 1e-9 * (1 + a.norm()));
    // The pseudoinverse solution is the least-norm one: it lies in the row space of J.
    const MatrixXd Jpinv = J.completeOrthogonalDecomposition().pseudoInverse();
    CHECK((qdd - Jpinv * a).norm() <= 1e-8 * (1 + qdd.norm()));

    auto ns = harness::gains<PseudoinverseParams<double>>(64, 16);
    ns.null_damping = 3.0;
    ns.criterion_gain = 0.7;
    ns.criterion = gradient_of(Manipulability<double>(model));
    PseudoinverseControl<double> cn(model, ns);
    cn.compute(0.0, s.q, s.qd, s.ref, tau);
    const VectorXd qdd_n = arm_qdd(model, s, tau);
    CHECK((J * qdd_n - a).norm() <= 1e-9 * (1 + a.norm()));
    if (n > 2) {  // the self-motion changed by (I - J^+ J) xi
      VectorXd grad(n);
      Manipulability<double>(model).gradient(s.q, grad);
      const VectorXd xi = -3.0 * s.qd + 0.7 * grad;
      const VectorXd expected = qdd + (MatrixXd::Identity(n, n) - Jpinv * J) * xi;
      CHECK((qdd_n - expected).norm() <= 1e-8 * (1 + expected.norm()));
    }
  }
}

TEST_CASE("damped least squares equals (16) away from singularities and stays finite at one") {
  std::mt19937 rng(2);
  const Modeld model = harness::random_model(4, rng);
  State s = random_state(4, rng);
  s.q << 0.3, 0.8, 0.9, 0.7;  // well away from a singularity
  VectorXd t1(4), t2(4);
  PseudoinverseControl<double>(model).compute(0.0, s.q, s.qd, s.ref, t1);
  DampedLeastSquaresControl<double> dls(model);
  dls.compute(0.0, s.q, s.qd, s.ref, t2);
  CHECK(dls.lambda2() == 0.0);
  CHECK((t1 - t2).norm() <= 1e-12 * (1 + t1.norm()));

  s.q.setZero();  // stretched
  CHECK_THROWS_AS(PseudoinverseControl<double>(model).compute(0.0, s.q, s.qd, s.ref, t1), SingularityError);
  CHECK_THROWS_WITH(PseudoinverseControl<double>(model).compute(0.0, s.q, s.qd, s.ref, t1),
                    Catch::Contains("singular configuration"));
  dls.compute(0.0, s.q, s.qd, s.ref, t2);
  CHECK(dls.lambda2() == Approx(0.01));
  CHECK(t2.allFinite());
}

TEST_CASE("operational-space control: the task is exact and qdd is the inertia-weighted least-norm solution") {
  std::mt19937 rng(3);
  for (int n : {3, 6}) {
    const Modeld model = harness::random_model(n, rng);
    const State s = random_state(n, rng);
    const Vector2d a = task_accel(model, s, 50, 14);
    const MatrixXd J = jacobian(model, s.q);
    Data<double> d(model);
    dynmodel(model, d, s.q, s.qd);
    VectorXd tau(n);
    OperationalSpaceControl<double>(model, harness::gains<OperationalSpaceParams<double>>(50, 14))
        .compute(0.0, s.q, s.qd, s.ref, tau);
    const VectorXd qdd = arm_qdd(model, s, tau);
    // KKT of min 1/2 qdd^T H qdd subject to J qdd = a.
    MatrixXd K = MatrixXd::Zero(n + 2, n + 2);
    K.topLeftCorner(n, n) = d.H;
    K.topRightCorner(n, 2) = J.transpose();
    K.bottomLeftCorner(2, n) = J;
    VectorXd rhs = VectorXd::Zero(n + 2);
    rhs.tail(2) = a;
    const VectorXd sol = K.fullPivLu().solve(rhs);
    CHECK((qdd - sol.head(n)).norm() <= 1e-8 * (1 + qdd.norm()));

    auto ns = harness::gains<OperationalSpaceParams<double>>(50, 14);
    ns.null_damping = 2.0;
    VectorXd tau_n(n);
    OperationalSpaceControl<double>(model, ns).compute(0.0, s.q, s.qd, s.ref, tau_n);
    CHECK((J * arm_qdd(model, s, tau_n) - a).norm() <= 1e-9 * (1 + a.norm()));
    CHECK((tau_n - tau).norm() > 1e-6);
  }
}

TEST_CASE("minimum-torque control gives the least-norm torque that realises the task acceleration") {
  std::mt19937 rng(4);
  for (int n : {3, 5}) {
    const Modeld model = harness::random_model(n, rng);
    const State s = random_state(n, rng);
    const Vector2d a = task_accel(model, s, 30, 11);
    const MatrixXd J = jacobian(model, s.q);
    Data<double> d(model);
    dynmodel(model, d, s.q, s.qd);
    VectorXd tau(n);
    MinimumTorqueControl<double>(model, harness::gains<MinimumTorqueParams<double>>(30, 11))
        .compute(0.0, s.q, s.qd, s.ref, tau);
    CHECK((J * arm_qdd(model, s, tau) - a).norm() <= 1e-9 * (1 + a.norm()));
    // KKT of min 1/2 |tau|^2 subject to W tau = c, W = J H^{-1}, c = a + W (h + B qd + g).
    const MatrixXd W = J * d.H.inverse();
    const VectorXd c = a + W * (d.h + model.B() * s.qd + d.g);
    MatrixXd K = MatrixXd::Zero(n + 2, n + 2);
    K.topLeftCorner(n, n).setIdentity();
    K.topRightCorner(n, 2) = W.transpose();
    K.bottomLeftCorner(2, n) = W;
    VectorXd rhs = VectorXd::Zero(n + 2);
    rhs.tail(2) = c;
    const VectorXd sol = K.fullPivLu().solve(rhs);
    CHECK((tau - sol.head(n)).norm() <= 1e-8 * (1 + tau.norm()));
    // The damped variant keeps the task.
    auto damped = harness::gains<MinimumTorqueParams<double>>(30, 11);
    damped.torque_damping = 2.0;
    MinimumTorqueControl<double>(model, damped).compute(0.0, s.q, s.qd, s.ref, tau);
    CHECK((J * arm_qdd(model, s, tau) - a).norm() <= 1e-9 * (1 + a.norm()));
  }
}

TEST_CASE("computed torque and PD + gravity in joint space") {
  std::mt19937 rng(5);
  const Modeld model = harness::random_model(4, rng);
  const State s = random_state(4, rng);
  const VectorXd q_r = harness::random_vector(4, rng), qd_r = harness::random_vector(4, rng),
      qdd_r = harness::random_vector(4, rng);
  ComputedTorqueParams<double> cp;
  cp.q_ref = q_r;
  cp.Kp = 25.0;
  cp.Kv = 10.0;
  ComputedTorqueControl<double> ct(model, cp);
  ct.set_reference(q_r, qd_r, qdd_r);
  VectorXd tau(4);
  ct.compute(0.0, s.q, s.qd, s.ref, tau);
  const VectorXd expected = qdd_r + 10.0 * (qd_r - s.qd) + 25.0 * (q_r - s.q);
  CHECK((arm_qdd(model, s, tau) - expected).norm() <= 1e-9 * (1 + expected.norm()));

  // At rest on the set point PD + gravity holds the arm: the torque is the gravity torque, so qdd = 0.
  PdGravityParams<double> pp;
  pp.q_ref = s.q;
  pp.Kp = 40.0;
  pp.Kd = 5.0;
  PdGravityControl<double> pd(model, pp);
  State rest = s;
  rest.qd.setZero();
  pd.compute(0.0, rest.q, rest.qd, rest.ref, tau);
  CHECK(arm_qdd(model, rest, tau).norm() <= 1e-10);
  Data<double> d(model);
  dynmodel(model, d, rest.q, rest.qd);
  CHECK((tau - d.g).norm() <= 1e-12 * (1 + d.g.norm()));
}

TEST_CASE("closed-loop inverse kinematics commands J qd = xd_r + K e") {
  std::mt19937 rng(6);
  const Modeld model = harness::random_model(5, rng);
  const State s = random_state(5, rng);
  const MatrixXd J = jacobian(model, s.q);
  const Vector2d e = s.ref.x - harness::joint<double>(model, s.q, 5);
  VectorXd qd(5);
  JointLimitDistanceParams<double> limits;
  limits.q_min = VectorXd::Constant(5, -2.0);
  limits.q_max = VectorXd::Constant(5, 2.0);
  ClikParams<double> ns;
  ns.K = 7.0;
  ns.criterion_gain = -1.0;
  ns.criterion = gradient_of(JointLimitDistance<double>(model, limits));
  ClikControl<double> clik(model, ns);
  clik.compute(0.0, s.q, s.ref, qd);
  CHECK((J * qd - (s.ref.xd + 7.0 * e)).norm() <= 1e-10);
  ClikParams<double> dp;
  dp.K = 7.0;
  dp.dls_damping = 0.05;
  ClikControl<double> damped(model, dp);
  damped.compute(0.0, s.q, s.ref, qd);
  const MatrixXd Jd = J.transpose() * (J * J.transpose() + 0.0025 * MatrixXd::Identity(2, 2)).inverse();
  CHECK((qd - Jd * (s.ref.xd + 7.0 * e)).norm() <= 1e-10);
}

TEST_CASE("fixed-size controllers agree with the dynamic-size ones") {
  std::mt19937 rng(8);
  const Modeld model = harness::random_model(3, rng);
  const Model<double, 3> fixed(model.L(), model.Lc(), model.m(), model.I(), model.B(), model.m_load(), model.g0());
  const State s = random_state(3, rng);
  VectorXd tau(3);
  Eigen::Vector3d tau3;
  PseudoinverseControl<double>(model).compute(0.0, s.q, s.qd, s.ref, tau);
  PseudoinverseControl<double, 3>(fixed).compute(0.0, s.q, s.qd, s.ref, tau3);
  CHECK((tau - tau3).norm() <= 1e-12 * (1 + tau.norm()));
  OperationalSpaceControl<double>(model).compute(0.0, s.q, s.qd, s.ref, tau);
  OperationalSpaceControl<double, 3>(fixed).compute(0.0, s.q, s.qd, s.ref, tau3);
  CHECK((tau - tau3).norm() <= 1e-12 * (1 + tau.norm()));
}

TEST_CASE("the controllers and criteria run on float as well") {
  std::mt19937 rng(9);
  const Modeld model = harness::random_model(3, rng);
  const Model<float> mf = model.cast<float>();
  const State s = random_state(3, rng);
  TaskReference<float> rf;
  rf.x = s.ref.x.cast<float>();
  rf.xd = s.ref.xd.cast<float>();
  rf.xdd = s.ref.xdd.cast<float>();
  const Eigen::VectorXf q = s.q.cast<float>(), qd = s.qd.cast<float>();
  VectorXd tau(3);
  Eigen::VectorXf tauf(3);
  PseudoinverseControl<double>(model).compute(0.0, s.q, s.qd, s.ref, tau);
  PseudoinverseControl<float>(mf).compute(0.0f, q, qd, rf, tauf);
  CHECK((tauf.cast<double>() - tau).norm() <= 1e-3 * (1 + tau.norm()));
  OperationalSpaceControl<double>(model).compute(0.0, s.q, s.qd, s.ref, tau);
  OperationalSpaceControl<float>(mf).compute(0.0f, q, qd, rf, tauf);
  CHECK((tauf.cast<double>() - tau).norm() <= 1e-3 * (1 + tau.norm()));
  VectorXd g(3);
  Eigen::VectorXf gf(3);
  Manipulability<double>(model).gradient(s.q, g);
  Manipulability<float>(mf).gradient(q, gf);
  CHECK((gf.cast<double>() - g).norm() <= 1e-3 * (1 + g.norm()));
}

TEST_CASE("the O(n) operational-space laws equal their dense formulas with H from the Lagrangian route, n = 2..100") {
  std::mt19937 rng(17);
  for (int n : {2, 3, 10, 30, 100}) {
    INFO("n = " << n);
    const Modeld model = harness::random_model(n, rng);
    State s = random_state(n, rng);
    s.ref.measured_force = harness::random_vector(2, rng, 5.0);
    Data<double> d(model);
    dynmodel(model, d, s.q, s.qd);  // H, h, g by eqs. (8)-(15)
    const MatrixXd& H = d.H;
    const MatrixXd J = jacobian(model, s.q);
    const MatrixXd HinvJt = H.fullPivLu().solve(J.transpose());
    const MatrixXd Lambda = (J * HinvJt).inverse();
    const VectorXd nle = d.h + model.B() * s.qd + d.g;
    const double damping = 1.5;
    const VectorXd xi = -damping * s.qd;
    const VectorXd NtHxi = H * xi - J.transpose() * (Lambda * (J * xi));  // N^T H xi, Khatib (1987)
    // The tolerance follows H's conditioning: the dense route's LU and the articulated-body solve part there.
    const double tol = 1e-14 * H.jacobiSvd().singularValues()(0) / H.jacobiSvd().singularValues()(n - 1);
    const auto check = [&](const char* what, const VectorXd& tau, const VectorXd& expected) {
      INFO(what << ": |difference| " << (tau - expected).norm() << ", |tau| " << expected.norm() << ", tol " << tol);
      CHECK((tau - expected).norm() <= std::max(tol, 1e-12) * (1 + expected.norm()));
    };

    auto osc = harness::gains<OperationalSpaceParams<double>>(50, 14);
    VectorXd tau(n), tau_null(n);
    OperationalSpaceControl<double>(model, osc).compute(0.0, s.q, s.qd, s.ref, tau);
    const VectorXd osc_tau = J.transpose() * (Lambda * task_accel(model, s, 50, 14)) + nle;
    check("operational space", tau, osc_tau);
    osc.null_damping = damping;
    OperationalSpaceControl<double>(model, osc).compute(0.0, s.q, s.qd, s.ref, tau_null);
    check("operational space, null-space damping", tau_null, VectorXd(osc_tau + NtHxi));

    ImpedanceParams<double> imp;
    ImpedanceControl<double>(model, imp).compute(0.0, s.q, s.qd, s.ref, tau);
    imp.null_damping = damping;
    ImpedanceControl<double>(model, imp).compute(0.0, s.q, s.qd, s.ref, tau_null);
    check("impedance, null-space damping", tau_null, VectorXd(tau + NtHxi));

    HybridForceParams<double> hyb;
    HybridForceControl<double>(model, hyb).compute(0.0, s.q, s.qd, s.ref, tau);
    hyb.null_damping = damping;
    HybridForceControl<double>(model, hyb).compute(0.0, s.q, s.qd, s.ref, tau_null);
    check("hybrid, null-space damping", tau_null, VectorXd(tau + NtHxi));
  }
}
