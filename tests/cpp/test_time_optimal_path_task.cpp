// TimeOptimalPathTask: the catalog task of the time-optimal motion along a tip path. Its tip reference lies on the
// tip path (spline_through of the points, evaluated at the task's s(t)) and moves along it with xd = x'(s) s_dot,
// xdd = x'(s) s_ddot + x''(s) s_dot^2 (the chain rule in task space, against the task's joint-space kinematics);
// its timing is time_optimal's on the minimum-norm joint path (or redundancy_aware_timing's) with the limits as
// given; a computed-torque run on the exact model follows it within the torque limits; bad requests name the field
// and where along the path they fail.
#include <catch2/catch.hpp>
#include <nrplanar/control/computed_torque.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task.hpp>

#include <random>

#include "harness.hpp"

using namespace harness;
using Task = nrplanar::TimeOptimalPathTask<double>;

namespace {
const nrplanar::Modeld arm = nrplanar::Modeld::uniform(4, 0.5, 1.0, 0.02);
const VecX Q0 = (VecX(4) << 0.9, -0.6, -0.5, -0.4).finished();

Task::Params params() {
  nrplanar::Data<double> d(arm);
  nrplanar::fast_kinematics(arm, d, Q0, VecX::Zero(4));
  Task::Params p;
  p.points.resize(2, 4);
  p.points.col(0) = d.x;
  p.points.col(1) = d.x + Eigen::Vector2d(-0.15, 0.1);
  p.points.col(2) = d.x + Eigen::Vector2d(-0.3, 0.05);
  p.points.col(3) = d.x + Eigen::Vector2d(-0.4, -0.1);
  p.qd_max = {2.0};
  p.tau_max = {60.0, 35.0, 15.0, 5.0};
  p.grid = 400;
  p.t0 = 0.25;
  return p;
}

nrplanar::JointPath<double, 2> tip_of(const Task::Params& p) {
  const Eigen::Matrix<double, 2, Eigen::Dynamic> pts = p.points;
  return nrplanar::spline_through(pts);
}
}  // namespace

TEST_CASE("the tip reference is on the tip path and moves along it with the task's timing") {
  const Task::Params p = params();
  const Task task(arm, p, Q0);
  const auto tip = tip_of(p);
  CHECK(task.duration() == p.t0 + task.result().duration);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> when(p.t0, task.duration());
  double pos = 0, vel = 0, acc = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const double t = trial == 0 ? 0.0 : trial == 1 ? task.duration() + 1 : when(rng);
    nrplanar::TaskReference<double> ref;
    task(t, ref);
    double s, sd, sdd;
    task.timed().path_state(t, s, sd, sdd);
    Eigen::Vector2d x, dx, ddx;
    tip.eval(s, x, dx, ddx);
    pos = std::max(pos, (ref.x - x).norm());
    vel = std::max(vel, (ref.xd - dx * sd).norm());
    acc = std::max(acc, (ref.xdd - dx * sdd - ddx * sd * sd).norm());
  }
  INFO("tip path against the reference: position " << pos << " m, velocity " << vel << " m/s, acceleration " << acc);
  CHECK(pos < 1e-9);
  CHECK(vel < 1e-7);  // the joint spline through 2001 waypoints against the tip spline: O(h^2) in the derivatives
  CHECK(acc < 1e-4);
}

TEST_CASE("its timing is time_optimal's on the minimum-norm joint path, a single limit standing for every joint") {
  const Task::Params p = params();
  const Task task(arm, p, Q0);
  const nrplanar::NullSpacePath<double> paths(arm, tip_of(p), Q0);
  const nrplanar::JointPath<double> path = paths.joint_path(VecX::Zero(paths.parameters()));
  nrplanar::PathLimits<double> lim;
  lim.qd_max = VecX::Constant(4, 2.0);
  lim.tau_max = (VecX(4) << 60.0, 35.0, 15.0, 5.0).finished();
  nrplanar::TimeOptimalOptions o;
  o.grid = 400;
  const auto r = nrplanar::time_optimal(arm, path, lim, o);
  CHECK(task.result().duration == r.duration);
  CHECK(task.result().s.size() == 401);
  // at the grid times the joint reference is the result's samples (t0 = 0: t0 + t_i - t0 may round below t_i, into
  // the interval before, whose s_ddot differs)
  Task::Params from_zero = p;
  from_zero.t0 = 0;
  const Task task0(arm, from_zero, Q0);
  VecX q(4), qd(4), qdd(4);
  for (long i = 1; i < r.s.size() - 1; ++i) {
    task0.timed().joint_reference(r.t(i), q, qd, qdd);
    CHECK((q - r.q.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((qd - r.qd.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-11);
    CHECK((qdd - r.qdd.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-8);
  }
  // q0 in the parameters wins over the run's configuration
  Task::Params with_q0 = p;
  with_q0.q0 = Q0;
  CHECK(Task(arm, with_q0, VecX::Zero(4)).duration() == task.duration());
}

TEST_CASE("the redundancy-aware joint path is redundancy_aware_timing's, and never slower") {
  Task::Params p = params();
  p.grid = 150;
  p.redundant = true;
  const Task task(arm, p, Q0);
  nrplanar::PathLimits<double> lim;
  lim.qd_max = VecX::Constant(4, 2.0);
  lim.tau_max = (VecX(4) << 60.0, 35.0, 15.0, 5.0).finished();
  nrplanar::TimeOptimalOptions o;
  o.grid = 150;
  const auto r = nrplanar::redundancy_aware_timing(arm, tip_of(p), Q0, lim, o);
  CHECK(task.result().duration == r.duration);
  CHECK(r.duration <= r.duration_min_norm);
  nrplanar::TaskReference<double> ref;
  task(task.duration(), ref);
  CHECK((ref.x - p.points.col(3)).norm() < 1e-9);
}

TEST_CASE("a computed-torque run on the exact model follows the time-optimal motion within the torque limits") {
  const Task::Params p = params();
  const Task task(arm, p, Q0);
  nrplanar::ComputedTorqueControl<double>::Params gains;
  gains.q_ref = task.timed().q_r(0.0);
  gains.Kp = 400.0;
  gains.Kv = 40.0;
  nrplanar::ComputedTorqueControl<double> ctc(arm, gains);
  VecX q(4), qd(4), qdd(4);
  nrplanar::sim::Options o;
  o.t_end = task.duration() + 0.1;
  o.dt = 0.005;
  o.max_step = 1e-3;
  const auto run = nrplanar::sim::simulate(
      arm,
      [&](double t, const VecX& x, const VecX& xd, const nrplanar::sim::Reference& ref, VecX& tau) {
        task.timed().joint_reference(t, q, qd, qdd);
        ctc.set_reference(q, qd, qdd);
        ctc.compute(t, x, xd, ref, tau);
      },
      [&](double t, nrplanar::sim::Reference& ref) { task(t, ref); }, task.timed().q_r(0.0), VecX::Zero(4), o);
  const VecX tau_max = Eigen::Map<const VecX>(p.tau_max.data(), 4);
  double err = 0, tip = 0, worst = 0;
  for (long k = 0; k < run.t.size(); ++k) {
    err = std::max(err, (run.q.row(k).transpose() - task.timed().q_r(run.t(k))).cwiseAbs().maxCoeff());
    tip = std::max(tip, (run.x.row(k) - run.x_ref.row(k)).norm());
    worst = std::max(worst, (run.tau.row(k).transpose().cwiseAbs().array() / tau_max.array()).maxCoeff());
  }
  INFO("joint error " << err << " rad, tip error " << tip << " m, worst torque ratio " << worst);
  CHECK(err < 1e-5);         // started on the reference with the exact model: no transient to speak of
  CHECK(tip < 1e-5);
  CHECK(worst <= 1 + 1e-3);  // the limits hold (interpolation: O(delta^2) between grid points)
  CHECK(worst > 0.999);      // and are touched: the motion is time-optimal
}

TEST_CASE("bad requests name the field, and where along the path they fail") {
  Task::Params p = params();
  SECTION("a limit of the wrong size") {
    p.tau_max = {1.0, 2.0};
    CHECK_THROWS_WITH(Task(arm, p, Q0), Catch::Contains("tau_max") && Catch::Contains("got 2 numbers"));
  }
  SECTION("no limit at all") {
    p.qd_max.clear();
    p.tau_max.clear();
    CHECK_THROWS_WITH(Task(arm, p, Q0), Catch::Contains("give at least one of qd_max, qdd_max, tau_max"));
  }
  SECTION("no start configuration") {
    CHECK_THROWS_WITH(Task(arm, p), Catch::Contains("q0") && Catch::Contains("got 0"));
  }
  SECTION("a point out of reach") {
    p.points.col(2) = Eigen::Vector2d(3.0, 0.0);
    try {
      Task(arm, p, Q0);
      FAIL("no error");
    } catch (const nrplanar::ParameterError& e) {
      CHECK(e.field() == "tip");
      CHECK_THAT(e.what(), Catch::Contains("cannot follow the tip path at s = "));
    }
  }
  SECTION("torques that cannot hold the arm against gravity") {
    p.tau_max = {60.0, 35.0, 15.0, 0.5};
    try {
      Task(arm, p, Q0);
      FAIL("no error");
    } catch (const nrplanar::InfeasiblePathError& e) {
      CHECK(e.field() == "tau_max");
      CHECK(e.index() == 3);
      CHECK((e.grid_index() == 0 || e.grid_index() == p.grid));  // at rest at either end: where it is found first
      CHECK_THAT(e.what(), Catch::Contains("cannot hold the arm against gravity") && Catch::Contains("at s = "));
    }
  }
}
