// The force controllers: each law against an independent route (the tip acceleration the torque produces through
// the articulated-body algorithm, J and Jd by the reference's link-by-link kinematics), then in the simulator
// pressing a wall through the compliant contact: impedance holds F = -K (x_r - x) at rest, the normal force the
// series of the target and the contact springs predicts; hybrid control holds the set normal force within 1 % while
// sliding along the wall and settles on it after the stroke, with the tangential path error bounded.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include "harness.hpp"
#include "harness_sim.hpp"

using namespace nrplanar;
using harness::tight;
using harness::wrap;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

/// The tip by the reference's link-by-link kinematics.
Vector2d tip(const Modeld& model, const VectorXd& q) { return harness::joint<double>(model, q, model.n()); }


/// The tip acceleration that tau and an external tip force F produce: J qdd + Jd qd, qdd by the articulated-body
/// algorithm from tau + J^T F, J and Jd qd by finite differences of the reference's tip position.
Vector2d tip_acceleration(const Modeld& model, const VectorXd& q, const VectorXd& qd, const VectorXd& tau,
                          const Vector2d& F) {
  Data<double> d(model);
  fast_kinematics(model, d, q, qd);
  const VectorXd qdd = aba(model, d, q, qd, VectorXd(tau + d.J.transpose() * F));
  const double h = 1e-4;  // xdd = d^2/ds^2 x(q + s qd + s^2/2 qdd) at s = 0, by central differences
  const auto x_at = [&](double s) { return tip(model, VectorXd(q + s * qd + 0.5 * s * s * qdd)); };
  return (x_at(h) - 2 * x_at(0) + x_at(-h)) / (h * h);
}

/// A 3-R arm at q0 and a vertical wall a gap beyond its tip ball, normal (-1, 0) towards the arm.
struct WallScene {
  Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  VectorXd q0 = (VectorXd(3) << -0.6, 1.2, 0.9).finished();  // the tip at 2/3 of the reach
  ContactParams<double> contact;
  Vector2d tip0;
  double x_wall;
  sim::Plant plant;
  explicit WallScene(double gap = 0.005) {
    tip0 = tip(model, q0);
    x_wall = tip0.x() + contact.radius + gap;
    Segment<double> s;
    s.a << x_wall, -1;
    s.b << x_wall, 1;
    plant.world.add(s);
    plant.contact = contact;
  }
};


}  // namespace

TEST_CASE("hybrid control: the tip acceleration is S_t a - Dn (n . xd) n + Lambda^-1 n (n . F_m - f)") {
  const Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  HybridForceParams<double> p;
  p.normal << -2, 0.5;  // normalised by the controller
  p.force = 7;
  p.force_gain = 0.8;
  p.null_damping = 3;
  p.criterion = gradient_of(Manipulability<double>(model));
  p.criterion_gain = 0.4;
  HybridForceControl<double> c(model, p);
  const VectorXd q = (VectorXd(3) << 0.3, 0.6, 0.5).finished(), qd = (VectorXd(3) << 0.2, -0.4, 0.3).finished();
  TaskReference<double> r;
  r.x << 0.9, 0.5;
  r.xd << 0.1, -0.3;
  r.xdd << 0.2, 0.4;
  r.measured_force << 4.0, 1.5;
  VectorXd tau(3);
  c.compute(0.0, q, qd, r, tau);
  const Vector2d xdd = tip_acceleration(model, q, qd, tau, r.measured_force);
  // the expected closed loop from its parts, by independent routes
  const Vector2d n = p.normal.normalized(), x = tip(model, q);
  Data<double> d(model);
  fast_kinematics(model, d, q, qd);
  const Vector2d xd = d.J * qd;
  const Vector2d a = r.xdd + p.Kv * (r.xd - xd) + p.Kp * (r.x - x);
  const Eigen::Matrix2d Linv = d.J * crba(model, d, q).llt().solve(Eigen::MatrixXd(d.J.transpose()));
  const double f = p.force + p.force_gain * (p.force - n.dot(r.measured_force));
  const Vector2d expected = a - n * n.dot(a) - p.normal_damping * n.dot(xd) * n + Linv * n * (n.dot(r.measured_force) - f);
  std::printf("hybrid law: |xdd - expected| = %.1e m/s^2 of %.2f\n", (xdd - expected).norm(), expected.norm());
  CHECK((xdd - expected).norm() < 1e-6 * expected.norm());
}

TEST_CASE("impedance control: tau = J^T (K e + D e_d) + g(q) without a null-space term") {
  const Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  ImpedanceParams<double> p;
  p.stiffness = 800;
  p.damping = 40;
  ImpedanceControl<double> c(model, p);
  const VectorXd q = (VectorXd(3) << 0.3, 0.6, 0.5).finished(), qd = (VectorXd(3) << 0.2, -0.4, 0.3).finished();
  TaskReference<double> r;
  r.x << 0.9, 0.5;
  r.xd << 0.1, -0.3;
  VectorXd tau(3);
  c.compute(0.0, q, qd, r, tau);
  // J by central differences of the reference tip, g by the reference's potential energy
  Eigen::Matrix<double, 2, 3> J;
  VectorXd g(3);
  for (int j = 0; j < 3; ++j) {
    const double h = 1e-6;
    const VectorXd e = VectorXd::Unit(3, j) * h;
    J.col(j) = (tip(model, VectorXd(q + e)) - tip(model, VectorXd(q - e))) / (2 * h);
    g(j) = (harness::potential_energy<double>(model, VectorXd(q + e)) - harness::potential_energy<double>(model,
        VectorXd(q - e))) /
           (2 * h);
  }
  const VectorXd expected = J.transpose() * (p.stiffness * (r.x - tip(model, q)) + p.damping * (r.xd - J * qd)) + g;
  CHECK((tau - expected).norm() < 1e-7 * expected.norm());
}

TEST_CASE("impedance control pressing a wall: F = -K (x_r - x) at rest, F_n = K k d / (K + k)") {
  WallScene s;
  // without friction: with it, the tip ball may also roll along the wall, a mode that only the friction torque
  // about the ball's centre (arm d = r - delta) drives and that settles over minutes
  s.plant.contact->friction = 0;
  ImpedanceParams<double> p;
  p.null_damping = 5;     // the self-motion damped in the null space: it must not change the force
  const double d = 0.01;   // the reference lies d beyond where the ball touches
  PointParams<double> pt;
  pt.x << s.x_wall - s.contact.radius + d, s.tip0.y();
  const PointTask<double> point(pt);
  const sim::TaskFunction task = [&](double t, sim::Reference& r) { point(t, r); };
  const sim::Result r =
      sim::simulate(s.model, wrap(ImpedanceControl<double>(s.model, p)), task, s.q0, VectorXd::Zero(3), tight(6.0), s.plant);
  const long e = r.size() - 1;
  const Vector2d F = r.contact_force.row(e).transpose(), err = r.error.row(e).transpose();
  const double Fn = -F.x(), predicted = p.stiffness * s.contact.stiffness * d / (p.stiffness + s.contact.stiffness);
  std::printf("impedance at rest: F = (%.6f, %.6f) N, |F + K e| = %.1e N, F_n = %.9f N against %.9f N, |qd| = %.1e\n",
              F.x(), F.y(), (F + p.stiffness * err).norm(), Fn, predicted, r.qd.row(e).norm());
  CHECK(r.contact_state(e, 0) != 0);
  CHECK((F + p.stiffness * err).norm() < 1e-8 * F.norm());
  CHECK(Fn == Approx(predicted).epsilon(1e-8));
}

TEST_CASE("hybrid control: the set normal force after the stroke and while sliding along the wall, the path followed") {
  WallScene s;
  HybridForceParams<double> p;
  p.normal << -1, 0;
  p.force = 10;
  p.null_damping = 10;
  const double y0 = s.tip0.y(), stroke = 0.2, t_start = 1.5, T = 2.0, t_end = 8.0;
  LineParams<double> lp;
  lp.x0 << s.x_wall - s.contact.radius, y0;
  lp.x1 << s.x_wall - s.contact.radius, y0 + stroke;
  lp.T = T;
  lp.t0 = t_start;
  const LineTask<double> line(lp);
  const sim::TaskFunction task = [&](double t, sim::Reference& r) { line(t, r); };
  const sim::Result r =
      sim::simulate(s.model, wrap(HybridForceControl<double>(s.model, p)), task, s.q0, VectorXd::Zero(3), tight(t_end), s.plant);
  double worst_slide = 0, worst_path = 0;
  int sliding = 0;
  for (long k = 0; k < r.size(); ++k) {
    const double t = r.t(k);
    if (t > t_start + 0.2 * T && t < t_start + 0.8 * T) {  // the stroke's middle, the tip sliding
      worst_slide = std::max(worst_slide, std::abs(-r.contact_force(k, 0) - p.force) / p.force);
      sliding += r.contact_state(k, 0) == 2;
    }
    if (t > 1.0) worst_path = std::max(worst_path, std::abs(r.error(k, 1)));
  }
  const long e = r.size() - 1;
  const double at_rest = std::abs(-r.contact_force(e, 0) - p.force) / p.force;
  std::printf("hybrid: normal force error %.1e 4.5 s after the stroke, <= %.2e while sliding (%d samples slip); "
              "tangential path error <= %.2e m\n",
              at_rest, worst_slide, sliding, worst_path);
  // after the stroke the ball sticks, and the arm's self-motion rolls it on the wall with a time constant near
  // 1.4 s against the bristle: the rest of F_t and of the normal error decays with it (exact at rest: the law's test)
  CHECK(at_rest < 1e-3);
  CHECK(worst_slide < 0.01);
  CHECK(sliding > 50);
  CHECK(worst_path < 1e-3);
  CHECK(std::abs(r.x(e, 1) - (y0 + stroke)) < 1e-4);  // where the stroke ends
}
