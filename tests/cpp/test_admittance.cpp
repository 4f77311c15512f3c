// Admittance control (control/admittance.hpp): the law against the tip acceleration its torque produces (the
// articulated-body algorithm and the reference's link-by-link kinematics), its states' rates against the
// admittance written out; in the simulator, the compliant frame's step response against the closed-form
// mass-spring-damper, the sampled controller's states against the explicit Euler recursion, and pressing a wall:
// the contact force at rest equals F_d + K (x - x_r), F_d exactly when K = 0.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>
#include <memory>

#include <nrplanar/control.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/blueprint.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include "harness.hpp"
#include "harness_sim.hpp"

using namespace nrplanar;
using harness::tight;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

Vector2d tip(const Modeld& model, const VectorXd& q) { return harness::joint<double>(model, q, model.n()); }

/// J qdd + Jd qd for tau and the environment's tip force F: qdd by aba from tau + J^T F, the second derivative
/// of the reference tip along q + s qd + s^2/2 qdd by central differences.
Vector2d tip_acceleration(const Modeld& model, const VectorXd& q, const VectorXd& qd, const VectorXd& tau,
                          const Vector2d& F) {
  Data<double> d(model);
  fast_kinematics(model, d, q, qd);
  const VectorXd qdd = aba(model, d, q, qd, VectorXd(tau + d.J.transpose() * F));
  const double h = 1e-4;
  const auto x_at = [&](double s) { return tip(model, VectorXd(q + s * qd + 0.5 * s * s * qdd)); };
  return (x_at(h) - 2 * x_at(0) + x_at(-h)) / (h * h);
}

/// The controller behind a ControllerFunction, its signals and its states, as a C++ user hands them to simulate.
struct Bound {
  std::shared_ptr<AdmittanceControl<double>> c;
  sim::ControllerFunction f;
  sim::Signals signals;
  sim::ControllerStates states;
  Bound(const Modeld& model, const AdmittanceParams<double>& p)
      : c(std::make_shared<AdmittanceControl<double>>(model, p)),
        f([k = c](double t, const VectorXd& q, const VectorXd& qd, const sim::Reference& r, VectorXd& tau) {
          k->compute(t, q, qd, r, tau);
        }),
        signals(sim::signals_of(std::shared_ptr<const AdmittanceControl<double>>(c))), states(sim::states_of(c)) {}
  sim::Result run(const Modeld& model, const sim::TaskFunction& task, const VectorXd& q0, const sim::Options& o,
                  const sim::Plant& plant = {}) const {
    return sim::simulate(model, f, task, q0, VectorXd::Zero(model.n()), o, plant, signals, states);
  }
};


const Modeld arm = Modeld::uniform(3, 0.4, 1.0, 0.2);
const VectorXd q_start = (VectorXd(3) << -0.6, 1.2, 0.9).finished();

/// M [kg], D [N s/m], K [N/m], F_d [N], the inner gains Kp [1/s^2], Kv [1/s] and the self-motion damping [1/s].
AdmittanceParams<double> admittance(double M, double D, double K, const Vector2d& F, double Kp, double Kv,
                                    double null_damping) {
  AdmittanceParams<double> p;
  p.mass = M;
  p.damping = D;
  p.stiffness = K;
  p.force = F;
  p.Kp = Kp;
  p.Kv = Kv;
  p.null_damping = null_damping;
  return p;
}

/// The reference of the free-space runs: the tip held where it starts.
struct HoldStart {
  PointTask<double> point{start()};
  static PointParams<double> start() {
    PointParams<double> p;
    p.x = tip(arm, q_start);
    return p;
  }
  void operator()(double t, sim::Reference& r) const { point(t, r); }
};

}  // namespace

TEST_CASE("admittance law: xdd = xdd_c + Kv (xd_c - xd) + Kp (x_c - x), edd = (F_m - F_d - D ed - K e) / M") {
  // the self-motion damping must not reach the tip
  const AdmittanceParams<double> p = admittance(2.5, 30, 400, Vector2d(3, -1), 150, 25, 4);
  AdmittanceControl<double> c(arm, p);
  const VectorXd q = (VectorXd(3) << 0.3, 0.6, 0.5).finished(), qd = (VectorXd(3) << 0.2, -0.4, 0.3).finished();
  TaskReference<double> r;
  r.x << 0.9, 0.5;
  r.xd << 0.1, -0.3;
  r.xdd << 0.2, 0.4;
  r.measured_force << 4.0, 1.5;
  const double z[4] = {0.01, -0.02, 0.3, 0.1};
  c.set_states(z);
  VectorXd tau(3);
  c.compute(0.0, q, qd, r, tau);
  double zdot[4];
  c.state_rates(zdot);
  const Vector2d e(z[0], z[1]), ed(z[2], z[3]);
  const Vector2d edd = (r.measured_force - p.force - p.damping * ed - p.stiffness * e) / p.mass;
  CHECK(zdot[0] == z[2]);
  CHECK(zdot[1] == z[3]);
  CHECK(Vector2d(zdot[2], zdot[3]).isApprox(edd, 1e-14));
  CHECK(c.offset_x() == z[0]);
  CHECK(c.offset_y() == z[1]);
  Data<double> d(arm);
  fast_kinematics(arm, d, q, qd);
  const Vector2d xd = d.J * qd;
  const Vector2d expected =
      r.xdd + edd + p.Kv * (r.xd + ed - xd) + p.Kp * (r.x + e - tip(arm, q));
  const Vector2d xdd = tip_acceleration(arm, q, qd, tau, r.measured_force);
  std::printf("admittance law: |xdd - expected| = %.1e m/s^2 of %.2f\n", (xdd - expected).norm(), expected.norm());
  CHECK((xdd - expected).norm() < 1e-6 * expected.norm());
}

TEST_CASE("admittance in free space: the compliant frame's step response is the mass-spring-damper's") {
  const AdmittanceParams<double> p = admittance(1, 6, 100, Vector2d(2, -1), 400, 40, 5);  // zeta = 0.3
  const Bound b(arm, p);
  const Vector2d x_r = HoldStart::start().x;
  const sim::Result r = b.run(arm, HoldStart(), q_start, tight(4.0));
  REQUIRE(r.signal_names == std::vector<std::string>{"offset_x", "offset_y"});
  const double wn = 10, zeta = 0.3, wd = wn * std::sqrt(1 - zeta * zeta);
  const Vector2d e_inf = -p.force / p.stiffness;
  double worst = 0;
  for (long k = 0; k < r.size(); ++k) {
    const double t = r.t(k);
    const double shape =
        1 - std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta / std::sqrt(1 - zeta * zeta) * std::sin(wd * t));
    worst = std::max(worst, (Vector2d(r.signals(k, 0), r.signals(k, 1)) - e_inf * shape).norm());
  }
  const long e = r.size() - 1;
  const double follow = (r.x.row(e).transpose() - x_r - e_inf).norm();
  std::printf("admittance step: offset vs closed form <= %.1e m (of %.3f), tip off x_r + e_inf by %.1e m at 4 s\n",
              worst, e_inf.norm(), follow);
  CHECK(worst < 1e-8);
  CHECK(follow < 1e-6);
}

TEST_CASE("admittance, sampled: the states advance by explicit Euler steps of the control period") {
  const AdmittanceParams<double> p = admittance(1, 6, 100, Vector2d(2, -1), 400, 40, 0);
  const Bound b(arm, p);
  sim::Options o = tight(1.0);
  o.control_period = 0.01;
  const sim::Result r = b.run(arm, HoldStart(), q_start, o);
  Vector2d e = Vector2d::Zero(), ed = Vector2d::Zero();  // free space: F_m = 0
  double worst = 0;
  for (long k = 0; k < r.size(); ++k) {  // sample k shows tick k's call, made on the states at t_k
    worst = std::max(worst, (Vector2d(r.signals(k, 0), r.signals(k, 1)) - e).norm());
    const Vector2d edd = (-p.force - p.damping * ed - p.stiffness * e) / p.mass;
    e += o.control_period * ed;
    ed += o.control_period * edd;
  }
  std::printf("admittance sampled: states vs the Euler recursion <= %.1e m over %ld ticks\n", worst, r.size());
  CHECK(r.size() == 101);
  CHECK(worst < 1e-10);
}

TEST_CASE("admittance pressing a wall: at rest F = F_d + K (x - x_r), F_d itself with K = 0") {
  const double gap = 0.005;
  ContactParams<double> contact;
  contact.friction = 0;  // no slow rolling mode of the ball (test_force_control.cpp)
  const Vector2d tip0 = tip(arm, q_start);
  const double x_wall = tip0.x() + contact.radius + gap;
  sim::Plant plant;
  Segment<double> wall;
  wall.a << x_wall, -1;
  wall.b << x_wall, 1;
  plant.world.add(wall);
  plant.contact = contact;
  PointParams<double> pt;
  pt.x << x_wall - contact.radius, tip0.y();  // the reference where the ball touches
  const PointTask<double> point(pt);
  const sim::TaskFunction task = [&](double t, sim::Reference& r) { point(t, r); };
  for (const double K : {0.0, 500.0}) {
    // F_d: the wall of normal (-1, 0) pushing back with 10 N
    const AdmittanceParams<double> p = admittance(1, 200, K, Vector2d(-10, 0), 400, 40, 5);
    const Bound b(arm, p);
    const sim::Result r = b.run(arm, task, q_start, tight(6.0), plant);
    const long e = r.size() - 1;
    const Vector2d F = r.contact_force.row(e).transpose(), x = r.x.row(e).transpose();
    const Vector2d expected = p.force + K * (x - pt.x);
    std::printf("admittance K = %g at the wall: F = (%.9f, %.9f) N, |F - F_d - K (x - x_r)| = %.1e N, |qd| = %.1e\n", K,
                F.x(), F.y(), (F - expected).norm(), r.qd.row(e).norm());
    CHECK(r.contact_state(e, 0) != 0);
    CHECK((F - expected).norm() < 1e-8 * F.norm());
    CHECK(r.measured_force.row(e).transpose() == F);  // the tip ball is the only contact, no sensor: the true force
  }
}

TEST_CASE("admittance: without its states a differentiated run is refused") {
  CHECK_THROWS_AS(sim::controller_blueprint<AdmittanceControl<double>>(arm, AdmittanceParams<double>()),
                  ParameterError);
  AdmittanceParams<double> bad;
  bad.mass = 0;
  CHECK_THROWS_WITH(AdmittanceControl<double>(arm, bad), Catch::Contains("mass"));
}
