// The simulator's contact (sim::Plant::contact): each quantity of the Result against an independent route. The
// statics of an arm at rest on a wall, J_p^T F = g(q) - tau, with J_p and g by AutoDiff of the reference; the
// energy of a 10 s press-slide-stick run written out link by link against the Result's contact work and
// dissipation; the onset time of a link turned by a constant torque in closed form, and the onsets of the 10 s run
// against bisection on the same trajectory's dense output; the single link's stick/slip threshold, the friction
// angle of a compliant wedge; bad contact parameters refused by name.
#include <catch2/catch.hpp>

#include <cmath>
#include <cstdio>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::Vector2d;
using Eigen::VectorXd;
using sim::Event;

namespace {

const double pi = 3.14159265358979323846;

/// A wall from a to b.
World<double> wall(const Vector2d& a, const Vector2d& b) {
  World<double> w;
  Segment<double> s;
  s.a = a;
  s.b = b;
  w.add(s);
  return w;
}

/// g(q) = dV/dq by AutoDiff of the reference potential energy.
VectorXd gravity_ref(const Modeld& model, const VectorXd& q) {
  VectorXd g(q.size());
  for (int j = 0; j < q.size(); ++j)
    g(j) = harness::potential_energy<harness::AD1>(model, harness::along(q, VectorXd::Unit(q.size(),
        j))).derivatives()(0);
  return g;
}

/// J_p^T F for the material point p of link k, J_p by AutoDiff of the reference kinematics.
VectorXd jacobian_transpose_times(const Modeld& model, const VectorXd& q, int k, const Vector2d& p, const Vector2d& F) {
  VectorXd out(model.n());
  for (int j = 0; j < model.n(); ++j) out(j) = F.dot(harness::material_rate(model, q, VectorXd::Unit(model.n(), j), k,
      p));
  return out;
}

double blend(double t, double T) {  // 0 -> 1 over [0, T], quintic
  const double s = std::clamp(t / T, 0.0, 1.0);
  return s * s * s * (10 - 15 * s + 6 * s * s);
}

sim::Options tight(double t_end, double dt) {
  sim::Options o;
  o.method = sim::Method::bdf;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  o.t_end = t_end;
  o.dt = dt;
  o.max_steps = 1000000;
  return o;
}

int count(const sim::Result& r, Event::Kind k) {
  int c = 0;
  for (const Event& e : r.events) c += e.kind == k;
  return c;
}

}  // namespace

TEST_CASE("an arm at rest pressing a wall: the Result's contact force satisfies J_p^T F = g(q) - tau") {
  const Modeld model = Modeld::uniform(3, 0.4, 1.0, 0.2);
  sim::Plant plant;
  plant.world = wall(Vector2d(0.9, -1), Vector2d(0.9, 1));
  plant.contact = ContactParams<double>{};
  VectorXd q_ref(3), q0(3);
  q_ref << 0.1, 0.2, 0.2;  // its tip lies beyond the wall: the PD presses it there
  q0 << 0.6, 0.5, 0.4;
  Data<double> cd(model);
  const double Kp = 60, Kd = 8;
  const sim::ControllerFunction pd = [&](double, const VectorXd& q, const VectorXd& qd, const sim::Reference&,
                                         VectorXd& tau) { tau = gravity(model, cd, q) + Kp * (q_ref - q) - Kd * qd; };
  const sim::Result r = sim::simulate(model, pd, {}, q0, VectorXd::Zero(3), tight(6.0, 0.5), plant);
  const long e = r.size() - 1;
  const VectorXd q = r.q.row(e).transpose(), tau = r.tau.row(e).transpose();
  const Vector2d F = r.contact_force.row(e).transpose(), p(r.contact_point(e, 0), r.contact_point(e, 1));
  REQUIRE(r.contact_state(e, 0) == 1);  // sticking
  const VectorXd lhs = jacobian_transpose_times(model, q, 2, p, F), rhs = gravity_ref(model, q) - tau;
  const double err = (lhs - rhs).norm() / rhs.norm();
  std::printf("3-R at rest on a wall: F = (%.4f, %.4f) N, |qd| = %.1e rad/s, statics residual %.2e\n", F.x(), F.y(),
              r.qd.row(e).norm(), err);
  CHECK(F.x() < -1);  // the wall pushes back
  CHECK(err < 1e-6);
  CHECK(count(r, Event::Kind::contact_onset) >= 1);
  CHECK(r.clearance.size() == r.size());
}

TEST_CASE("energy balance with contact and friction work over 10 s; onset times against bisection") {
  // a 3-R arm without joint friction under gravity and a conservative joint spring towards a posture whose tip lies
  // in the floor and to the side: it falls, presses, slides, sticks, and rings down through the contact's losses.
  // E = T + V_g + Kp/2 |q_ref - q|^2 (written out link by link) changes by the contact's work alone:
  // E(t) - E(0) = W_n + W_t, and W_n + W_t = -(V_c(t) - V_c(0)) - E_d (the contact's passivity).
  const Modeld model = Modeld::uniform(3, 0.4, 1.0);
  ContactParams<double> p;
  VectorXd q0(3), q_ref(3);
  q0 << -0.9, 0.7, 0.6;
  q_ref << -0.7, 0.5, 0.4;
  Data<double> d(model);
  fast_kinematics(model, d, q0, VectorXd::Zero(3));
  const double y_w = d.x.y() - p.radius - 0.02;  // 2 cm below the ball
  sim::Plant plant;
  plant.world = wall(Vector2d(-3, y_w), Vector2d(3, y_w));
  plant.contact = p;
  const double Kp = 40;
  const sim::ControllerFunction spring = [&](double, const VectorXd& q, const VectorXd&, const sim::Reference&,
                                             VectorXd& tau) { tau = Kp * (q_ref - q); };
  const auto E = [&](const sim::Result& r, long k) {
    const VectorXd q = r.q.row(k).transpose(), qd = r.qd.row(k).transpose();
    return harness::kinetic_energy<double>(model, q, qd) + harness::potential_energy<double>(model, q) +
           0.5 * Kp * (q_ref - q).squaredNorm();
  };
  const sim::Options o = tight(10.0, 0.01);
  const sim::Result r = sim::simulate(model, spring, {}, q0, VectorXd::Zero(3), o, plant);
  double worst = 0, passive = 0, scale = 0;
  int stick = 0, slip = 0;
  for (long k = 0; k < r.size(); ++k) {
    const double Wn = r.contact_energy(k, 0), Wt = r.contact_energy(k, 1), Ed = r.contact_energy(k, 2);
    scale = std::max({scale, std::abs(E(r, k)), std::abs(Wn), std::abs(Wt), Ed});
    worst = std::max(worst, std::abs(E(r, k) - E(r, 0) - Wn - Wt));
    passive = std::max(passive, std::abs(Wn + Wt + r.contact_energy(k, 3) - r.contact_energy(0, 3) + Ed));
    stick += r.contact_state(k, 0) == 1;
    slip += r.contact_state(k, 0) == 2;
  }
  const long e = r.size() - 1;
  std::printf("10 s contact run: |E(t) - E(0) - W_n - W_t| <= %.2e J = %.2e of %.3f J; passivity residual %.1e J; "
              "W_n = %.4f J, W_t = %.4f J, dissipated %.4f J; %d onsets, %d releases, %d slips, %d sticks; %ld steps\n",
              worst, worst / scale, scale, passive, r.contact_energy(e, 0), r.contact_energy(e, 1),
              r.contact_energy(e, 2), count(r, Event::Kind::contact_onset), count(r, Event::Kind::contact_release),
              count(r, Event::Kind::slip), count(r, Event::Kind::stick), r.stats.steps);
  CHECK(worst / scale < 1e-8);
  CHECK(passive / scale < 1e-8);
  CHECK(r.contact_energy(e, 2) > 0.1);
  CHECK(stick > 10);
  CHECK(slip > 10);
  CHECK(count(r, Event::Kind::slip) >= 1);
  CHECK(count(r, Event::Kind::stick) >= 1);
  // the contact force is the sum of the pair forces (one pair here) and never pulls: F . n >= 0 with n = e_y
  for (long k = 0; k < r.size(); ++k) {
    CHECK(r.contact_force(k, 0) == r.contact_pair_force(k, 0));
    CHECK(r.contact_force(k, 1) >= 0);
  }

  // each onset against bisection of the tip ball's depth, r - (y_tip - y_w), on the dense output of the same
  // trajectory: the run again with output samples inside the bracket (CVODE's steps do not depend on them); the
  // run ends shortly after the event, so that each bisection step costs a short run
  int checked = 0;
  double worst_onset = 0;
  for (const Event& ev : r.events) {
    if (ev.kind != Event::Kind::contact_onset || ev.time <= 0 || checked == 2) continue;
    double lo = ev.time - 1e-4, hi = ev.time + 1e-4;
    const auto depth = [&](double t) {
      sim::Options b = o;
      b.t_end = ev.time + 2e-4;
      b.output_times = {t};
      const sim::Result s = sim::simulate(model, spring, {}, q0, VectorXd::Zero(3), b, plant);
      fast_kinematics(model, d, VectorXd(s.q.row(0).transpose()), VectorXd::Zero(3));
      return p.radius - (d.x.y() - y_w);
    };
    REQUIRE(depth(lo) < 0);
    REQUIRE(depth(hi) > 0);
    while (hi - lo > 1e-13) ((depth(0.5 * (lo + hi)) < 0) ? lo : hi) = 0.5 * (lo + hi);
    worst_onset = std::max(worst_onset, std::abs(ev.time - 0.5 * (lo + hi)));
    ++checked;
  }
  std::printf("onsets within %.1e s of bisection on the dense output (%d checked)\n", worst_onset, checked);
  CHECK(checked >= 1);
  CHECK(worst_onset < 1e-9);
}

TEST_CASE("a link turned by a constant torque touches a wall at t = sqrt(2 I (q_c - q0) / tau)") {
  const double L = 1.0, m = 1.0, tau0 = 0.5, r_ball = 0.01, y_w = 0.5;
  const Modeld model = Modeld::uniform(1, L, m, 0.0, 0.0, 0.0);  // a horizontal plane: no gravity
  sim::Plant plant;
  plant.world = wall(Vector2d(-2, y_w), Vector2d(2, y_w));
  plant.contact = ContactParams<double>{};
  plant.contact->radius = r_ball;
  const sim::ControllerFunction push = [&](double, const VectorXd&, const VectorXd&, const sim::Reference&,
                                           VectorXd& tau) { tau.setConstant(tau0); };
  const double q_c = std::asin((y_w - r_ball) / L), I = m * L * L / 3;  // the ball touches; a rod about its end
  const sim::Result r = sim::simulate(model, push, {}, VectorXd::Zero(1), VectorXd::Zero(1), tight(2.0, 0.01), plant);
  REQUIRE(count(r, Event::Kind::contact_onset) >= 1);  // and bounces
  REQUIRE(r.events.front().kind == Event::Kind::contact_onset);
  const double t_onset = r.events.front().time, t_exact = std::sqrt(2 * I * q_c / tau0);
  std::printf("onset at %.15f s, closed form %.15f s: %.1e s apart\n", t_onset, t_exact, t_onset - t_exact);
  CHECK(std::abs(t_onset - t_exact) < 1e-9);
  CHECK(r.events.front().value == Approx(L * std::sqrt(2 * tau0 * q_c / I) * std::cos(q_c)).epsilon(1e-8));
  CHECK(r.events.front().index == 0);
  CHECK(r.events.front().other == 0);
}

TEST_CASE("a single link pressed into a slanted wall sticks below the compliant wedge's friction angle, slides above") {
  // The rod's tip moves along e_t = (-sin q, cos q); the wall's normal n makes the angle theta with -e_t at q = 0.
  // In stick, z and delta grow from zero together at the rates v_t = (L t.e_t - (r - delta)) qd and
  // d delta/dt = -L n.e_t qd, so quasi-statically f / F_n = (k_t / k) (L sin theta - r) / (L cos theta) (p = 1,
  // delta << r): the wedge sticks while this is below mu, whatever the load. theta is set 1 % either side. (At the
  // very start it slips: F_n grows with the penetration, c_t v_t with the speed.) Above the threshold it slips
  // while the load grows, at f = mu F_n: one joint cannot slide on, since F_n and so delta are set by the torque.
  const double L = 1.0, Fn_target = 1.0;
  const Modeld model = Modeld::uniform(1, L, 1.0, 0.0, 0.0, 0.0);
  ContactParams<double> p;
  p.tangential_damping = 5;  // c_t v_t small against k_t z on the slow ramp
  const auto ratio = [&](double th) {
    return p.tangential_stiffness / p.stiffness * (L * std::sin(th) - p.radius) / (L * std::cos(th));
  };
  double lo = 0, hi = 1.4;  // the analytic threshold: ratio(theta*) = mu
  for (int i = 0; i < 200; ++i) (ratio(0.5 * (lo + hi)) < p.friction ? lo : hi) = 0.5 * (lo + hi);
  const double theta_star = 0.5 * (lo + hi);
  for (double side : {0.99, 1.01}) {
    double th = 0;
    lo = 0, hi = 1.4;
    for (int i = 0; i < 200; ++i) (ratio(0.5 * (lo + hi)) < side * p.friction ? lo : hi) = 0.5 * (lo + hi);
    th = 0.5 * (lo + hi);
    const Vector2d c0(L, 0), n(std::sin(th), -std::cos(th)), t(std::cos(th), std::sin(th)), w0 = c0 - p.radius * n;
    sim::Plant plant;
    plant.world = wall(w0 - 0.5 * t, w0 + 0.5 * t);
    plant.contact = p;
    // a torque ramp to the one that holds F_n = Fn_target in stick: tau = L e_t . F
    const double tau_max = L * Fn_target * (std::cos(th) + side * p.friction * std::sin(th));
    const double T = 5.0;
    const sim::ControllerFunction ramp = [&](double time, const VectorXd&, const VectorXd&, const sim::Reference&,
                                             VectorXd& tau) { tau.setConstant(tau_max * blend(time, T)); };
    const sim::Result r =
        sim::simulate(model, ramp, {}, VectorXd::Zero(1), VectorXd::Zero(1), tight(T + 1.0, 0.01), plant);
    const long e = r.size() - 1;
    int loading = 0, slipping = 0;  // samples on the ramp after its first second
    for (long k = 0; k < r.size(); ++k)
      if (r.t(k) > 1 && r.t(k) < T) {
        ++loading;
        slipping += r.contact_state(k, 0) == 2;
      }
    const Vector2d F = r.contact_force.row(e).transpose();
    const double held = -F.dot(t) / F.dot(n) / p.friction;  // f / (mu F_n) at the end, at rest
    std::printf("theta = %.6f rad (threshold %.6f): %d of %d loading samples slip, f / (mu F_n) = %.9f at the end, "
                "qd = %.2e rad/s\n",
                th, theta_star, slipping, loading, held, r.qd(e, 0));
    CHECK(std::abs(r.qd(e, 0)) < 1e-6);
    if (side < 1) {
      CHECK(slipping == 0);
      CHECK(held == Approx(side).epsilon(1e-3));  // the quasi-static ratio of the stick
      CHECK(count(r, Event::Kind::stick) == 1);
    } else {
      CHECK(slipping == loading);
      CHECK(held == Approx(1.0).epsilon(1e-6));  // friction saturated
    }
  }
}

TEST_CASE("bad contact parameters are refused by name") {
  const Modeld model = Modeld::uniform(2);
  sim::Plant plant;
  plant.world = wall(Vector2d(-1, -1), Vector2d(1, -1));
  const sim::ControllerFunction zero = [](double, const VectorXd&, const VectorXd&, const sim::Reference&,
                                          VectorXd& tau) { tau.setZero(); };
  const auto field_of = [&](ContactParams<double> c) {
    plant.contact = c;
    try {
      sim::simulate(model, zero, {}, VectorXd::Zero(2), VectorXd::Zero(2), tight(0.1, 0.01), plant);
    } catch (const ParameterError& e) {
      return e.field();
    }
    return std::string("none");
  };
  ContactParams<double> c;
  c.stiffness = -1;
  CHECK(field_of(c) == "stiffness");
  c = {};
  c.friction = std::nan("");
  CHECK(field_of(c) == "friction");
  c = {};
  c.radius = 0;  // a point cannot press on a wall
  CHECK(field_of(c) == "radius");
  plant.contact = ContactParams<double>{};
  const sim::VelocityFunction still = [](double, const VectorXd&, const sim::Reference&, VectorXd& qd) { qd.setZero(); };
  CHECK_THROWS_AS(sim::simulate_kinematic(model, still, {}, VectorXd::Zero(2), tight(0.1, 0.01), plant), ParameterError);
}

TEST_CASE("a wall that gives way ends the run where the ball's centre reaches it, with the partial result") {
  const Modeld model = Modeld::uniform(1, 1.0, 1.0, 0.0, 0.0, 0.0);  // a horizontal plane: no gravity
  sim::Plant plant;
  plant.world = wall(Vector2d(-2, 0.5), Vector2d(2, 0.5));
  plant.contact = ContactParams<double>{};
  plant.contact->stiffness = 10;  // holds 0.1 N at the most (k r) against a push of 2 N at the tip
  plant.contact->damping = 0;
  const sim::ControllerFunction push = [](double, const VectorXd&, const VectorXd&, const sim::Reference&,
                                          VectorXd& tau) { tau.setConstant(2.0); };
  try {
    sim::simulate(model, push, {}, VectorXd::Zero(1), VectorXd::Zero(1), tight(5.0, 0.01), plant);
    FAIL("the run went on through the wall");
  } catch (const sim::SimulationError& e) {
    const sim::Result& r = e.partial_result();
    const double q_wall = std::asin(0.5);  // where the centre (the tip) reaches the wall's line
    std::printf("through the wall at t = %.9f s, q = %.12f (the wall's line at %.12f)\n", e.time(),
                r.q(r.size() - 1, 0), q_wall);
    CHECK(std::string(e.what()).find("passed through the wall") != std::string::npos);
    CHECK(std::abs(r.q(r.size() - 1, 0) - q_wall) < 1e-9);
    CHECK(count(r, Event::Kind::contact_onset) == 1);
  }
}
