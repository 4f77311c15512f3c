// Forward sensitivities of whole runs against central differences of whole runs, the exact Newton Jacobian against
// difference quotients, and the refusals. One controller and one task on Dual keep the compile time small.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/sensitivity.hpp>
#include <nrplanar/task/line.hpp>

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

using Control = PseudoinverseControl<double>;
using Line = LineTask<double>;

/// The paper's example 1 (as bench/sim_compare.py): a 5-R arm, control (16) with self-motion damping on a line.
struct Example1 {
  Modeld model = Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);  // the plant
  Modeld nominal = model;                                  // the controller's
  VectorXd q0 = (VectorXd(5) << 1.4, -0.5, -0.6, -0.5, -0.4).finished();
  VectorXd qd0 = VectorXd::Zero(5);
  Control::Params control;
  Line::Params line;
  sim::Options options;

  Example1() {
    control.Kp = 400;
    control.Kv = 40;
    control.null_damping = 2;
    Data<double> d(model);
    fast_kinematics(model, d, q0, qd0);
    line.x0 = d.x;
    line.x1 = Vector2d(0.75, 0.55);
    line.T = 2;
    line.t0 = 0.25;
    options.t_end = 10;
    options.dt = 0.05;
    options.rtol = 1e-11;
    options.atol = 1e-13;
  }

  sim::Result run(const sim::Differentiation& d = {}) const {
    return sim::simulate_differentiated(model, sim::controller_blueprint<Control>(nominal, control),
                                        sim::task_blueprint<Line>(line), q0, qd0, d, options);
  }
};

/// A copy of `e` with entry k of parameter `name` moved by h.
Example1 moved(const Example1& e, const std::string& name, long k, double h) {
  Example1 out = e;
  auto arm = [&](auto member) {
    ArmParams<double> p = e.model.params();
    member(p) += h;
    out.model = Modeld(p);
  };
  if (name == "Kp") out.control.Kp += h;
  else if (name == "Kv") out.control.Kv += h;
  else if (name == "null_damping") out.control.null_damping += h;
  else if (name == "x1") out.line.x1(k) += h;
  else if (name == "T") out.line.T += h;
  else if (name == "q0") out.q0(k) += h;
  else if (name == "qd0") out.qd0(k) += h;
  else if (name == "L") arm([&](ArmParams<double>& p) -> double& { return p.L(k); });
  else if (name == "Lc") arm([&](ArmParams<double>& p) -> double& { return p.Lc(k); });
  else if (name == "m") arm([&](ArmParams<double>& p) -> double& { return p.m(k); });
  else if (name == "I") arm([&](ArmParams<double>& p) -> double& { return p.I(k); });
  else if (name == "B") arm([&](ArmParams<double>& p) -> double& { return p.B(k, k); });
  else if (name == "m_load") arm([&](ArmParams<double>& p) -> double& { return p.m_load; });
  else if (name == "g0") arm([&](ArmParams<double>& p) -> double& { return p.g0; });
  else FAIL("no such parameter in the test: " << name);
  return out;
}

/// The fourth-order central difference of the whole trajectory [q, qd] (T x 2n) by entry k of `name`.
MatrixXd difference(const Example1& e, const std::string& name, long k, double h) {
  auto y = [&](double step) {
    const sim::Result r = moved(e, name, k, step).run();
    MatrixXd out(r.size(), 2 * e.model.n());
    out << r.q, r.qd;
    return out;
  };
  return (8 * (y(h) - y(-h)) - (y(2 * h) - y(-2 * h))) / (12 * h);
}

}  // namespace

TEST_CASE("forward sensitivities of example 1 equal central differences of whole runs") {
  Example1 e;
  // The controller's model 10 % off the plant's: with the exact model control (16) cancels the plant's dynamics
  // and the task motion does not depend on them.
  ArmParams<double> nominal = e.model.params();
  nominal.m *= 1.1;
  nominal.I *= 0.9;
  e.nominal = Modeld(nominal);
  e.options.rtol = 1e-12;  // the gains' sensitivities are small (1e-5): their differences need tight runs
  e.options.atol = 1e-14;
  const std::vector<std::string> names{"Kp", "Kv", "null_damping", "x1", "T", "L", "Lc", "m",
                                       "I", "B", "m_load", "g0", "q0", "qd0"};
  sim::Differentiation d;
  d.parameters = names;
  const sim::Result r = e.run(d);
  const long n = e.model.n(), T = r.size();
  REQUIRE(r.sensitivity.rows() == T);
  REQUIRE(r.sensitivity.cols() == 2 * n * (3 + 2 + 1 + 5 * n + 2 + 2 * n));  // gains, x1, T, arm, q0, qd0
  // The one entry of each parameter to difference (all of a scalar's): a link in the middle, the last, the first.
  const std::vector<long> entry{0, 0, 0, 1, 0, 2, 4, 1, 3, 0, 0, 0, 2, 4};
  long offset = 0;
  double worst = 0;
  for (std::size_t a = 0; a < names.size(); ++a) {
    const std::string& name = names[a];
    const long size = name == "x1" ? 2 : (name == "Kp" || name == "Kv" || name == "null_damping" || name == "T" ||
                                          name == "m_load" || name == "g0")
                                             ? 1
                                             : n;
    const long j = offset + entry[a];
    offset += size;
    MatrixXd S(T, 2 * n);
    for (long k = 0; k < T; ++k)
      for (long i = 0; i < 2 * n; ++i) S(k, i) = r.sensitivity(k, 2 * n * j + i);
    // Steps: large for the gains (small sensitivities, the runs' own errors dominate); for the rest the fourth-order
    // difference's truncation error (h^4) and the runs' global errors (about 1e-10 over 10 s, divided by h)
    // balance near h = 3e-4, and near 1e-4 for the lengths, on which the motion depends most strongly.
    const bool gain = name == "Kp" || name == "Kv" || name == "null_damping";
    const double h = (gain ? 1e-2 : name == "L" || name == "Lc" ? 1e-4 : 3e-4) * (name == "Kp" ? 400 : name == "Kv" ? 40 : name == "g0" ? 9.81 : 1);
    const MatrixXd D = difference(e, name, entry[a], h);
    // y is not smooth in T at t = t0 + T (the reference's third derivative jumps there): the differences are
    // O(h) wrong at that sample, the sensitivities are not; compare the others.
    if (name == "T")
      for (long k = 0; k < T; ++k)
        if (std::abs(r.t(k) - (e.line.t0 + e.line.T)) < 1e-9) S.row(k) = D.row(k);
    const double rel = (S - D).cwiseAbs().maxCoeff() / S.cwiseAbs().maxCoeff();
    INFO(name << "[" << entry[a] << "]: max |dy/dp| " << S.cwiseAbs().maxCoeff() << ", relative error " << rel);
    CHECK(S.cwiseAbs().maxCoeff() > 0);
    CHECK(rel < 1e-6);
    worst = std::max(worst, rel);
  }
  CHECK(offset == r.sensitivity.cols() / (2 * n));
  std::cout << "forward sensitivities of example 1 (10 s): worst relative difference to the runs' central "
               "differences "
            << worst << " over " << names.size() << " parameters; " << r.stats.steps << " steps, "
            << r.stats.sensitivity_rhs_evals << " sensitivity right-hand sides\n";
}

TEST_CASE("the sensitivities of a run start at d y0 / dp and leave the trajectory as it was") {
  Example1 e;
  e.options.t_end = 1;
  sim::Differentiation d;
  d.parameters = {"qd0", "Kp", "q0"};
  const sim::Result r = e.run(d), plain = e.run();
  const long n = e.model.n();
  const MatrixXd s0 = Eigen::Map<const MatrixXd>(r.sensitivity.row(0).eval().data(), 2 * n, 2 * n + 1);
  MatrixXd expected = MatrixXd::Zero(2 * n, 2 * n + 1);
  expected.block(n, 0, n, n).setIdentity();
  expected.block(0, n + 1, n, n).setIdentity();
  CHECK(s0 == expected);
  CHECK(plain.sensitivity.cols() == 0);
  // The sensitivities are in the error test, so the steps differ; the trajectories agree to the tolerances.
  CHECK((r.q - plain.q).cwiseAbs().maxCoeff() < 1e-9);
}

TEST_CASE("the sensitivities are as accurate as the run's tolerance asks, with Adams and with BDF") {
  // The augmented state [y, s_1 .. s_p] in one error test, each block on its own: at rtol 1e-8 every sensitivity
  // must be within 1e-6 of the tight run's (rtol 1e-12), relative to its own size, as the state is within 1e-7.
  // BDF's Newton iteration solves the blocks with one factorisation of I - gamma J: a route of its own to the same
  // sensitivities.
  Example1 e;
  ArmParams<double> nominal = e.model.params();
  nominal.m *= 1.1;
  e.nominal = Modeld(nominal);
  sim::Differentiation d;
  d.parameters = {"Kp", "Kv", "x1", "T", "m", "L", "g0", "q0"};
  e.options.rtol = 1e-12;
  e.options.atol = 1e-14;
  const sim::Result tight = e.run(d);
  const long n = e.model.n(), p = tight.sensitivity.cols() / (2 * n);
  for (const sim::Method method : {sim::Method::adams, sim::Method::bdf}) {
    Example1 loose = e;
    loose.options.method = method;
    loose.options.rtol = 1e-8;
    loose.options.atol = 1e-10;
    const sim::Result r = loose.run(d);
    REQUIRE(r.size() == tight.size());
    const double state = std::max((r.q - tight.q).cwiseAbs().maxCoeff(), (r.qd - tight.qd).cwiseAbs().maxCoeff()) /
                         std::max(tight.q.cwiseAbs().maxCoeff(), tight.qd.cwiseAbs().maxCoeff());
    double worst = 0;
    for (long j = 0; j < p; ++j) {
      const auto S = tight.sensitivity.middleCols(2 * n * j, 2 * n);
      const double rel =
          (r.sensitivity.middleCols(2 * n * j, 2 * n) - S).cwiseAbs().maxCoeff() / S.cwiseAbs().maxCoeff();
      INFO((method == sim::Method::bdf ? "BDF" : "Adams") << ": sensitivity " << j << " relative error " << rel
                                                          << ", the state's " << state);
      CHECK(rel < 1e-6);
      worst = std::max(worst, rel);
    }
    CHECK(state < 1e-7);
    std::cout << (method == sim::Method::bdf ? "BDF" : "Adams") << " at rtol 1e-8: the state within " << state
              << " of the tight run's, the " << p << " sensitivities within " << worst << "; " << r.stats.steps
              << " steps\n";
  }
}

TEST_CASE("the augmented state's rates are the plain right-hand side and the sensitivities' from one pass") {
  Example1 e;
  ArmParams<double> nominal = e.model.params();
  nominal.m *= 1.1;
  e.nominal = Modeld(nominal);
  const sim::ControllerBlueprint cb = sim::controller_blueprint<Control>(e.nominal, e.control);
  const sim::TaskBlueprint tb = sim::task_blueprint<Line>(e.line);
  const sim::ControllerFunction c = cb.make();
  const sim::TaskFunction task = tb.make();
  const sim::Plant plant;
  const auto ps = sim::resolve_parameters({"Kp", "x1", "m", "g0", "q0"}, e.model, cb, tb);
  sim::detail::DifferentiatedLoop loop(e.model, c, task, plant, e.options, cb, tb, ps, false);
  const int p = loop.sensitivity_count();
  REQUIRE(p == 14);  // two passes
  VectorXd Y(10 * (1 + p)), Ydot(10 * (1 + p)), ydot(10);
  Y.setLinSpaced(-0.3, 0.4);
  Y.head(5) = e.q0;
  MatrixXd Sdot(10, p);
  loop.augmented_rhs(0.9, Y.data(), Ydot.data());
  loop.rhs(0.9, Y.data(), ydot.data());  // the controller and the plant on double
  loop.sensitivity_rhs(0.9, Y.data(), Y.data() + 10, Sdot.data());
  CHECK((Ydot.head(10) - ydot).norm() <= 1e-13 * ydot.norm());
  CHECK(Ydot.tail(10 * p) == Eigen::Map<const VectorXd>(Sdot.data(), 10 * p));
}

TEST_CASE("a parameter a run does not have is refused, naming it and listing the run's parameters") {
  const Example1 e;
  sim::Differentiation d;
  d.parameters = {"Kp", "mass"};
  CHECK_THROWS_AS(e.run(d), ParameterError);
  CHECK_THROWS_WITH(e.run(d), Catch::Contains("unknown parameter 'mass'") && Catch::Contains("Kp, Kv") &&
                                  Catch::Contains("m_load") && Catch::Contains("q0"));
  d.parameters = {"Kp", "Kp"};
  CHECK_THROWS_WITH(e.run(d), Catch::Contains("'Kp' is given twice"));
  d.parameters = {"singular_tolerance"};  // a double setting, not a differentiable parameter
  CHECK_THROWS_WITH(e.run(d), Catch::Contains("unknown parameter 'singular_tolerance'"));
  d.parameters = {"B"};
  Example1 frictionless = e;
  frictionless.model = frictionless.nominal = Modeld::uniform(5, 0.4, 2.0, 0.0, 0.5);
  CHECK_THROWS_WITH(frictionless.run(d), Catch::Contains("B: the arm has no friction"));
  Example1 limited = e;
  sim::Plant plant;
  plant.limits.tau_max = VectorXd::Constant(5, 50);
  d.parameters = {"Kp"};
  CHECK_THROWS_WITH(sim::simulate_differentiated(e.model, sim::controller_blueprint<Control>(e.model, e.control),
                                                 sim::task_blueprint<Line>(e.line), e.q0, e.qd0, d, e.options, plant),
                    Catch::Contains("limits"));
}

TEST_CASE("the exact Jacobian of the closed-loop right-hand side equals its central differences") {
  Example1 e;
  const sim::ControllerBlueprint cb = sim::controller_blueprint<Control>(e.model, e.control);
  const sim::TaskBlueprint tb = sim::task_blueprint<Line>(e.line);
  const sim::ControllerFunction c = cb.make();
  const sim::TaskFunction task = tb.make();
  const sim::Plant plant;
  sim::detail::DifferentiatedLoop loop(e.model, c, task, plant, e.options, cb, tb, {}, true);
  REQUIRE(loop.has_jacobian());
  VectorXd y(10);
  y << e.q0, 0.3, -0.2, 0.5, 0.1, -0.4;
  for (double t : {0.1, 0.9, 1.7}) {
    MatrixXd J(10, 10), D(10, 10);
    loop.jacobian(t, y.data(), J.data());
    for (int k = 0; k < 10; ++k) {
      const double h = 1e-5;
      VectorXd a = y, b = y, fa(10), fb(10);
      a(k) += h;
      b(k) -= h;
      loop.rhs(t, a.data(), fa.data());
      loop.rhs(t, b.data(), fb.data());
      D.col(k) = (fa - fb) / (2 * h);
    }
    INFO("t = " << t << ", |J| = " << J.norm() << ", |J - D| = " << (J - D).norm());
    CHECK((J - D).norm() < 1e-7 * J.norm());
  }
}

TEST_CASE("the parameter derivatives of the closed-loop right-hand side equal its central differences") {
  Example1 e;
  ArmParams<double> nominal = e.model.params();
  nominal.m *= 1.1;
  e.nominal = Modeld(nominal);
  const std::vector<std::string> names{"Kp", "Kv", "null_damping", "x1", "T", "L", "Lc", "m",
                                       "I", "B", "m_load", "g0", "q0", "qd0"};
  VectorXd y(10);
  y << e.q0, 0.3, -0.2, 0.5, 0.1, -0.4;
  const double t = 0.9;
  auto loop_of = [](const Example1& x, const std::vector<std::string>& ps) {
    struct Loop {
      sim::ControllerBlueprint cb;
      sim::TaskBlueprint tb;
      sim::ControllerFunction c;
      sim::TaskFunction task;
      sim::Plant plant;
      sim::Options options;  // the loop keeps references to its plant and options
      std::unique_ptr<sim::detail::DifferentiatedLoop> loop;
    };
    auto l = std::make_unique<Loop>();
    l->cb = sim::controller_blueprint<Control>(x.nominal, x.control);
    l->tb = sim::task_blueprint<Line>(x.line);
    l->c = l->cb.make();
    l->task = l->tb.make();
    l->options = x.options;
    l->loop = std::make_unique<sim::detail::DifferentiatedLoop>(
        x.model, l->c, l->task, l->plant, l->options, l->cb, l->tb,
        sim::resolve_parameters(ps, x.model, l->cb, l->tb), false);
    return l;
  };
  const auto l = loop_of(e, names);
  const int p = l->loop->sensitivity_count();
  MatrixXd S = MatrixXd::Zero(10, p), Sdot(10, p);
  l->loop->sensitivity_rhs(t, y.data(), S.data(), Sdot.data());
  const std::vector<long> entry{0, 0, 0, 1, 0, 2, 4, 1, 3, 0, 0, 0, 2, 4};
  const auto ps = sim::resolve_parameters(names, e.model, l->cb, l->tb);
  for (std::size_t a = 0; a < names.size(); ++a) {
    if (names[a] == "q0" || names[a] == "qd0") continue;
    const double h = 1e-4 * (names[a] == "Kp" ? 400 : names[a] == "Kv" ? 40 : names[a] == "g0" ? 9.81 : 1);
    auto f = [&](double step) {
      const auto m = loop_of(moved(e, names[a], entry[a], step), {});
      VectorXd out(10);
      m->loop->rhs(t, y.data(), out.data());
      return out;
    };
    const VectorXd D = (8 * (f(h) - f(-h)) - (f(2 * h) - f(-2 * h))) / (12 * h);
    const VectorXd A = Sdot.col(ps[a].offset + entry[a]);
    INFO(names[a] << ": " << A.transpose() << " vs " << D.transpose());
    CHECK((A - D).norm() <= 1e-7 * D.norm());
  }
}

TEST_CASE("the exact Newton Jacobian gives the trajectory of CVODE's difference quotients") {
  Example1 e;
  e.options.method = sim::Method::bdf;
  e.options.rtol = 1e-9;
  e.options.atol = 1e-11;
  e.control.Kp = 1e6;  // stiff: the error dynamics' eigenvalues near -500 +- 866 i ... -1e3
  e.control.Kv = 2e3;
  sim::Differentiation exact;
  exact.exact_jacobian = true;
  const sim::Result a = e.run(exact), b = e.run();
  CHECK((a.q - b.q).cwiseAbs().maxCoeff() < 1e-6);
  CHECK(a.stats.jacobian_evals > 0);
  std::cout << "stiff example 1 (Kp = 1e6, BDF): exact Jacobian " << a.stats.steps << " steps ("
            << a.stats.error_test_failures << " error test failures, " << a.stats.nonlinear_conv_failures
            << " convergence failures), "
            << a.stats.rhs_evals << " right-hand sides, " << a.stats.jacobian_evals
            << " Jacobians; difference quotients " << b.stats.steps << " steps (" << b.stats.error_test_failures << ", " << b.stats.nonlinear_conv_failures << "), " << b.stats.rhs_evals
            << " right-hand sides, " << b.stats.jacobian_evals << " Jacobians\n";
}

