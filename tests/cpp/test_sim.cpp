// The CVODE driver: conservation laws, an independent integrator, the closed loop of control (16), failures.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <limits>
#include <random>

#include <cvode/cvode.h>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include "harness.hpp"
#include "harness_sim.hpp"

using namespace nrplanar;
using harness::wrap;
using harness::wrap_task;
using sim::Options;
using sim::Reference;
using sim::Result;
using sim::SimulationError;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

double energy(const Modeld& model, const VectorXd& q, const VectorXd& qd) {
  return harness::kinetic_energy<double>(model, q, qd) + harness::potential_energy<double>(model, q);
}

sim::ControllerFunction passive() {
  return [](double, const VectorXd&, const VectorXd&, const Reference&, VectorXd& tau) { tau.setZero(); };
}


/// Joint angles of a 5-R arm whose tip is at a given distance: the initial configuration of the line tests.
VectorXd q5() {
  VectorXd q(5);
  q << 0.3, 0.4, 0.5, 0.3, 0.2;
  return q;
}

Vector2d tip(const Modeld& model, const VectorXd& q) { return harness::joint<double>(model, q, model.n()); }

/// Composite Simpson's rule on uniform samples (an even number of intervals).
double simpson(const VectorXd& f, double h) {
  const long m = f.size() - 1;
  REQUIRE(m % 2 == 0);
  double s = f(0) + f(m);
  for (long i = 1; i < m; ++i) s += (i % 2 ? 4.0 : 2.0) * f(i);
  return s * h / 3.0;
}

}  // namespace

TEST_CASE("passive arm without friction conserves energy over 10 s") {
  const Modeld model = Modeld::uniform(3, 0.8, 1.5);
  VectorXd q0(3), qd0(3);
  q0 << 0.5, -0.3, 0.8;
  qd0 << 1.0, -1.0, 0.5;
  Options o;
  o.t_end = 10.0;
  o.dt = 0.05;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  for (auto method : {sim::Method::adams, sim::Method::bdf}) {
    o.method = method;
    const Result r = sim::simulate(model, passive(), {}, q0, qd0, o);
    REQUIRE(r.t(r.size() - 1) == Approx(10.0));
    const double E0 = energy(model, q0, qd0);
    double worst = 0;
    for (long k = 0; k < r.size(); ++k)
      worst = std::max(worst, std::abs(energy(model, r.q.row(k).transpose(), r.qd.row(k).transpose()) - E0));
    const double rel = worst / std::abs(E0);
    std::cout << "energy drift (" << (method == sim::Method::adams ? "Adams" : "BDF") << "): " << rel
              << " relative, E0 = " << E0 << " J, steps " << r.stats.steps << ", rhs " << r.stats.rhs_evals << "\n";
    CHECK(rel <= 1e-8);
  }
}

TEST_CASE("with friction the energy decays as the integral of qd^T B qd") {
  Eigen::Matrix3d B;
  B << 0.6, 0.1, 0.0, 0.1, 0.4, 0.05, 0.0, 0.05, 0.3;
  const Modeld model(Eigen::Vector3d(1.0, 0.8, 0.6), Eigen::Vector3d(0.5, 0.4, 0.3), Eigen::Vector3d(2, 1.5, 1),
                     Eigen::Vector3d(0.2, 0.1, 0.05), B, 0.3);
  VectorXd q0(3), qd0(3);
  q0 << 0.2, 0.7, -0.4;
  qd0 << 0.5, 0.0, -1.0;
  Options o;
  o.t_end = 4.0;
  o.dt = 1e-3;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  const Result r = sim::simulate(model, passive(), {}, q0, qd0, o);
  VectorXd power(r.size());
  for (long k = 0; k < r.size(); ++k) power(k) = r.qd.row(k) * B * r.qd.row(k).transpose();
  const double E0 = energy(model, q0, qd0);
  const double E1 = energy(model, r.q.bottomRows(1).transpose(), r.qd.bottomRows(1).transpose());
  const double dissipated = simpson(power, o.dt);
  const double err = std::abs((E0 - E1) - dissipated) / std::abs(E0);
  std::cout << "friction: E0 - E(4 s) = " << E0 - E1 << " J, integral of qd^T B qd = " << dissipated
            << " J, relative mismatch " << err << "\n";
  CHECK(dissipated > 0.1);
  CHECK(err <= 1e-8);
}

namespace {
/// Fixed-step classical Runge-Kutta on the same closed loop, with its own forward dynamics (dynmodel plus an
/// LDLT solve) and with the input either evaluated at every stage or held over each control period.
VectorXd rk4(const Modeld& model, sim::ControllerFunction ctrl, const VectorXd& q0, const VectorXd& qd0, double t_end,
             double h, double period) {
  Data<double> data(model);
  const long n = model.n();
  VectorXd tau(n);
  Reference ref;
  bool held = period > 0;
  auto f = [&](double t, const VectorXd& y) {
    const VectorXd q = y.head(n), qd = y.tail(n);
    if (!held) ctrl(t, q, qd, ref, tau);
    dynmodel(model, data, q, qd);
    VectorXd dy(2 * n);
    dy << qd, data.H.ldlt().solve(tau - data.h - model.B() * qd - data.g);
    return dy;
  };
  VectorXd y(2 * n);
  y << q0, qd0;
  const long steps = std::lround(t_end / h), per_tick = held ? std::lround(period / h) : 0;
  for (long k = 0; k < steps; ++k) {
    const double t = k * h;
    if (held && k % per_tick == 0) ctrl(t, y.head(n), y.tail(n), ref, tau);
    const VectorXd k1 = f(t, y), k2 = f(t + h / 2, y + h / 2 * k1), k3 = f(t + h / 2, y + h / 2 * k2),
                   k4 = f(t + h, y + h * k3);
    y += h / 6 * (k1 + 2 * k2 + 2 * k3 + k4);
  }
  return y;
}
}  // namespace

TEST_CASE("CVODE agrees with an independent fixed-step RK4, continuous and sampled control") {
  std::mt19937 rng(7);
  const Modeld model = harness::random_model(3, rng);
  VectorXd q0(3), qd0(3), q_ref(3);
  q0 << 0.1, 0.5, -0.2;
  qd0 << 0.3, -0.2, 0.4;
  q_ref << 0.8, -0.4, 0.6;
  const auto ctrl = wrap(PdGravityControl<double>(model, harness::joint_gains<PdGravityParams<double>>(q_ref, 40.0,
      8.0)));
  Options o;
  o.t_end = 2.0;
  o.dt = 0.5;
  o.rtol = 1e-12;
  o.atol = 1e-13;
  for (double period : {0.0, 0.01}) {
    o.control_period = period;
    const Result r = sim::simulate(model, ctrl, {}, q0, qd0, o);
    const VectorXd y = rk4(model, ctrl, q0, qd0, 2.0, 1e-4, period);
    VectorXd yc(6);
    yc << r.q.bottomRows(1).transpose(), r.qd.bottomRows(1).transpose();
    const double err = (yc - y).cwiseAbs().maxCoeff();
    std::cout << "CVODE vs RK4 (control period " << period << "): max |y - y_rk4| = " << err << " at t = 2, "
              << r.stats.steps << " steps, " << r.stats.reinits << " re-inits\n";
    CHECK(err <= 1e-7);
    if (period > 0) CHECK(r.stats.reinits == 200);
  }
}

TEST_CASE("sampled control holds the torque between ticks") {
  const Modeld model = Modeld::uniform(2);
  VectorXd q_ref(2);
  q_ref << 0.5, 0.5;
  const auto ctrl = wrap(PdGravityControl<double>(model, harness::joint_gains<PdGravityParams<double>>(q_ref, 30.0,
      5.0)));
  Options o;
  o.t_end = 0.1;
  o.output_times = {0.0, 0.01, 0.015, 0.019, 0.02};
  o.control_period = 0.01;
  const Result r = sim::simulate(model, ctrl, {}, VectorXd::Zero(2), VectorXd::Zero(2), o);
  // 0.015 and 0.019 lie in the hold interval of the tick at 0.01; 0.02 is the next tick.
  CHECK((r.tau.row(2) - r.tau.row(1)).norm() == 0.0);
  CHECK((r.tau.row(3) - r.tau.row(1)).norm() == 0.0);
  CHECK((r.tau.row(4) - r.tau.row(1)).norm() > 0.0);
}

TEST_CASE("control (16) with the exact model keeps a 5-R arm on the line") {
  std::mt19937 rng(3);
  const Modeld model = harness::random_model(5, rng);
  const VectorXd q0 = q5();
  const Vector2d x0 = tip(model, q0);
  const LineTask<double> line = harness::line(x0, x0 + Vector2d(-0.6, 0.4), 2.0, 0.5);
  Options o;
  o.t_end = 3.0;
  o.dt = 0.01;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  const Result r = sim::simulate(model, wrap(PseudoinverseControl<double>(model,
      harness::gains<PseudoinverseParams<double>>(100.0, 20.0))),
                                 wrap_task(line), q0, VectorXd::Zero(5), o);
  const double worst = r.error.rowwise().norm().maxCoeff();
  std::cout << "control (16) on the line: max task error " << worst << " m, reference moved "
            << (r.x_ref.bottomRows(1) - r.x_ref.topRows(1)).norm() << " m\n";
  CHECK(worst <= 1e-8);
  CHECK((r.x.bottomRows(1).transpose() - (x0 + Vector2d(-0.6, 0.4))).norm() <= 1e-8);

  // With self-motion damping the task stays exact as well, and the null-space velocity dies out.
  auto ns = harness::gains<PseudoinverseParams<double>>(100, 20);
  ns.null_damping = 5.0;
  const Result rd = sim::simulate(model, wrap(PseudoinverseControl<double>(model, ns)),
                                  wrap_task(line), q0, VectorXd::Zero(5), o);
  CHECK(rd.error.rowwise().norm().maxCoeff() <= 1e-8);
}

TEST_CASE("started off the path, the task error decays as the closed-loop gains predict") {
  std::mt19937 rng(5);
  const Modeld model = harness::random_model(5, rng);
  const VectorXd q0 = q5();
  const Vector2d e0(0.05, -0.03);  // x_r(0) - x(0)
  const Vector2d xr0 = tip(model, q0) + e0;
  const LineTask<double> line = harness::line(xr0, xr0 + Vector2d(-0.5, 0.2), 1.5);
  const double wn = 8.0, zeta = 0.7;  // e_dd + 2 zeta wn e_d + wn^2 e = 0, e_d(0) = xd_r(0) - J qd0 = 0
  Options o;
  o.t_end = 1.5;
  o.dt = 0.01;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  for (int variant = 0; variant < 3; ++variant) {
    const double kp = wn * wn, kv = 2 * zeta * wn;
    sim::ControllerFunction c =
        variant == 0   ? wrap(PseudoinverseControl<double>(model, harness::gains<PseudoinverseParams<double>>(kp, kv)))
        : variant == 1 ? wrap(OperationalSpaceControl<double>(model,
            harness::gains<OperationalSpaceParams<double>>(kp, kv)))
                       : wrap(MinimumTorqueControl<double>(model, harness::gains<MinimumTorqueParams<double>>(kp, kv)));
    const Result r = sim::simulate(model, c, wrap_task(line), q0, VectorXd::Zero(5), o);
    const double wd = wn * std::sqrt(1 - zeta * zeta);
    double worst = 0;
    for (long k = 0; k < r.size(); ++k) {
      const double t = r.t(k);
      const double s = std::exp(-zeta * wn * t) * (std::cos(wd * t) + zeta * wn / wd * std::sin(wd * t));
      worst = std::max(worst, (r.error.row(k).transpose() - s * e0).norm());
    }
    std::cout << "off-path start, controller " << variant << ": max |e - e_predicted| = " << worst << " m\n";
    CHECK(worst <= 1e-7);
  }
}

TEST_CASE("kinematic simulation: closed-loop IK on a splined path") {
  const Modeld model = Modeld::uniform(4, 0.5);
  VectorXd q0(4);
  q0 << 0.4, 0.6, 0.5, 0.4;
  const Vector2d x0 = tip(model, q0);
  Eigen::Matrix<double, 2, Eigen::Dynamic> P(2, 4);
  P.col(0) = x0;
  P.col(1) = x0 + Vector2d(-0.3, 0.2);
  P.col(2) = x0 + Vector2d(-0.6, 0.0);
  P.col(3) = x0 + Vector2d(-0.8, 0.3);
  const SplinePathTask<double> path = harness::path(P, 0.3, 0.4);
  Options o;
  o.t_end = path.duration();
  o.dt = 0.01;
  o.rtol = 1e-12;
  o.atol = 1e-12;
  ClikParams<double> ns;
  ns.K = 20.0;
  ns.criterion_gain = 0.5;
  ns.criterion = gradient_of(Manipulability<double>(model));
  ClikControl<double> clik(model, ns);
  auto vel = [&](double t, const VectorXd& q, const Reference& r, VectorXd& qd) { clik.compute(t, q, r, qd); };
  const Result r = sim::simulate_kinematic(model, vel, wrap_task(path), q0, o);
  const double worst = r.error.rowwise().norm().maxCoeff();
  std::cout << "CLIK on the spline: max task error " << worst << " m over " << o.t_end << " s\n";
  CHECK(worst <= 1e-8);
  CHECK(r.tau.cols() == 0);

  // Off the path: e_d = -K e, so e(t) = e0 exp(-K t).
  const Vector2d e0(0.02, 0.01);
  const SplinePathTask<double> shifted = harness::path(P.colwise() + e0, 0.3, 0.4);
  ClikParams<double> k20;
  k20.K = 20.0;
  ClikControl<double> plain(model, k20);
  auto vel2 = [&](double t, const VectorXd& q, const Reference& rr, VectorXd& qd) { plain.compute(t, q, rr, qd); };
  const Result r2 = sim::simulate_kinematic(model, vel2, wrap_task(shifted), q0, o);
  double dev = 0;
  for (long k = 0; k < r2.size(); ++k)
    dev = std::max(dev, (r2.error.row(k).transpose() - std::exp(-20.0 * r2.t(k)) * e0).norm());
  CHECK(dev <= 1e-7);
}

TEST_CASE("a controller returning NaN at t = 0.5 gives a SimulationError at about 0.5 with the partial result") {
  const Modeld model = Modeld::uniform(3);
  VectorXd q_ref(3);
  q_ref << 0.5, 0.2, -0.3;
  PdGravityControl<double> pd(model, harness::joint_gains<PdGravityParams<double>>(q_ref, 50.0, 10.0));
  auto bad = [pd](double t, const VectorXd& q, const VectorXd& qd, const Reference& r, VectorXd& tau) mutable {
    pd.compute(t, q, qd, r, tau);
    if (t >= 0.5) tau(1) = std::numeric_limits<double>::quiet_NaN();
  };
  Options o;
  o.t_end = 1.0;
  o.dt = 0.01;
  const Result full = sim::simulate(model, wrap(pd), {}, VectorXd::Zero(3), VectorXd::Zero(3), o);
  try {
    sim::simulate(model, bad, {}, VectorXd::Zero(3), VectorXd::Zero(3), o);
    FAIL("no SimulationError");
  } catch (const SimulationError& e) {
    std::cout << "NaN injection: " << e.what() << "\n";
    CHECK(e.time() <= 0.5);
    CHECK(e.time() >= 0.5 - 1e-6);
    CHECK(e.flag() <= 0);  // found by CVODE (flag < 0) or at the output sample at 0.5 (flag 0)
    CHECK_THAT(e.what(), Catch::Contains("non-finite torque tau[1]"));
    const Result& p = e.partial_result();
    REQUIRE(p.size() >= 51);  // 0, 0.01, ..., 0.5 (if reached) and the last state
    CHECK(p.t(p.size() - 1) == Approx(e.time()));
    // Nothing computed is lost: the rows up to 0.49 are those of the run without the fault.
    CHECK((p.q.topRows(50) - full.q.topRows(50)).cwiseAbs().maxCoeff() <= 1e-12);
  }
}

TEST_CASE("exceptions from the controller are carried through CVODE, not across it") {
  const Modeld model = Modeld::uniform(2);
  auto throwing = [](double t, const VectorXd&, const VectorXd&, const Reference&, VectorXd& tau) {
    if (t > 0.3) throw std::domain_error("controller gave up");
    tau.setZero();
  };
  Options o;
  o.t_end = 1.0;
  try {
    sim::simulate(model, throwing, {}, VectorXd::Zero(2), VectorXd::Zero(2), o);
    FAIL("no SimulationError");
  } catch (const SimulationError& e) {
    CHECK(e.flag() == CV_RHSFUNC_FAIL);
    CHECK(e.time() <= 0.3 + 1e-12);
    CHECK(e.time() >= 0.2);
    CHECK_THAT(e.what(), Catch::Contains("controller gave up"));
    REQUIRE(e.cause());
    CHECK_THROWS_AS(std::rethrow_exception(e.cause()), std::domain_error);
  }

  // Too much work: the solver's own failure, with CVODE's message.
  o.max_steps = 5;
  o.dt = 0.5;
  try {
    sim::simulate(model, passive(), {}, VectorXd::Constant(2, 0.3), VectorXd::Zero(2), o);
    FAIL("no SimulationError");
  } catch (const SimulationError& e) {
    CHECK(e.flag() == CV_TOO_MUCH_WORK);
    CHECK(!e.solver_message().empty());
    CHECK(!e.cause());
    CHECK(e.partial_result().size() >= 1);
  }
}

TEST_CASE("invalid options and sizes are rejected with the offending name") {
  const Modeld model = Modeld::uniform(3);
  const VectorXd z = VectorXd::Zero(3);
  auto expect = [&](Options o, const std::string& name) {
    CHECK_THROWS_WITH(sim::simulate(model, passive(), {}, z, z, o), Catch::Contains(name));
  };
  Options base;
  base.t_end = 1.0;
  Options o;
  expect(o, "t_end: needed");  // the end time has no default
  o = base;
  o.rtol = -1e-6;
  expect(o, "rtol");
  o = base;
  o.atol = 0;
  expect(o, "atol");
  o = base;
  o.t_end = 0.0;
  expect(o, "t_end");
  o = base;
  o.t0 = 2.0;
  o.t_end = 1.0;
  expect(o, "t_end");
  o = base;
  o.dt = 0;
  expect(o, "dt");
  o = base;
  o.output_times = {0.0, 0.5, 0.4};
  expect(o, "output_times");
  o = base;
  o.output_times = {0.0, 2.0};
  expect(o, "output_times");
  o = base;
  o.max_steps = 0;
  expect(o, "max_steps");
  o = base;
  o.control_period = -0.01;
  expect(o, "control_period");
  o = base;
  o.max_step = -1;
  expect(o, "max_step");
  CHECK_THROWS_AS(sim::simulate(model, passive(), {}, VectorXd::Zero(2), z, {}), std::invalid_argument);
  CHECK_THROWS_WITH(sim::simulate(model, passive(), {}, z, VectorXd::Zero(4), {}), Catch::Contains("qd0"));
  CHECK_THROWS_WITH(sim::simulate(model, {}, {}, z, z, {}), Catch::Contains("controller"));
}

TEST_CASE("a singular start: the plain pseudoinverse fails clearly, damped least squares passes through") {
  const Modeld model = Modeld::uniform(3);
  const VectorXd q0 = VectorXd::Zero(3);  // stretched along x: J loses rank
  const PointTask<double> target = harness::point(Vector2d(2.4, 0.6));
  Options o;
  o.t_end = 4.0;
  o.dt = 0.01;
  try {
    sim::simulate(model, wrap(PseudoinverseControl<double>(model)), wrap_task(target), q0, q0, o);
    FAIL("no SimulationError");
  } catch (const SimulationError& e) {
    std::cout << "plain pseudoinverse at the singularity: " << e.what() << "\n";
    CHECK(e.time() == 0.0);
    CHECK_THAT(e.what(), Catch::Contains("singular configuration"));
    CHECK_THROWS_AS(std::rethrow_exception(e.cause()), SingularityError);
  }
  const Result r = sim::simulate(model, wrap(DampedLeastSquaresControl<double>(model,
      harness::gains<DampedLeastSquaresParams<double>>(25, 10))),
                                 wrap_task(target), q0, q0, o);
  const double final_error = r.error.bottomRows(1).norm();
  std::cout << "damped least squares from the singularity: final error " << final_error << " m\n";
  CHECK(final_error <= 1e-4);
}

TEST_CASE("forward dynamics satisfies the equation of motion") {
  std::mt19937 rng(11);
  const Modeld model = harness::random_model(4, rng);
  sim::ForwardDynamics fd(model);
  Data<double> data(model);
  for (int trial = 0; trial < 5; ++trial) {
    const VectorXd q = harness::random_vector(4, rng), qd = harness::random_vector(4, rng),
        tau = harness::random_vector(4, rng, 20);
    VectorXd qdd(4);
    fd(q, qd, tau, qdd);
    dynmodel(model, data, q, qd);
    CHECK((data.H * qdd + data.h + model.B() * qd + data.g - tau).norm() <= 1e-10 * (1 + tau.norm()));
  }
}

TEST_CASE("output times and controller ticks an ulp apart count as one") {
  const Modeld model = Modeld::uniform(3);
  const auto ctrl = wrap(PdGravityControl<double>(model,
      harness::joint_gains<PdGravityParams<double>>(VectorXd::Constant(3, 0.3), 30.0, 6.0)));
  for (double dt : {0.1, 0.05, 0.07}) {
    Options o;
    o.t_end = 3.0;
    o.dt = dt;  // 3 * 0.1 = 0.30000000000000004, one ulp after the tick at 0.3
    o.control_period = 0.3;
    const Result r = sim::simulate(model, ctrl, {}, VectorXd::Zero(3), VectorXd::Zero(3), o);
    CHECK(r.t(r.size() - 1) == 3.0);
    CHECK(r.stats.reinits == 10);
  }
}
