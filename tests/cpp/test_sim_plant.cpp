// The simulated plant: torque saturation, joint stops (springs and impacts), velocity limits and collisions, each
// event against an independent route (the sign of its function on either side of the event time, from CVODE's
// dense output; the energy of the arm written out link by link), and the run unchanged when the plant is empty.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>

#include <nrplanar/control.hpp>
#include <nrplanar/nrplanar.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include "harness.hpp"
#include "harness_sim.hpp"

using namespace nrplanar;
using harness::wrap;
using Eigen::Vector2d;
using Eigen::VectorXd;
using sim::Event;

namespace {

const sim::ControllerFunction passive = [](double, const VectorXd&, const VectorXd&, const sim::Reference&,
                                           VectorXd& tau) { tau.setZero(); };

double energy(const Modeld& m, const VectorXd& q, const VectorXd& qd) {
  return harness::kinetic_energy<double>(m, q, qd) + harness::potential_energy<double>(m, q);
}

/// The run again with output samples delta before and after every event of `kind` (events too close to another
/// or to the ends are left out): the sign of an event function on either side of its time, read from the same
/// trajectory (CVODE's steps do not depend on the output times). `at` pairs each event with its "before" row.
struct Around {
  sim::Result r;
  std::vector<std::pair<Event, long>> at;
};
template <typename Run>
Around around_events(Run&& run, const sim::Result& r, Event::Kind kind, double delta, sim::Options o) {
  o.output_times = {o.t0};
  std::vector<Event> kept;
  for (const Event& e : r.events)
    if (e.kind == kind && e.time - delta > o.output_times.back() + delta && e.time + 2 * delta < o.t_end) {
      o.output_times.push_back(e.time - delta);
      o.output_times.push_back(e.time + delta);
      kept.push_back(e);
    }
  Around a{run(o), {}};
  for (std::size_t j = 0; j < kept.size(); ++j) a.at.emplace_back(kept[j], static_cast<long>(1 + 2 * j));
  return a;
}

}  // namespace

TEST_CASE("an empty plant is the plain run, bit for bit") {
  const Modeld arm = Modeld::uniform(3, 0.6, 1.2, 0.1);
  sim::Options o;
  o.t_end = 1.0;
  const VectorXd q0 = VectorXd::Constant(3, 0.4), z = VectorXd::Zero(3);
  const sim::Result a = sim::simulate(arm, passive, {}, q0, z, o);
  const sim::Result b = sim::simulate(arm, passive, {}, q0, z, o, sim::Plant{});
  CHECK(a.q == b.q);
  CHECK(a.tau_applied.cols() == 0);
  CHECK(a.clearance.size() == 0);
  CHECK(a.events.empty());
}

TEST_CASE("torque saturation: the applied torque never exceeds its limit, events where the command crosses it") {
  const Modeld arm = Modeld::uniform(4, 0.5, 1.5, 0.05);
  VectorXd q0(4), q_ref(4);
  q0 << 0.3, -0.2, 0.4, 0.1;
  q_ref << 1.2, 0.6, -0.5, 0.8;
  const auto ctrl = wrap(PdGravityControl<double>(arm, harness::joint_gains<PdGravityParams<double>>(q_ref, 120.0,
      15.0)));
  sim::Plant plant;
  plant.limits.tau_max = VectorXd::Constant(4, 12.0);
  sim::Options o;
  o.t_end = 2.0;
  o.dt = 1e-3;
  auto run = [&](const sim::Options& opt) { return sim::simulate(arm, ctrl, {}, q0, VectorXd::Zero(4), opt, plant); };
  const sim::Result r = run(o);
  CHECK(r.tau_applied.cwiseAbs().maxCoeff() <= 12.0);
  CHECK(r.tau.cwiseAbs().maxCoeff() > 12.0);  // the limit did matter
  int on = 0, off = 0;
  for (const Event& e : r.events) on += e.kind == Event::Kind::saturation_on, off += e.kind == Event::Kind::saturation_off;
  CHECK(on >= 1);
  CHECK(off >= 1);
  // wherever the command lies within its limit the arm receives it unchanged, and at the limit otherwise
  for (long k = 0; k < r.size(); ++k)
    for (int i = 0; i < 4; ++i) {
      const double c = r.tau(k, i), a = r.tau_applied(k, i);
      CHECK(a == (std::abs(c) <= 12.0 ? c : std::copysign(12.0, c)));
    }
  // each event lies on a change of sign of tau_max - |tau_cmd| within 1e-9 s
  for (const Event::Kind kind : {Event::Kind::saturation_on, Event::Kind::saturation_off}) {
    const Around a = around_events(run, r, kind, 1e-9, o);
    CHECK(!a.at.empty());
    for (const auto& [e, k] : a.at) {
      const double before = 12.0 - std::abs(a.r.tau(k, e.index)), after = 12.0 - std::abs(a.r.tau(k + 1, e.index));
      if (kind == Event::Kind::saturation_on) CHECK((before >= 0 && after <= 0));
      else CHECK((before <= 0 && after >= 0));
    }
  }
  std::cout << "saturation: " << on << " onsets, " << off << " releases, |tau_applied| <= 12 N m\n";
}

TEST_CASE("spring stops: the joint is held near its stop, contact and release where it crosses") {
  const Modeld arm = Modeld::uniform(2, 0.7, 1.0);
  sim::Plant plant;
  plant.limits.q_min = VectorXd::Constant(2, -0.3);
  plant.limits.q_max = VectorXd::Constant(2, 2.5);
  sim::Options o;
  o.t_end = 2.0;
  o.dt = 1e-3;
  o.method = sim::Method::bdf;  // a stiff stop
  VectorXd q0(2);
  q0 << 0.2, 0.0;
  const sim::Result r = sim::simulate(arm, passive, {}, q0, VectorXd::Zero(2), o, plant);  // falls onto -0.3
  CHECK(r.q.col(0).minCoeff() > -0.3 - 0.05);  // k = 1e4 N m/rad against the weight: a few mrad
  CHECK(r.q.col(0).minCoeff() < -0.3);
  const Around a = around_events([&](const sim::Options& opt) {
    return sim::simulate(arm, passive, {}, q0, VectorXd::Zero(2), opt, plant);
  }, r, Event::Kind::stop_contact, 1e-9, o);
  REQUIRE(!a.at.empty());
  for (const auto& [e, k] : a.at) {
    const double lo = plant.limits.q_min(e.index), hi = plant.limits.q_max(e.index);
    const double before = std::min(a.r.q(k, e.index) - lo, hi - a.r.q(k, e.index));
    const double after = std::min(a.r.q(k + 1, e.index) - lo, hi - a.r.q(k + 1, e.index));
    CHECK((before >= 0 && after <= 0));
  }
}

TEST_CASE("impact stops: each impact turns qd_i into -e qd_i and loses (1 - e^2) of the normal kinetic energy") {
  const Modeld arm(VectorXd::Constant(3, 0.6), VectorXd::Constant(3, 0.3), VectorXd::Constant(3, 1.0),
                   VectorXd::Constant(3, 0.03));  // no friction: the energy changes only at the impacts
  sim::Plant plant;
  plant.limits.q_min = VectorXd::Constant(3, -0.6);
  plant.limits.q_max = VectorXd::Constant(3, 0.6);
  plant.limits.stop = sim::Stop::impact;
  plant.limits.restitution = 0.6;
  sim::Options o;
  o.t_end = 1.5;
  o.dt = 1e-3;
  o.rtol = 1e-11;
  o.atol = 1e-12;
  VectorXd q0(3);
  q0 << 0.5, 0.4, -0.3;
  auto run = [&](const sim::Options& opt) { return sim::simulate(arm, passive, {}, q0, VectorXd::Zero(3), opt, plant); };
  const sim::Result r = run(o);
  int impacts = 0;
  for (const Event& e : r.events) impacts += e.kind == Event::Kind::impact;
  REQUIRE(impacts >= 2);
  const Around a = around_events(run, r, Event::Kind::impact, 1e-9, o);
  REQUIRE(!a.at.empty());
  double worst = 0;
  for (const auto& [e, k] : a.at) {
    const VectorXd qa = a.r.q.row(k).transpose(), qb = a.r.q.row(k + 1).transpose();
    const VectorXd va = a.r.qd.row(k).transpose(), vb = a.r.qd.row(k + 1).transpose();
    // the energy lost, from the arm's energy written out link by link, against the event's (1 - e^2) formula
    const double lost = energy(arm, qa, va) - energy(arm, qb, vb);
    worst = std::max(worst, std::abs(lost - e.value) / e.value);
    CHECK(lost == Approx(e.value).epsilon(1e-6));
    bool rest = false;
    for (const Event& f : r.events) rest = rest || (f.kind == Event::Kind::rest && f.time == e.time && f.index == e.index);
    if (!rest) CHECK(vb(e.index) == Approx(-0.6 * va(e.index)).margin(1e-7));  // qdd over the 2e-9 s between
  }
  // and between impacts the energy is conserved
  for (long j = 1; j < r.size(); ++j) {
    bool impact_between = false;
    for (const Event& e : r.events) impact_between = impact_between || (e.time > r.t(j - 1) && e.time <= r.t(j) && e.kind == Event::Kind::impact);
    if (!impact_between)
      CHECK(std::abs(energy(arm, r.q.row(j).transpose(), r.qd.row(j).transpose()) -
                     energy(arm, r.q.row(j - 1).transpose(), r.qd.row(j - 1).transpose())) <= 1e-8);
  }
  CHECK(r.q.minCoeff() >= -0.6 - 1e-9);
  CHECK(r.q.maxCoeff() <= 0.6 + 1e-9);
  std::cout << "impact stops: " << impacts << " impacts, worst relative error of the energy lost " << worst << "\n";
}

TEST_CASE("a collision ends the run where the clearance reaches zero, with the partial result") {
  const Modeld arm = Modeld::uniform(3, 0.5, 1.0, 0.2);
  sim::Plant plant;
  Circle<double> c;
  c.center << 0.3, -1.1;
  c.radius = 0.2;
  plant.world.add(c);
  plant.collision.link_radius = 0.02;
  sim::Options o;
  o.t_end = 3.0;
  o.dt = 0.01;
  const VectorXd q0 = VectorXd::Constant(3, 0.1);
  try {
    sim::simulate(arm, passive, {}, q0, VectorXd::Zero(3), o, plant);
    FAIL("no collision");
  } catch (const sim::CollisionError& e) {
    const sim::Result& p = e.partial_result();
    CHECK(e.obstacle() == 0);
    CHECK(p.t(p.size() - 1) == e.time());
    CHECK(std::abs(p.clearance(p.size() - 1)) <= 1e-9);
    CHECK(p.clearance.head(p.size() - 1).minCoeff() > 0);
    // against the geometry: the collision point lies link_radius + radius from the centre
    CHECK((e.point() - c.center).norm() == Approx(0.22).epsilon(1e-8));
    bool reported = false;
    for (const Event& ev : p.events) reported = reported || ev.kind == Event::Kind::collision;
    CHECK(reported);
    std::cout << "collision: " << e.what() << "\n";
  }
}

TEST_CASE("velocity limits are reported where they are crossed, not enforced") {
  const Modeld arm = Modeld::uniform(2, 0.7, 1.0);
  sim::Plant plant;
  plant.limits.qd_max = VectorXd::Constant(2, 1.5);
  sim::Options o;
  o.t_end = 1.0;
  const sim::Result r = sim::simulate(arm, passive, {}, VectorXd::Constant(2, 0.5), VectorXd::Zero(2), o, plant);
  CHECK(r.qd.cwiseAbs().maxCoeff() > 1.5);
  bool limit = false;
  for (const Event& e : r.events) limit = limit || e.kind == Event::Kind::velocity_limit;
  CHECK(limit);
}

TEST_CASE("bad limits are refused by name") {
  const Modeld arm = Modeld::uniform(3);
  const VectorXd z = VectorXd::Zero(3);
  sim::Options o;
  o.t_end = 1.0;
  auto refused = [&](sim::Plant p, const char* what) {
    CHECK_THROWS_WITH(sim::simulate(arm, passive, {}, z, z, o, p), Catch::Contains(what));
  };
  sim::Plant p;
  p.limits.tau_max = VectorXd::Constant(2, 1.0);
  refused(p, "tau_max: expected 3 entries");
  p = {};
  p.limits.tau_max = VectorXd::Constant(3, -1.0);
  refused(p, "tau_max[0]: must be > 0");
  p = {};
  p.limits.q_min = VectorXd::Constant(3, 1.0);
  refused(p, "q_max: needed with q_min");
  p.limits.q_max = VectorXd::Constant(3, 0.5);
  refused(p, "q_max[0]: must exceed q_min[0]");
  p = {};
  p.limits.q_min = VectorXd::Constant(3, 0.1);
  p.limits.q_max = VectorXd::Constant(3, 1.0);
  p.limits.stop = sim::Stop::impact;
  refused(p, "q0[0]: starts beyond its stop");
  p = {};
  p.collision.link_radius = -0.1;
  refused(p, "link_radius");
  p = {};
  p.limits.restitution = 1.5;
  refused(p, "restitution: must be in [0, 1]");
}
