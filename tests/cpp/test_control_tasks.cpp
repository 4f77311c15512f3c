// The task-space controllers on tasks of any point of the arm and on the last link's orientation (m = 2 or 3 rows):
// each realises the commanded task acceleration through an independent forward-dynamics route and solves the
// optimisation it claims (least norm, inertia-weighted least norm, least torque: KKT systems), with J, Jd qd and the
// point from the reference routes of harness.hpp; a tip task still goes the closed-form way.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/nrplanar.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

struct Case {
  VectorXd q, qd;
  TaskReference<double> ref;
};

/// A random state and a reference on link k at `along` (k = -1: the tip), with the orientation when asked.
Case random_case(int n, int k, double along, bool orientation, std::mt19937& rng) {
  Case c{harness::random_vector(n, rng, 1.5), harness::random_vector(n, rng, 1.0), {}};
  c.ref.x = harness::random_vector(2, rng, 1.0);
  c.ref.xd = harness::random_vector(2, rng, 1.0);
  c.ref.xdd = harness::random_vector(2, rng, 1.0);
  c.ref.link = k;
  c.ref.along = along;
  c.ref.orientation = orientation;
  c.ref.phi = 0.7;
  c.ref.phid = -0.3;
  c.ref.phidd = 0.9;
  return c;
}

/// The task's rows by the reference routes: J (m x n) column by column as the point's velocity at a unit joint
/// rate (plus a row of ones for phi), x, J qd and Jd qd (AutoDiff of the velocity along q + t qd).
struct Rows {
  MatrixXd J;
  VectorXd x, xd, Jdqd;
};
Rows rows(const Modeld& model, const Case& c) {
  const int n = model.n(), m = c.ref.orientation ? 3 : 2;
  const int k = c.ref.link < 0 ? n - 1 : c.ref.link;
  const double a = c.ref.link < 0 ? model.L()(n - 1) : c.ref.along;
  Rows r{MatrixXd::Ones(m, n), VectorXd(m), VectorXd(m), VectorXd::Zero(m)};
  for (int j = 0; j < n; ++j) r.J.block(0, j, 2, 1) = harness::point_velocity<double>(model, c.q,
      VectorXd::Unit(n, j), k, a);
  const double phi = harness::angle<double>(c.q, k);
  r.x.head(2) = harness::joint<double>(model, c.q, k) + a * Eigen::Vector2d(std::cos(phi), std::sin(phi));
  r.xd = r.J * c.qd;
  r.Jdqd.head(2) = harness::derivatives(harness::point_velocity<harness::AD1>(model, harness::along(c.q, c.qd), c.qd,
      k, a));
  if (m == 3) r.x(2) = c.q.sum();
  return r;
}

/// The commanded task acceleration of (16), rows of x (and phi).
VectorXd commanded(const Case& c, const Rows& r, double kp, double kv) {
  const int m = r.x.size();
  VectorXd xr(m), xdr(m), xddr(m);
  xr.head(2) = c.ref.x;
  xdr.head(2) = c.ref.xd;
  xddr.head(2) = c.ref.xdd;
  if (m == 3) {
    xr(2) = c.ref.phi;
    xdr(2) = c.ref.phid;
    xddr(2) = c.ref.phidd;
  }
  return xddr + kv * (xdr - r.xd) + kp * (xr - r.x) - r.Jdqd;
}

/// The arm's answer to tau, by dynmodel and a full-pivot LU.
VectorXd arm_qdd(const Modeld& model, const Case& c, const VectorXd& tau) {
  Data<double> d(model);
  dynmodel(model, d, c.q, c.qd);
  return d.H.fullPivLu().solve(tau - d.h - model.B() * c.qd - d.g);
}

MatrixXd inertia(const Modeld& model, const VectorXd& q) {
  Data<double> d(model);
  dynmodel(model, d, q, VectorXd::Zero(model.n()));
  return d.H;
}

/// min 1/2 v^T W v subject to A v = b, by its KKT system.
VectorXd kkt(const MatrixXd& W, const MatrixXd& A, const VectorXd& b) {
  const int n = W.rows(), m = A.rows();
  MatrixXd K = MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = W;
  K.topRightCorner(n, m) = A.transpose();
  K.bottomLeftCorner(m, n) = A;
  VectorXd rhs = VectorXd::Zero(n + m);
  rhs.tail(m) = b;
  return K.fullPivLu().solve(rhs).head(n);
}

/// The tasks tried: (link, along as a fraction of the link, orientation).
struct Target {
  int link;
  double frac;
  bool orientation;
};
// (link 1 at along 0 is joint 1, which only joint 0 moves: a rank-one task, singular)
const Target targets[] = {{1, 0.5, false}, {2, 0.0, false}, {-1, 0.0, true}, {2, 0.8, true}, {3, 1.2, false}};

}  // namespace

TEST_CASE("control (16), DLS, operational-space and minimum-torque control on any point and on the orientation") {
  std::mt19937 rng(81);
  for (int n : {5, 7}) {
    const Modeld model = harness::random_model(n, rng);
    for (const Target& tg : targets) {
      const double along = tg.link < 0 ? 0.0 : tg.frac * model.L()(tg.link);
      const Case c = random_case(n, tg.link, along, tg.orientation, rng);
      const Rows r = rows(model, c);
      const VectorXd a = commanded(c, r, 49, 14);
      const MatrixXd H = inertia(model, c.q);
      INFO("n = " << n << ", link " << tg.link << ", along " << along << ", orientation " << tg.orientation);
      VectorXd tau(n);

      PseudoinverseControl<double>(model, harness::gains<PseudoinverseParams<double>>(49, 14)).compute(0, c.q, c.qd,
          c.ref, tau);
      const VectorXd qdd = arm_qdd(model, c, tau);
      CHECK((r.J * qdd - a).norm() <= 1e-9 * (1 + a.norm()));
      CHECK((qdd - r.J.completeOrthogonalDecomposition().pseudoInverse() * a).norm() <= 1e-8 * (1 + qdd.norm()));

      auto ns = harness::gains<PseudoinverseParams<double>>(49, 14);
      ns.null_damping = 2.0;
      ns.criterion_gain = 0.5;
      ns.criterion = gradient_of(Manipulability<double>(model));
      PseudoinverseControl<double>(model, ns).compute(0, c.q, c.qd, c.ref, tau);
      const VectorXd qdd_n = arm_qdd(model, c, tau);
      CHECK((r.J * qdd_n - a).norm() <= 1e-9 * (1 + a.norm()));
      VectorXd grad(n);
      Manipulability<double>(model).gradient(c.q, grad);
      const MatrixXd Jp = r.J.completeOrthogonalDecomposition().pseudoInverse();
      const VectorXd expected = qdd + (MatrixXd::Identity(n, n) - Jp * r.J) * (-2.0 * c.qd + 0.5 * grad);
      CHECK((qdd_n - expected).norm() <= 1e-8 * (1 + expected.norm()));

      auto dp = harness::gains<DampedLeastSquaresParams<double>>(49, 14);
      dp.epsilon = 1e-3;  // below sigma_min here: no damping, exactly (16)
      DampedLeastSquaresControl<double> dls(model, dp);
      dls.compute(0, c.q, c.qd, c.ref, tau);
      CHECK(dls.lambda2() == 0.0);
      CHECK((arm_qdd(model, c, tau) - qdd).norm() <= 1e-9 * (1 + qdd.norm()));

      OperationalSpaceControl<double> osc(model, harness::gains<OperationalSpaceParams<double>>(49, 14));
      osc.compute(0, c.q, c.qd, c.ref, tau);
      const VectorXd qdd_o = arm_qdd(model, c, tau);
      CHECK((qdd_o - kkt(H, r.J, a)).norm() <= 1e-8 * (1 + qdd_o.norm()));
      const MatrixXd Lambda = (r.J * H.inverse() * r.J.transpose()).inverse();
      CHECK((MatrixXd(osc.Lambda()) - Lambda).norm() <= 1e-9 * Lambda.norm());

      MinimumTorqueControl<double>(model, harness::gains<MinimumTorqueParams<double>>(49, 14)).compute(0, c.q, c.qd,
          c.ref, tau);
      Data<double> d(model);
      dynmodel(model, d, c.q, c.qd);
      const MatrixXd W = r.J * H.inverse();
      const VectorXd rhs = a + W * (d.h + model.B() * c.qd + d.g);
      CHECK((tau - kkt(MatrixXd::Identity(n, n), W, rhs)).norm() <= 1e-8 * (1 + tau.norm()));
      auto damped = harness::gains<MinimumTorqueParams<double>>(49, 14);
      damped.torque_damping = 1.5;
      MinimumTorqueControl<double>(model, damped).compute(0, c.q, c.qd, c.ref, tau);
      CHECK((r.J * arm_qdd(model, c, tau) - a).norm() <= 1e-9 * (1 + a.norm()));
    }
  }
}

TEST_CASE("closed-loop inverse kinematics on any point and on the orientation commands J qd = xd_r + K e") {
  std::mt19937 rng(82);
  const Modeld model = harness::random_model(6, rng);
  for (const Target& tg : targets) {
    const double along = tg.link < 0 ? 0.0 : tg.frac * model.L()(tg.link);
    Case c = random_case(6, tg.link, along, tg.orientation, rng);
    c.qd.setZero();
    const Rows r = rows(model, c);
    const int m = r.x.size();
    VectorXd v(m);
    v.head(2) = c.ref.xd + 6.0 * (c.ref.x - r.x.head(2));
    if (m == 3) v(2) = c.ref.phid + 6.0 * (c.ref.phi - r.x(2));
    ClikParams<double> p;
    p.K = 6.0;
    VectorXd qd(6);
    ClikControl<double>(model, p).compute(0, c.q, c.ref, qd);
    CHECK((r.J * qd - v).norm() <= 1e-10 * (1 + v.norm()));
    CHECK((qd - r.J.completeOrthogonalDecomposition().pseudoInverse() * v).norm() <= 1e-9 * (1 + qd.norm()));
    p.dls_damping = 0.05;
    ClikControl<double>(model, p).compute(0, c.q, c.ref, qd);
    const MatrixXd Jd = r.J.transpose() * (r.J * r.J.transpose() + 0.0025 * MatrixXd::Identity(m, m)).inverse();
    CHECK((qd - Jd * v).norm() <= 1e-10 * (1 + qd.norm()));
  }
}

TEST_CASE("an orientation task on two joints is singular; the damped controller stays finite") {
  std::mt19937 rng(83);
  const Modeld model = harness::random_model(2, rng);
  const Case c = random_case(2, -1, 0.0, true, rng);
  VectorXd tau(2);
  CHECK_THROWS_AS(PseudoinverseControl<double>(model).compute(0, c.q, c.qd, c.ref, tau), SingularityError);
  CHECK_THROWS_AS(OperationalSpaceControl<double>(model).compute(0, c.q, c.qd, c.ref, tau), SingularityError);
  DampedLeastSquaresControl<double> dls(model);
  dls.compute(0, c.q, c.qd, c.ref, tau);
  CHECK(dls.lambda2() == Approx(0.01));  // sigma_min = 0: the full damping
  CHECK(tau.allFinite());
  Case bad = c;
  bad.ref.link = 2;  // the arm has links 0 and 1
  CHECK_THROWS_WITH(PseudoinverseControl<double>(model).compute(0, bad.q, bad.qd, bad.ref, tau),
                    Catch::Contains("link: must be -1 (the tip) or a link 0..1, got 2"));
}

TEST_CASE("the m = 3 eigenvalue bounds of the singularity test are those of the symmetric matrix") {
  std::mt19937 rng(84);
  for (int trial = 0; trial < 200; ++trial) {
    const MatrixXd B = MatrixXd::Random(3, 3 + trial % 3);
    Eigen::Matrix3d A = B * B.transpose();
    if (trial % 7 == 0) A = Eigen::Vector3d(2.0, 2.0, 2.0).asDiagonal();  // a multiple of I
    if (trial % 11 == 0) A.col(2) = A.col(1) = A.col(0) * 0 + A.col(0);  // rank one
    A = (A + A.transpose()).eval() / 2;
    double lmin, lmax;
    detail::sym_extremes<double, 3>(A, lmin, lmax);
    const Eigen::Vector3d ev = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A).eigenvalues();
    CHECK(std::abs(lmin - ev(0)) <= 1e-12 * ev.cwiseAbs().maxCoeff());
    CHECK(std::abs(lmax - ev(2)) <= 1e-12 * ev.cwiseAbs().maxCoeff());
  }
}

TEST_CASE("point and orientation tasks on fixed N and float agree with dynamic N") {
  std::mt19937 rng(85);
  const Modeld model = harness::random_model(4, rng);
  const auto fixed = harness::fixed<4>(model);
  const Case c = random_case(4, 2, 0.2, true, rng);
  VectorXd tau(4);
  Eigen::Vector4d tau4;
  PseudoinverseControl<double>(model).compute(0, c.q, c.qd, c.ref, tau);
  PseudoinverseControl<double, 4>(fixed).compute(0, Eigen::Vector4d(c.q), Eigen::Vector4d(c.qd), c.ref, tau4);
  CHECK((tau - tau4).norm() <= 1e-12 * (1 + tau.norm()));
  MinimumTorqueControl<double>(model).compute(0, c.q, c.qd, c.ref, tau);
  MinimumTorqueControl<double, 4>(fixed).compute(0, Eigen::Vector4d(c.q), Eigen::Vector4d(c.qd), c.ref, tau4);
  CHECK((tau - tau4).norm() <= 1e-12 * (1 + tau.norm()));
  const Model<float> mf = model.cast<float>();
  TaskReference<float> rf;
  rf.x = c.ref.x.cast<float>();
  rf.xd = c.ref.xd.cast<float>();
  rf.xdd = c.ref.xdd.cast<float>();
  rf.link = 2;
  rf.along = 0.2f;
  rf.orientation = true;
  rf.phi = 0.7f;
  rf.phid = -0.3f;
  rf.phidd = 0.9f;
  Eigen::VectorXf tauf(4);
  OperationalSpaceControl<double>(model).compute(0, c.q, c.qd, c.ref, tau);
  OperationalSpaceControl<float>(mf).compute(0.0f, c.q.cast<float>(), c.qd.cast<float>(), rf, tauf);
  CHECK((tauf.cast<double>() - tau).norm() <= 1e-3 * (1 + tau.norm()));
}
