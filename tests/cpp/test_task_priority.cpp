// Task-priority control: the applied torque goes through an independent forward-dynamics route (a full-pivot LU of
// dynmodel's H); the levels are checked against the closed forms of Siciliano and Slotine (explicit pseudoinverses
// and projectors) and Khatib (inertia-weighted ones), the task rows against the reference routes (point velocity
// summed link by link, Jd qd by AutoDiff along q + t qd). One instantiation: double, dynamic N.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cmath>
#include <random>

#include <nrplanar/control/task_priority.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/nrplanar.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;
using Params = TaskPriorityParams<double>;

namespace {

/// A point task's rows by the reference routes: J (2 x n), x, Jd qd of the point at `along` on link k.
struct Rows {
  MatrixXd J;
  Vector2d x, Jdqd;
};
Rows rows(const Modeld& model, const VectorXd& q, const VectorXd& qd, int k, double along) {
  const int n = model.n();
  Rows r{MatrixXd(2, n), Vector2d(), Vector2d()};
  for (int j = 0; j < n; ++j) r.J.col(j) = harness::point_velocity<double>(model, q, VectorXd::Unit(n, j), k, along);
  const double phi = harness::angle<double>(q, k);
  r.x = harness::joint<double>(model, q, k) + along * Vector2d(std::cos(phi), std::sin(phi));
  r.Jdqd = harness::derivatives(harness::point_velocity<harness::AD1>(model, harness::along(q, qd), qd, k, along));
  return r;
}

/// The commanded acceleration of a point task, xdd_r + Kv (xd_r - J qd) + Kp (x_r - x) - Jd qd.
Vector2d commanded(const Rows& r, const VectorXd& qd, const TaskReference<double>& ref, double kp, double kv) {
  return ref.xdd + kv * (ref.xd - r.J * qd) + kp * (ref.x - r.x) - r.Jdqd;
}

struct Arm {
  Modeld model;
  VectorXd q, qd;
  MatrixXd H;
  VectorXd nle;
};
Arm random_arm(int n, std::mt19937& rng) {
  Arm a{harness::random_model(n, rng), harness::random_vector(n, rng, 1.5), harness::random_vector(n, rng, 1.0), {},
      {}};
  Data<double> d(a.model);
  dynmodel(a.model, d, a.q, a.qd);
  a.H = d.H;
  a.nle = d.h + a.model.B() * a.qd + d.g;
  return a;
}
VectorXd arm_qdd(const Arm& a, const VectorXd& tau) { return a.H.fullPivLu().solve(tau - a.nle); }

TaskReference<double> random_ref(std::mt19937& rng) {
  TaskReference<double> r;
  r.x = harness::random_vector(2, rng, 1.0);
  r.xd = harness::random_vector(2, rng, 1.0);
  r.xdd = harness::random_vector(2, rng, 1.0);
  return r;
}

/// A * weighted right inverse: W A^T (A W A^T)^{-1}, by a full-pivot LU (W = I: the pseudoinverse of a full-row-rank A).
MatrixXd right_inverse(const MatrixXd& A, const MatrixXd& W) {
  return W * A.transpose() * (A * W * A.transpose()).fullPivLu().inverse();
}

}  // namespace

TEST_CASE("task priority: the levels are those of Siciliano-Slotine and Khatib; the primary is untouched") {
  std::mt19937 rng(12);
  for (int n : {5, 7}) {
    const Arm a = random_arm(n, rng);
    const TaskReference<double> ref1 = random_ref(rng);
    TaskReference<double> ref2 = random_ref(rng);
    ref2.link = 1;
    ref2.along = 0.3;
    const Rows r1 = rows(a.model, a.q, a.qd, n - 1, a.model.L()(n - 1)), r2 = rows(a.model, a.q, a.qd, 1, 0.3);
    const Vector2d a1 = commanded(r1, a.qd, ref1, 64, 16), a2 = commanded(r2, a.qd, ref2, 49, 14);
    VectorXd posture = harness::random_vector(n, rng, 1.0);
    for (auto projection : {Params::Projection::orthogonal, Params::Projection::dynamically_consistent}) {
      const bool dc = projection == Params::Projection::dynamically_consistent;
      Params p;
      p.Kp = 64;
      p.Kv = 16;
      p.projection = projection;
      p.secondary_Kp = 49;
      p.secondary_Kv = 14;
      p.damping = 1e-6;  // far below the levels' singular values here: the exact inverses
      p.posture = posture;
      p.posture_Kp = 4;
      p.null_damping = 2;
      VectorXd tau1(n), tau(n);
      TaskPriorityControl<double>(a.model, p).compute(0.0, a.q, a.qd, ref1, tau1);
      p.secondary = [&](double, TaskReference<double>& r) { r = ref2; };
      TaskPriorityControl<double> c(a.model, p);
      c.compute(0.0, a.q, a.qd, ref1, tau);
      CHECK(c.levels() == 2);
      const VectorXd qdd = arm_qdd(a, tau);
      // primary: exact, whatever the lower levels ask (1e-9)
      CHECK((r1.J * qdd - a1).norm() <= 1e-9 * (1 + a1.norm()));
      // secondary: met exactly, since 2 + 2 rows leave room on n >= 5 joints
      CHECK((r2.J * qdd - a2).norm() <= 1e-8 * (1 + a2.norm()));
      // the closed form: qdd = J1# a1 + (J2 N1)# (a2 - J2 J1# a1) + N2 xi, # weighted by W = I or H^-1
      const MatrixXd I = MatrixXd::Identity(n, n), W = dc ? MatrixXd(a.H.inverse()) : I;
      const MatrixXd J1s = right_inverse(r1.J, W), N1 = I - J1s * r1.J;
      const MatrixXd J2s = right_inverse(r2.J * N1, W), N2 = N1 - J2s * r2.J * N1;
      const VectorXd xi = 4 * (posture - a.q) - 2 * a.qd;
      const VectorXd q1 = J1s * a1, q2 = q1 + J2s * (a2 - r2.J * q1), expected = q2 + N2 * xi;
      CHECK((qdd - expected).norm() <= 1e-8 * (1 + expected.norm()));
      CHECK((c.null_projector() - N2).norm() <= 1e-9 * n);
      // both tasks met with room to spare: the levels' part is the W-weighted least-norm solution of the stack
      MatrixXd J(4, n);
      J << r1.J, r2.J;
      Eigen::Vector4d a12;
      a12 << a1, a2;
      CHECK((q2 - right_inverse(J, W) * a12).norm() <= 1e-8 * (1 + q2.norm()));
      // without the secondary, the task alone plus N1 xi
      const VectorXd expected1 = q1 + N1 * xi;
      CHECK((arm_qdd(a, tau1) - expected1).norm() <= 1e-8 * (1 + expected1.norm()));
    }
  }
}

TEST_CASE("task priority: a secondary task the primary leaves no room for is damped, the primary still exact") {
  std::mt19937 rng(7);
  const Arm a = random_arm(3, rng);  // 2 + 2 rows on 3 joints: the secondary can only be met in part
  const TaskReference<double> ref1 = random_ref(rng);
  TaskReference<double> ref2 = random_ref(rng);
  ref2.link = 1;
  ref2.along = 0.2;
  const Rows r1 = rows(a.model, a.q, a.qd, 2, a.model.L()(2)), r2 = rows(a.model, a.q, a.qd, 1, 0.2);
  const Vector2d a1 = commanded(r1, a.qd, ref1, 100, 20), a2 = commanded(r2, a.qd, ref2, 100, 20);
  const MatrixXd I = MatrixXd::Identity(3, 3), J1p = r1.J.completeOrthogonalDecomposition().pseudoInverse();
  const MatrixXd A = r2.J * (I - J1p * r1.J);
  const VectorXd q1 = J1p * a1;
  Eigen::CompleteOrthogonalDecomposition<MatrixXd> cod;
  cod.setThreshold(1e-10);  // A has rank 1: its second singular value is rounding
  cod.compute(A);
  REQUIRE(cod.rank() == 1);
  const VectorXd best = q1 + cod.pseudoInverse() * (a2 - r2.J * q1);  // the least-squares secondary
  double previous = 1e300;
  for (double damping : {1e-2, 1e-3, 1e-7}) {
    Params p;
    p.damping = damping;
    p.secondary = [&](double, TaskReference<double>& r) { r = ref2; };
    TaskPriorityControl<double> c(a.model, p);
    VectorXd tau(3);
    c.compute(0.0, a.q, a.qd, ref1, tau);
    const VectorXd qdd = arm_qdd(a, tau);
    CHECK((r1.J * qdd - a1).norm() <= 1e-9 * (1 + a1.norm()));
    // the secondary's part is damped least squares on J2 N1: A^T (A A^T + damping^2 I)^-1 (a2 - J2 J1^+ a1)
    const VectorXd dls = q1 + A.transpose() * (A * A.transpose() + damping * damping * Eigen::Matrix2d::Identity())
                                                  .fullPivLu()
                                                  .solve(a2 - r2.J * q1);
    if (damping < 1e-6) continue;  // too small to resolve the level's rank (the primary stays exact all the same)
    CHECK((qdd - dls).norm() <= 1e-8 * (1 + dls.norm()));
    CHECK((qdd - best).norm() < previous);  // towards least squares as the damping goes
    previous = (qdd - best).norm();
  }
}

TEST_CASE("task priority: the clearance task of Maciejewski and Klein on the closest point") {
  std::mt19937 rng(3);
  Arm a = random_arm(7, rng);
  a.q = VectorXd::Constant(7, 0.25);
  Data<double> d(a.model);
  dynmodel(a.model, d, a.q, a.qd);
  a.H = d.H;
  a.nle = d.h + a.model.B() * a.qd + d.g;
  // a circle beside the third joint, nearer to the arm than the activation distance
  const Vector2d j3 = harness::joint<double>(a.model, a.q, 3);
  const Vector2d side = Vector2d(-std::sin(0.75), std::cos(0.75));
  Params p;
  p.obstacles.add(Circle<double>{j3 + 0.25 * side, 0.1});
  p.activation = 0.3;
  p.clearance_Kp = 50;
  p.clearance_Kv = 10;
  TaskPriorityControl<double> c(a.model, p);
  const TaskReference<double> ref1 = random_ref(rng);
  VectorXd tau(7);
  c.compute(0.0, a.q, a.qd, ref1, tau);
  REQUIRE(c.levels() == 2);
  const Clearance<double>& cl = c.clearance();
  // the distance by brute force: the circle's centre against every link's segment, minus the radius
  double brute = 1e300;
  for (int k = 0; k < 7; ++k) {
    const Vector2d p0 = harness::joint<double>(a.model, a.q, k), p1 = harness::joint<double>(a.model, a.q, k + 1);
    const Vector2d c = j3 + 0.25 * side;
    const double t = std::clamp((c - p0).dot(p1 - p0) / (p1 - p0).squaredNorm(), 0.0, 1.0);
    brute = std::min(brute, (p0 + t * (p1 - p0) - c).norm() - 0.1);
  }
  CHECK(cl.distance == Approx(brute).epsilon(0).margin(1e-12));
  CHECK(cl.distance < 0.3);
  const VectorXd qdd = arm_qdd(a, tau);
  const Rows r1 = rows(a.model, a.q, a.qd, 6, a.model.L()(6));
  const Vector2d a1 = commanded(r1, a.qd, ref1, 100, 20);
  CHECK((r1.J * qdd - a1).norm() <= 1e-9 * (1 + a1.norm()));
  // the closest point, fixed on its link, accelerates along the normal as the task asks:
  // n . (J_p qdd + Jd_p qd) = Kp (activation - d) - Kv n . (J_p qd)
  const Rows rp = rows(a.model, a.q, a.qd, cl.link, cl.t * a.model.L()(cl.link));
  CHECK((rp.x - cl.link_point).norm() <= 1e-12);
  const double wanted = 50 * (0.3 - cl.distance) - 10 * cl.normal.dot(rp.J * a.qd);
  CHECK(cl.normal.dot(rp.J * qdd + rp.Jdqd) == Approx(wanted).epsilon(1e-9).margin(1e-9));
  // far from the obstacle the level is off and the torque is that of the task alone
  p.activation = 0.05;
  VectorXd tau_off(7), tau_none(7);
  TaskPriorityControl<double> off(a.model, p);
  off.compute(0.0, a.q, a.qd, ref1, tau_off);
  CHECK(off.levels() == 1);
  TaskPriorityControl<double>(a.model, Params{}).compute(0.0, a.q, a.qd, ref1, tau_none);
  CHECK((tau_off - tau_none).norm() <= 1e-12 * (1 + tau_none.norm()));
}

TEST_CASE("the clearance criterion: w = d, or -(d0 - d)^2 / 2 below d0, with its gradient by finite differences") {
  const Modeld arm = Modeld::uniform(5, 0.4, 1.0, 0.0);
  const VectorXd q = (VectorXd(5) << 0.6, -0.4, 0.5, 0.3, -0.2).finished();
  ObstacleClearanceParams<double> p;
  p.obstacles.add(Circle<double>{Vector2d(0.5, 0.9), 0.15});
  p.obstacles.add(Polygon<double>{(Eigen::Matrix<double, 2, 3>() << 1.2, 1.6, 1.4, 0.0, 0.1, 0.5).finished()});
  p.link_radius = 0.02;
  Clearance<double> ref_c(arm);
  Data<double> d(arm);
  const double dist = clearance(arm, d, q, p.obstacles, 0.02, ref_c).distance;
  REQUIRE(dist > 0.05);
  for (double d0 : {0.0, dist + 0.1, dist - 0.01}) {
    p.activation = d0;
    ObstacleClearance<double> w(arm, p);
    VectorXd grad(5);
    const double value = w.gradient(q, grad);
    const double expected = d0 == 0 ? dist : (dist < d0 ? -(d0 - dist) * (d0 - dist) / 2 : 0.0);
    CHECK(value == Approx(expected).epsilon(0).margin(1e-15));
    const double h = 1e-6;
    for (int i = 0; i < 5; ++i) {  // central differences of the value: error O(h^2) times the curvature
      const VectorXd e = VectorXd::Unit(5, i) * h;
      const double fd = (w.value(q + e) - w.value(q - e)) / (2 * h);
      CHECK(grad(i) == Approx(fd).epsilon(0).margin(1e-8));
    }
    // the null-space term of any controller takes it through gradient_of
    VectorXd through(5);
    gradient_of(ObstacleClearance<double>(arm, p))(q, through);
    CHECK(through == grad);
  }
  p.activation = -1;
  CHECK_THROWS_WITH(ObstacleClearance<double>(arm, p), Catch::Contains("activation"));
}

TEST_CASE("task priority: bad parameters are refused by name") {
  const Modeld arm = Modeld::uniform(3, 0.5, 1.0, 0.0);
  Params p;
  p.activation = -0.1;
  CHECK_THROWS_WITH(TaskPriorityControl<double>(arm, p), Catch::Contains("activation"));
  p = Params{};
  p.posture = VectorXd::Zero(2);
  CHECK_THROWS_WITH(TaskPriorityControl<double>(arm, p), Catch::Contains("posture"));
  p = Params{};
  p.damping = 0;
  CHECK_THROWS_WITH(TaskPriorityControl<double>(arm, p), Catch::Contains("damping"));
}
