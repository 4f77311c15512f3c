// Adjoint gradients of whole runs against the forward-sensitivity route (the same cost integrated by Simpson's rule
// on a dense output grid whose panels end at the reference's breakpoints) and against central differences of the
// cost; a user's integrand; the refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/criteria/joint_limit_distance.hpp>
#include <nrplanar/criteria/manipulability.hpp>
#include <nrplanar/criteria/obstacle_clearance.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/adjoint.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

using Control = PseudoinverseControl<double>;
using Line = LineTask<double>;

/// The paper's example 1 shortened to 4 s, on a controller built 10 % off the plant's masses and inertias.
struct Example1 {
  Modeld model = Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  Modeld nominal = model;
  VectorXd q0 = (VectorXd(5) << 1.4, -0.5, -0.6, -0.5, -0.4).finished();
  VectorXd qd0 = VectorXd::Zero(5);
  Control::Params control;
  Line::Params line;
  sim::Options options;

  Example1() {
    ArmParams<double> p = model.params();
    p.m *= 1.1;
    p.I *= 0.9;
    nominal = Modeld(p);
    control.Kp = 400;
    control.Kv = 40;
    control.null_damping = 2;
    Data<double> d(model);
    fast_kinematics(model, d, q0, qd0);
    line.x0 = d.x;
    line.x1 = Vector2d(0.75, 0.55);
    line.T = 2;
    line.t0 = 0.25;
    options.t_end = 4;
    options.dt = 1e-3;  // the reference's breakpoints t0 and t0 + T at even sample indices: Simpson's panels end there
    options.rtol = 1e-12;
    options.atol = 1e-14;
  }
  sim::ControllerBlueprint cb() const { return sim::controller_blueprint<Control>(nominal, control); }
  sim::TaskBlueprint tb() const { return sim::task_blueprint<Line>(line); }

  sim::AdjointGradient adjoint(const std::vector<std::string>& wrt, const sim::Cost& cost) const {
    return sim::adjoint_gradient(model, cb(), tb(), q0, qd0, wrt, cost, options);
  }
  sim::Result forward(const std::vector<std::string>& wrt) const {
    sim::Differentiation d;
    d.parameters = wrt;
    return sim::simulate_differentiated(model, cb(), tb(), q0, qd0, d, options);
  }
};

/// Composite Simpson's rule on the uniform samples t (an odd number of them).
double simpson(const VectorXd& t, const VectorXd& f) {
  const long m = t.size() - 1;
  REQUIRE(m % 2 == 0);
  double s = f(0) + f(m);
  for (long k = 1; k < m; ++k) s += (k % 2 ? 4 : 2) * f(k);
  return s * (t(m) - t(0)) / (3.0 * m);
}

/// The cost and its gradient from the forward sensitivities of r: tracking |e|^2 + effort |tau|^2 + |qd|^2 (the
/// user's integrand of the tests, when `user`) by Simpson's rule, plus terminal |e(T)|^2.
std::pair<double, VectorXd> forward_cost(const sim::Result& r, const sim::Cost& c, bool user) {
  const long T = r.size(), n = r.q.cols(), d = 2 * n, p = r.sensitivity.cols() / d;
  VectorXd l(T);
  MatrixXd dl(T, p);
  for (long k = 0; k < T; ++k) {
    const Vector2d e = r.error.row(k).transpose();
    const VectorXd tau = r.tau.row(k).transpose(), qd = r.qd.row(k).transpose();
    l(k) = c.tracking * e.squaredNorm() + c.effort * tau.squaredNorm() + (user ? qd.squaredNorm() : 0.0);
    for (long j = 0; j < p; ++j) {
      double s = 0;
      for (long i = 0; i < 2; ++i) s += 2 * c.tracking * e(i) * r.error_sensitivity(k, 2 * j + i);
      for (long i = 0; i < n; ++i) {
        s += 2 * c.effort * tau(i) * r.tau_sensitivity(k, n * j + i);
        if (user) s += 2 * qd(i) * r.sensitivity(k, d * j + n + i);
      }
      dl(k, j) = s;
    }
  }
  double value = simpson(r.t, l);
  VectorXd grad(p);
  for (long j = 0; j < p; ++j) grad(j) = simpson(r.t, dl.col(j));
  const Vector2d eT = r.error.row(T - 1).transpose();
  value += c.terminal * eT.squaredNorm();
  for (long j = 0; j < p; ++j)
    grad(j) += 2 * c.terminal *
               (eT(0) * r.error_sensitivity(T - 1, 2 * j) + eT(1) * r.error_sensitivity(T - 1, 2 * j + 1));
  return {value, grad};
}

/// l = |qd|^2 (twice the kinetic energy of unit inertias), as a user's integrand.
double qd_squared(double, const VectorXd&, const VectorXd& qd, const VectorXd&, const Vector2d&,
                  sim::IntegrandPartials& d) {
  d.qd = 2 * qd;
  return qd.squaredNorm();
}

const std::vector<std::string> kAll{"Kp", "Kv", "null_damping", "x1", "T", "L", "Lc", "m",
                                    "I",  "B",  "m_load",       "g0", "q0", "qd0"};

}  // namespace

TEST_CASE("the adjoint gradient of example 1 equals the forward sensitivities' for every kind of parameter") {
  for (const auto method : {sim::Method::adams, sim::Method::bdf}) {
    Example1 e;
    e.options.method = method;
    sim::Cost cost;
    cost.tracking = 1e4;
    cost.effort = 1e-3;
    cost.terminal = 1e2;
    const sim::AdjointGradient g = e.adjoint(kAll, cost);
    const auto [value, grad] = forward_cost(e.forward(kAll), cost, false);
    const long n = 5;
    REQUIRE(g.gradient.size() == 3 + 2 + 1 + 5 * n + 2 + 2 * n);
    REQUIRE(g.parameters.size() == kAll.size());
    CHECK(g.parameters[3] == std::pair<std::string, long>("x1", 2));
    VectorXd diff = g.gradient - grad;
    diff(5) = 0;  // T: see below
    const double rel = diff.cwiseAbs().maxCoeff() / grad.cwiseAbs().maxCoeff();
    std::cout << (method == sim::Method::bdf ? "bdf" : "adams") << ": cost " << g.value << " (forward route "
              << value << "), gradient relative error " << rel << ", " << g.run.stats.steps << " forward and "
              << g.backward.steps << " backward steps\n";
    CHECK(std::abs(g.value - value) <= 1e-9 * value);
    CHECK(rel <= 1e-8);
    // every entry, not just the largest: the smallest gradients (the gains') to 1e-6 of themselves. But T's: the
    // integrand's derivative by T jumps at t0 + T, where the samples hold one of its two limits, so Simpson's rule
    // is O(dt) off there (T is differenced in the next test instead).
    for (long j = 0; j < grad.size(); ++j) {
      INFO("entry " << j << ": adjoint " << g.gradient(j) << ", forward " << grad(j));
      const double tol =
          j == 5 ? 1e-3 * std::abs(grad(j)) : 1e-6 * std::abs(grad(j)) + 1e-9 * grad.cwiseAbs().maxCoeff();
      CHECK(std::abs(g.gradient(j) - grad(j)) <= tol);
    }
    CHECK(g.tracking > 0);
    CHECK(g.effort > 0);
    CHECK(g.terminal > 0);
    CHECK(g.value == Approx(cost.tracking * g.tracking + cost.effort * g.effort + cost.terminal * g.terminal));
    CHECK(g.backward.steps > 0);
  }
}

TEST_CASE("a user's integrand: its gradient equals the forward route's and central differences of the cost") {
  Example1 e;
  e.options.dt = 1e-3;
  sim::Cost cost;
  cost.integrand = qd_squared;
  const std::vector<std::string> wrt{"Kv", "m", "q0"};
  const sim::AdjointGradient g = e.adjoint(wrt, cost);
  const auto [value, grad] = forward_cost(e.forward(wrt), cost, true);
  CHECK(g.integral == Approx(value).epsilon(1e-9));
  CHECK(g.value == g.integral);
  const double rel = (g.gradient - grad).cwiseAbs().maxCoeff() / grad.cwiseAbs().maxCoeff();
  CHECK(rel <= 1e-8);
  // fourth-order central differences of the adjoint run's own cost by Kv, by m_3 and by the line's T
  auto cost_at = [&](double dKv, double dm, double dT) {
    Example1 x = e;
    x.options.dt = 0.05;  // the cost is the continuous integral: the output grid does not enter it
    x.control.Kv += dKv;
    x.line.T += dT;
    ArmParams<double> p = x.model.params();
    p.m(2) += dm;
    x.model = Modeld(p);
    return x.adjoint({"Kv"}, cost).value;
  };
  auto central = [](auto f, double h) { return (8 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12 * h); };
  const double dKv = central([&](double h) { return cost_at(h, 0, 0); }, 0.4);
  const double dm = central([&](double h) { return cost_at(0, h, 0); }, 1e-3);
  const double dT = central([&](double h) { return cost_at(0, 0, h); }, 1e-3);
  const sim::AdjointGradient gT = e.adjoint({"T"}, cost);
  std::cout << "differences: Kv " << g.gradient(0) << " vs " << dKv << ", m_3 " << g.gradient(3) << " vs " << dm
            << ", T " << gT.gradient(0) << " vs " << dT << "\n";
  // dG/dKv is small (1.5e-5 of a cost near 1): the runs' global errors (1e-10), divided by h, are 1e-5 of it
  CHECK(g.gradient(0) == Approx(dKv).epsilon(1e-4));
  CHECK(g.gradient(0) == Approx(grad(0)).epsilon(1e-7));
  CHECK(g.gradient(1 + 2) == Approx(dm).epsilon(1e-7));
  CHECK(gT.gradient(0) == Approx(dT).epsilon(1e-7));
}

TEST_CASE("the energy term: the joints' |tau_i qd_i| by hand as a user's integrand, and central differences") {
  Example1 e;
  e.options.dt = 0.05;
  sim::Cost cost;
  cost.energy = 1.0;
  // the same integrand with its partials by hand: d|tau_i qd_i| = sign(tau_i qd_i) (qd_i dtau_i + tau_i dqd_i)
  sim::Cost by_hand;
  by_hand.integrand = [](double, const VectorXd&, const VectorXd& qd, const VectorXd& tau, const Vector2d&,
                         sim::IntegrandPartials& d) {
    double l = 0;
    for (long i = 0; i < qd.size(); ++i) {
      const double sign = tau(i) * qd(i) < 0 ? -1.0 : 1.0;
      l += sign * tau(i) * qd(i);
      d.tau(i) = sign * qd(i);
      d.qd(i) = sign * tau(i);
    }
    return l;
  };
  const std::vector<std::string> wrt{"Kv", "m", "x1", "q0"};
  const sim::AdjointGradient g = e.adjoint(wrt, cost), h = e.adjoint(wrt, by_hand);
  CHECK(g.energy > 1.0);  // [J]
  CHECK(g.value == g.energy);
  // the two quadratures have their own error weights, so their backward steps differ (by 5e-11 in the value)
  CHECK(g.energy == Approx(h.integral).epsilon(1e-9));
  CHECK((g.gradient - h.gradient).cwiseAbs().maxCoeff() <= 1e-9 * g.gradient.cwiseAbs().maxCoeff());
  // the continuous integral against the trapezoidal rule on 1 ms samples of the forward run (O(dt^2) off)
  e.options.dt = 1e-3;
  const sim::Result r = e.forward({});
  double sampled = 0;
  for (long k = 1; k < r.size(); ++k)
    sampled += (r.t(k) - r.t(k - 1)) / 2 *
               (r.tau.row(k).cwiseProduct(r.qd.row(k)).cwiseAbs().sum() +
                r.tau.row(k - 1).cwiseProduct(r.qd.row(k - 1)).cwiseAbs().sum());
  CHECK(g.energy == Approx(sampled).epsilon(1e-5));
  // fourth-order central differences of the cost by Kv and by m_3: each joint's power changes sign at isolated
  // instants only, so the integral of its absolute value is differentiable
  e.options.dt = 0.05;
  auto cost_at = [&](double dKv, double dm) {
    Example1 x = e;
    x.control.Kv += dKv;
    ArmParams<double> p = x.model.params();
    p.m(2) += dm;
    x.model = Modeld(p);
    return x.adjoint({"Kv"}, cost).value;
  };
  auto central = [](auto f, double step) {
    return (8 * (f(step) - f(-step)) - (f(2 * step) - f(-2 * step))) / (12 * step);
  };
  const double dKv = central([&](double step) { return cost_at(step, 0); }, 0.4);
  const double dm = central([&](double step) { return cost_at(0, step); }, 1e-3);
  std::cout << "energy " << g.energy << " J: Kv " << g.gradient(0) << " vs " << dKv << ", m_3 " << g.gradient(3)
            << " vs " << dm << ", sampled " << sampled << ", " << g.backward.steps << " backward steps\n";
  // dG/dKv is 1e-5 of G: the runs' global errors (1e-10 of G), divided by h, are 3e-5 of it
  CHECK(g.gradient(0) == Approx(dKv).epsilon(1e-4));
  CHECK(g.gradient(1 + 2) == Approx(dm).epsilon(1e-6));
}

TEST_CASE("the criterion term: manipulability by hand from its analytic gradient, and central differences by L") {
  Example1 e;
  e.options.dt = 0.05;
  sim::Cost cost;
  cost.criterion = -2.0;  // climbs the manipulability
  cost.tracking = 1e3;
  cost.w = sim::criterion_blueprint<Manipulability<double>>(e.model, {});
  // the same term through a user's integrand: w(q) and the criterion's own analytic gradient (not AutoDiff)
  sim::Cost by_hand;
  by_hand.tracking = 1e3;
  auto w = std::make_shared<Manipulability<double>>(e.model);
  by_hand.integrand = [w](double, const VectorXd& q, const VectorXd&, const VectorXd&, const Vector2d&,
                          sim::IntegrandPartials& d) {
    VectorXd grad(q.size());
    const double value = w->gradient(q, grad);
    d.q = -2.0 * grad;
    return -2.0 * value;
  };
  // by hand covers what w(q) depends on through q alone: the gains, the task, the initial state
  const std::vector<std::string> wrt{"Kp", "null_damping", "x1", "q0"};
  const sim::AdjointGradient g = e.adjoint(wrt, cost), h = e.adjoint(wrt, by_hand);
  CHECK(g.criterion > 0.1);  // [m^2 s]
  CHECK(g.value == Approx(1e3 * g.tracking - 2.0 * g.criterion).epsilon(1e-14));
  CHECK(-2.0 * g.criterion == Approx(h.integral).epsilon(1e-9));
  CHECK((g.gradient - h.gradient).cwiseAbs().maxCoeff() <= 1e-8 * g.gradient.cwiseAbs().maxCoeff());
  // the arm's lengths enter w(q) itself: fourth-order central differences of the cost by L_2 and L_5, at a step
  // of 1e-4 (the run is strongly nonlinear in L_2: at 1e-3 the differences are 3e-5 off, converging as h^4)
  auto cost_at = [&](long i, double dL) {
    Example1 x = e;
    ArmParams<double> p = x.model.params();
    p.L(i) += dL;
    p.Lc(i) += dL / 2;  // the uniform arm's centres of mass stay at mid-link
    x.model = Modeld(p);
    sim::Cost c = cost;
    c.w = sim::criterion_blueprint<Manipulability<double>>(x.model, {});
    return x.adjoint({"Kp"}, c).value;
  };
  auto central = [](auto f, double step) {
    return (8 * (f(step) - f(-step)) - (f(2 * step) - f(-2 * step))) / (12 * step);
  };
  const sim::AdjointGradient gL = e.adjoint({"L", "Lc"}, cost);
  for (long i : {1L, 4L}) {
    const double fd = central([&](double step) { return cost_at(i, step); }, 1e-4);
    const double exact = gL.gradient(i) + gL.gradient(5 + i) / 2;
    std::cout << "criterion term: dG/dL_" << i + 1 << " " << exact << " vs central differences " << fd << "\n";
    CHECK(exact == Approx(fd).epsilon(1e-6));
  }
}

TEST_CASE("the criterion term: joint-limit distance takes its limits as constants, obstacle clearance is refused") {
  Example1 e;
  e.options.dt = 0.05;
  JointLimitDistance<double>::Params limits;
  limits.q_min = VectorXd::Constant(5, -2.5);
  limits.q_max = VectorXd::Constant(5, 2.5);
  sim::Cost cost;
  cost.criterion = 1.0;
  cost.w = sim::criterion_blueprint<JointLimitDistance<double>>(e.model, limits);
  sim::Cost by_hand;
  auto w = std::make_shared<JointLimitDistance<double>>(e.model, limits);
  by_hand.integrand = [w](double, const VectorXd& q, const VectorXd&, const VectorXd&, const Vector2d&,
                          sim::IntegrandPartials& d) {
    VectorXd grad(q.size());
    const double value = w->gradient(q, grad);
    d.q = grad;
    return value;
  };
  const std::vector<std::string> wrt{"Kv", "m", "q0", "qd0"};
  const sim::AdjointGradient g = e.adjoint(wrt, cost), h = e.adjoint(wrt, by_hand);
  CHECK(g.criterion == Approx(h.integral).epsilon(1e-9));
  CHECK((g.gradient - h.gradient).cwiseAbs().maxCoeff() <= 1e-8 * g.gradient.cwiseAbs().maxCoeff());
  ObstacleClearance<double>::Params clearance;
  clearance.obstacles.add(Circle<double>{Vector2d(0.5, 0.5), 0.1});
  CHECK_THROWS_WITH(sim::criterion_blueprint<ObstacleClearance<double>>(e.model, clearance),
                    Catch::Contains("obstacles"));
  sim::Cost orphan;
  orphan.criterion = 1.0;
  CHECK_THROWS_WITH(e.adjoint({"Kp"}, orphan), Catch::Contains("no criterion"));
}

TEST_CASE("the adjoint gradient refuses what it cannot differentiate, with the forward run kept") {
  Example1 e;
  e.options.dt = 0.05;
  sim::Cost none;
  CHECK_THROWS_WITH(e.adjoint({"Kp"}, none), Catch::Contains("cost: has no term"));
  sim::Cost cost;
  cost.tracking = 1;
  CHECK_THROWS_WITH(e.adjoint({"Kq"}, cost), Catch::Contains("unknown parameter 'Kq'"));
  cost.tracking = -1;
  CHECK_THROWS_WITH(e.adjoint({"Kp"}, cost), Catch::Contains("tracking"));
  CHECK_THROWS_WITH(sim::adjoint_gradient(e.model, e.cb(), sim::TaskBlueprint{}, e.q0, e.qd0, {"Kp"},
                                          [] { sim::Cost c; c.terminal = 1; return c; }(), e.options),
                    Catch::Contains("no task"));
  // an integrand that turns NaN at t = 1 s: a SimulationError with the whole forward run
  sim::Cost bad;
  bad.integrand = [](double t, const VectorXd&, const VectorXd&, const VectorXd&, const Vector2d&,
                     sim::IntegrandPartials&) { return t > 1.0 ? std::nan("") : 1.0; };
  try {
    e.adjoint({"Kp"}, bad);
    FAIL("no error");
  } catch (const sim::SimulationError& err) {
    CHECK_THAT(err.what(), Catch::Contains("not finite"));
    CHECK(err.partial_result().size() == 81);  // every sample of the forward run: 0, 0.05, ..., 4
  }
}
