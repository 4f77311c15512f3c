// Time-optimal parameterisation (TOPP-RA): closed forms for one joint (double integrator, trapezoid, viscous
// friction), and on random arms the properties of the optimum checked through the Lagrangian model (dynmodel):
// every limit holds at the grid points and between them, some limit is active at every grid point (bang-bang), no
// grid point can go faster, slower scaled profiles stay feasible; fixed N = dynamic N; the infeasible cases.
#include <catch2/catch.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/timing/time_optimal.hpp>

#include <random>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Discretization;
using nrplanar::JointPath;
using nrplanar::Modeld;
using nrplanar::PathLimits;
using nrplanar::TimeOptimalOptions;

namespace {
VecX v1(double x) { return VecX::Constant(1, x); }

// One link in a horizontal plane (g0 = 0): inertia about the joint J = I + m Lc^2.
Modeld one_link(double friction = 0.0) {
  return Modeld(v1(1.0), v1(0.5), v1(2.0), v1(0.1), MatX::Constant(1, 1, friction), 0.0, 0.0);
}
constexpr double J1 = 0.1 + 2.0 * 0.25;

// q(s) = L s on s in [0, 1].
JointPath<double> straight(double L) {
  return JointPath<double>((VecX(2) << 0.0, 1.0).finished(), (MatX(2, 1) << 0.0, L).finished());
}

PathLimits<double> limits(int n, double qd, double qdd, double tau) {
  PathLimits<double> l;
  if (qd > 0) l.qd_max = VecX::Constant(n, qd);
  if (qdd > 0) l.qdd_max = VecX::Constant(n, qdd);
  if (tau > 0) l.tau_max = VecX::Constant(n, tau);
  return l;
}

TimeOptimalOptions options(int grid, Discretization d) {
  TimeOptimalOptions o;
  o.grid = grid;
  o.discretization = d;
  return o;
}

// The largest ratio |value| / limit of all limits at the state (s, s_dot^2 = x, s_ddot = u), torque by dynmodel.
double worst_ratio(const Modeld& model, const JointPath<double>& path, const PathLimits<double>& lim, double s,
                   double x, double u) {
  const int n = model.n();
  VecX q(n), dq(n), ddq(n);
  path.eval(s, q, dq, ddq);
  const VecX qd = dq * std::sqrt(std::max(x, 0.0)), qdd = dq * u + ddq * x;
  double worst = 0;
  for (int j = 0; j < n; ++j) {
    if (lim.qd_max.size()) worst = std::max(worst, std::abs(qd(j)) / lim.qd_max(j));
    if (lim.qdd_max.size()) worst = std::max(worst, std::abs(qdd(j)) / lim.qdd_max(j));
  }
  if (lim.tau_max.size()) {
    Data<double> data(model);
    nrplanar::dynmodel(model, data, q, qd);
    const VecX tau = data.H * qdd + data.h + model.B() * qd + data.g;
    for (int j = 0; j < n; ++j) worst = std::max(worst, std::abs(tau(j)) / lim.tau_max(j));
  }
  return worst;
}

// The worst ratio of stage i of a profile (x, u at the grid points s), as the discretisation enforces it.
double stage_ratio(const Modeld& model, const JointPath<double>& path, const PathLimits<double>& lim,
                   Discretization d, const VecX& s, const VecX& x, const VecX& u, long i) {
  double r = worst_ratio(model, path, lim, s(i), x(i), u(i));
  if (d == Discretization::interpolation && i + 1 < s.size())
    r = std::max(r, worst_ratio(model, path, lim, s(i + 1), x(i + 1), u(i)));
  return r;
}

// Smooth random joint path of k waypoints for n joints on s in [0, 1].
JointPath<double> random_path(int n, long k, std::mt19937& rng) {
  std::uniform_real_distribution<double> d(-1.0, 1.0);
  MatX Q(k, n);
  for (int j = 0; j < n; ++j) {
    Q(0, j) = d(rng);
    for (long i = 1; i < k; ++i) Q(i, j) = Q(i - 1, j) + 0.6 * d(rng);
  }
  return JointPath<double>(VecX::LinSpaced(k, 0.0, 1.0), Q);
}
}  // namespace

TEST_CASE("one joint, torque limit, no gravity: the double integrator's time 2 sqrt(L/a) and its profile") {
  const double Lq = 1.7, tau = 3.0, a = tau / J1;  // a: the largest joint acceleration
  for (auto d : {Discretization::collocation, Discretization::interpolation}) {
    for (int grid : {2, 10, 1000}) {
      nrplanar::TimeOptimal<double> solver(one_link(), limits(1, 0, 0, tau), options(grid, d));
      const auto& r = solver.solve(straight(Lq));
      INFO("grid " << grid);
      CHECK(r.duration == Approx(2 * std::sqrt(Lq / a)).epsilon(1e-13));
      for (long i = 0; i <= grid; ++i) {  // s_dot = sqrt(2 a_s s) up to the middle, a_s = a / Lq in s
        const double s = r.s(i), as = a / Lq, expected = std::sqrt(2 * as * std::min(s, 1 - s));
        CHECK(r.sd(i) == Approx(expected).margin(1e-12));
        INFO("i = " << i << ", |tau| - tau_max = " << std::abs(r.tau(i, 0)) - tau);
        // s_ddot is a difference quotient of s_dot^2: rounding amplified by 1/(2 delta) at the switch
        CHECK(std::abs(r.tau(i, 0)) == Approx(tau).epsilon(1e-10));
        CHECK(r.qd(i, 0) == Approx(Lq * r.sd(i)).margin(1e-12));
      }
      CHECK(std::isinf(r.mvc(grid / 2)));  // nothing bounds the velocity of a double integrator
      CHECK(r.controllable_hi(grid / 2) == Approx(r.sd(grid / 2)).epsilon(1e-12));
      CHECK(r.t(grid) == r.duration);
    }
  }
}

TEST_CASE("one joint, velocity and acceleration limits: the trapezoid's time L/v + v/a") {
  const double Lq = 2.0, v = 1.0, acc = 2.5;  // ramp v^2/(2 acc) = 0.2 rad = a tenth of the path
  for (auto d : {Discretization::collocation, Discretization::interpolation}) {
    for (int grid : {10, 100, 1000}) {
      const auto& r = nrplanar::time_optimal(one_link(), straight(Lq), limits(1, v, acc, 0), options(grid, d));
      INFO("grid " << grid);
      CHECK(r.duration == Approx(Lq / v + v / acc).epsilon(1e-12));
      CHECK(r.mvc.maxCoeff() == Approx(v / Lq).epsilon(1e-14));
      CHECK(r.qd.maxCoeff() == Approx(v).epsilon(1e-12));
      CHECK(r.qdd.cwiseAbs().maxCoeff() == Approx(acc).epsilon(1e-12));
    }
  }
}

TEST_CASE("one joint with viscous friction: the exponential bang-bang motion, converging with the grid") {
  // J qdd = +-tau - B qd: accelerate to v1, then brake; t1 = -th ln(1 - B v1/tau), t2 = th ln(1 + B v1/tau) with
  // th = J/B, distances tau/B t1 - th v1 and th (v1 + tau/B)(1 - exp(-t2/th)) - tau/B t2; v1 by bisection.
  const double B = 0.8, tau = 3.0, Lq = 2.0, th = J1 / B;
  const auto times = [&](double v1, double& d) {
    const double t1 = -th * std::log(1 - B * v1 / tau), t2 = th * std::log(1 + B * v1 / tau);
    d = tau / B * t1 - th * v1 + th * (v1 + tau / B) * (1 - std::exp(-t2 / th)) - tau / B * t2;
    return t1 + t2;
  };
  double lo = 0, hi = tau / B * (1 - 1e-15), d = 0;
  for (int it = 0; it < 200; ++it) {
    const double mid = (lo + hi) / 2;
    times(mid, d);
    (d < Lq ? lo : hi) = mid;
  }
  const double T = times((lo + hi) / 2, d);
  double previous = 1;
  for (int grid : {250, 1000, 4000}) {
    const auto r = nrplanar::time_optimal(one_link(B), straight(Lq), limits(1, 0, 0, tau),
                                          options(grid, Discretization::interpolation));
    const double err = std::abs(r.duration - T) / T;
    INFO("grid " << grid << ": T = " << r.duration << " against " << T << ", friction iterations "
                 << r.friction_iterations);
    CHECK(err < 2.0 / grid);         // first order in the grid step
    CHECK(err < previous / 3);       // and converging (not a tolerance that hides a wrong limit)
    CHECK(r.friction_iterations >= 2);
    CHECK(r.tau.cwiseAbs().maxCoeff() <= tau * (1 + 1e-12));  // tau from the coefficients ...
    for (long i = 0; i < grid; i += grid / 50)  // ... and through the model: feasible, inner approximation
      CHECK(worst_ratio(one_link(B), straight(Lq), limits(1, 0, 0, tau), r.s(i), r.sd(i) * r.sd(i), r.sdd(i)) <=
            1 + 1e-12);
    previous = err;
  }
}

TEST_CASE("random arms: feasible, bang-bang, maximal at every grid point, and every slower scaling feasible") {
  std::mt19937 rng(7);
  for (int n : {2, 3, 5}) {
    for (bool friction : {false, true}) {
      for (auto d : {Discretization::collocation, Discretization::interpolation}) {
        Modeld model = random_model(n, rng);
        if (!friction) model = Modeld(model.L(), model.Lc(), model.m(), model.I(), MatX::Zero(n, n), model.m_load(),
                                      model.g0());
        const auto path = random_path(n, 6, rng);
        // torque limits 3x the largest gravity torque along the path, so that the arm can always be held
        Data<double> data(model);
        double gmax = 0;
        for (double s = 0; s <= 1; s += 0.01) gmax = std::max(gmax, nrplanar::gravity(model, data, path(s)).cwiseAbs().maxCoeff());
        const auto lim = limits(n, 2.0, 8.0, 3 * gmax + 1);
        const int grid = 300;
        const auto r = nrplanar::time_optimal(model, path, lim, options(grid, d));
        INFO("n = " << n << (friction ? ", friction" : "") << ", T = " << r.duration);
        const VecX x = r.sd.cwiseProduct(r.sd);
        // Bang-bang: on every interval some limit is active, except where the profile joins the upper end of the
        // next controllable set from inside (a switch to braking; then the next interval has an active limit).
        double worst_feasible = 0, least_active = 2;
        long least_at = -1, switches = 0;
        const VecX ku = r.controllable_hi.cwiseProduct(r.controllable_hi);
        for (long i = 0; i < grid; ++i) {  // the stages' constraints: the last point belongs to the last stage
          const double ratio = stage_ratio(model, path, lim, d, r.s, x, r.sdd, i);
          worst_feasible = std::max(worst_feasible, ratio);
          const bool joins = x(i + 1) >= ku(i + 1) * (1 - 1e-12) && x(i) < ku(i) * (1 - 1e-9);
          if (joins && ratio < 1 - 1e-7) {
            ++switches;
            CHECK(stage_ratio(model, path, lim, d, r.s, x, r.sdd, i + 1) >= 1 - 1e-7);
          } else if (ratio < least_active) {
            least_active = ratio, least_at = i;
          }
        }
        CHECK(worst_feasible <= 1 + 1e-10);
        INFO("least active at grid point " << least_at << "; " << switches << " switches");
        CHECK(least_active >= 1 - 1e-7);
        CHECK(switches <= 10);
        for (long i = 1; i < grid; ++i) {  // going faster at any one grid point breaks a limit
          VecX xb = x, ub = r.sdd;
          xb(i) = x(i) * (1 + 1e-6) + 1e-9 * x.maxCoeff();
          const double delta = r.s(1) - r.s(0);
          ub(i - 1) = (xb(i) - xb(i - 1)) / (2 * delta);
          ub(i) = (xb(i + 1) - xb(i)) / (2 * delta);
          const double broken = std::max(stage_ratio(model, path, lim, d, r.s, xb, ub, i - 1),
                                         stage_ratio(model, path, lim, d, r.s, xb, ub, i));
          if (!(broken > 1 + 1e-9)) FAIL_CHECK("grid point " << i << " could go faster: " << broken);
        }
        if (!friction) {
          for (double lambda : {0.99, 0.7, 0.2}) {  // s_dot -> lambda s_dot: tau -> g + lambda^2 (tau - g)
            const VecX xs = lambda * lambda * x, us = lambda * lambda * r.sdd;
            double worst = 0, T = 0;
            for (long i = 0; i < grid; ++i) worst = std::max(worst, stage_ratio(model, path, lim, d, r.s, xs, us, i));
            for (long i = 0; i < grid; ++i) T += 2 * (r.s(i + 1) - r.s(i)) / (std::sqrt(xs(i)) + std::sqrt(xs(i + 1)));
            CHECK(worst <= 1 + 1e-10);
            CHECK(T == Approx(r.duration / lambda).epsilon(1e-12));
          }
        }
      }
    }
  }
}

TEST_CASE("fixed N equals dynamic N, float runs, and the solver is reusable for other paths") {
  std::mt19937 rng(8);
  const Modeld model = random_model(3, rng);
  const auto path = random_path(3, 5, rng);
  const auto lim = limits(3, 2.0, 6.0, 200.0);
  const auto opt = options(200, Discretization::interpolation);
  const auto dyn = nrplanar::time_optimal(model, path, lim, opt);
  const auto fmodel = fixed<3>(model);
  MatX W(5, 3);
  for (long i = 0; i < 5; ++i) W.row(i) = path(path.knots()(i)).transpose();
  const JointPath<double, 3> fixed_path(path.knots(), W);
  nrplanar::TimeOptimal<double, 3> fsolver(fmodel, lim, opt);
  const auto& fix = fsolver.solve(fixed_path);
  CHECK(fix.duration == Approx(dyn.duration).epsilon(1e-13));
  CHECK((fix.sd - dyn.sd).cwiseAbs().maxCoeff() < 1e-12);
  CHECK((fix.tau - dyn.tau).cwiseAbs().maxCoeff() < 1e-9);
  const auto other = random_path(3, 5, rng);
  const double T_other = nrplanar::time_optimal(model, other, lim, opt).duration;
  nrplanar::TimeOptimal<double> solver(model, lim, opt);
  CHECK(solver.solve(path).duration == dyn.duration);
  CHECK(solver.solve(other).duration == T_other);
  const auto fl = nrplanar::time_optimal(model.cast<float>(), JointPath<float>(path.knots().cast<float>(), W.cast<float>()),
                                         PathLimits<float>{lim.qd_max.cast<float>(), lim.qdd_max.cast<float>(),
                                                           lim.tau_max.cast<float>()},
                                         opt);
  CHECK(fl.duration == Approx(dyn.duration).epsilon(1e-4));
}

TEST_CASE("infeasible requests name the limit, the joint and where along the path") {
  // One link swinging from hanging down (q = -pi/2) through horizontal to straight up: at q = 0 gravity needs
  // g0 (m Lc) = 9.81 N m; with tau_max = 8 N m and |qdd| <= 1 rad/s^2 no motion passes there.
  const Modeld arm(v1(1.0), v1(0.5), v1(2.0), v1(0.1), MatX::Zero(1, 1), 0.0, 9.81);
  const JointPath<double> swing((VecX(2) << 0.0, 1.0).finished(), (MatX(2, 1) << -M_PI / 2, M_PI / 2).finished());
  const int grid = 100;
  try {
    nrplanar::time_optimal(arm, swing, limits(1, 0, 1.0, 8.0), options(grid, Discretization::collocation));
    FAIL("no error");
  } catch (const nrplanar::InfeasiblePathError& e) {
    INFO(e.what());
    CHECK(e.field() == "tau_max");
    CHECK(e.index() == 0);
    // |g(q(s))| = 9.81 cos(pi (s - 1/2)) exceeds 8 + J qdd_max = 8.6 for |s - 1/2| < 0.1595: the backward pass
    // meets the last grid point of that range
    CHECK(e.s() == Approx(0.65).margin(1e-15));
    CHECK(e.s() == Approx(e.grid_index() / double(grid)).margin(1e-15));
    CHECK_THAT(e.what(), Catch::Contains("joint 0 cannot hold the arm against gravity") &&
                             Catch::Contains("grid index " + std::to_string(e.grid_index()) + " of 100"));
  }
  // at rest at the end, straight out: |g| = 9.81 > 9 everywhere near s = 1
  const JointPath<double> out((VecX(2) << 0.0, 1.0).finished(), (MatX(2, 1) << -M_PI / 2, 0.0).finished());
  CHECK_THROWS_WITH(nrplanar::time_optimal(arm, out, limits(1, 0, 0, 9.0), options(50, Discretization::interpolation)),
                    Catch::Contains("joint 0 cannot hold the arm against gravity") && Catch::Contains("s = 1 (grid index 50"));
  // the end velocity is above the velocity limit
  auto o = options(50, Discretization::interpolation);
  o.sd_end = 2.0;
  try {
    nrplanar::time_optimal(one_link(), straight(1.0), limits(1, 1.0, 5.0, 0), o);
    FAIL("no error");
  } catch (const nrplanar::InfeasiblePathError& e) {
    CHECK(e.grid_index() == 50);
    CHECK_THAT(e.what(), Catch::Contains("cannot end with s_dot = 2"));
  }
  // starting faster than the acceleration limit can brake before the end
  o.sd_end = 0;
  o.sd_start = 5.0;
  try {
    nrplanar::time_optimal(one_link(), straight(1.0), limits(1, 0, 5.0, 0), o);
    FAIL("no error");
  } catch (const nrplanar::InfeasiblePathError& e) {
    CHECK(e.grid_index() == 0);
    CHECK_THAT(e.what(), Catch::Contains("cannot start with s_dot = 5") && Catch::Contains("[0, 3.16"));
  }
  // bad limits and options
  PathLimits<double> negative;
  negative.tau_max = v1(-1.0);
  CHECK_THROWS_WITH(nrplanar::TimeOptimal<double>(one_link(), negative), Catch::Contains("tau_max[0]: must be > 0, got -1"));
  CHECK_THROWS_WITH(nrplanar::TimeOptimal<double>(one_link(), limits(2, 0, 0, 1.0)), Catch::Contains("expected 1 entries"));
  CHECK_THROWS_WITH(nrplanar::TimeOptimal<double>(one_link(), PathLimits<double>{}),
                    Catch::Contains("give at least one of qd_max, qdd_max, tau_max"));
  CHECK_THROWS_WITH(nrplanar::TimeOptimal<double>(one_link(), limits(1, 1, 0, 0), options(1, Discretization::collocation)),
                    Catch::Contains("grid: must be >= 2"));
}
