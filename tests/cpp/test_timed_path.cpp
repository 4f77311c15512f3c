// TimedPath: the time-optimal result as a task. At the grid times it is the result's samples; between them its
// derivatives are those of q(s(t)) (finite differences); the tip reference is the arm's kinematics of it; a
// computed-torque simulation tracks it within the torque limits.
#include <catch2/catch.hpp>
#include <nrplanar/control/computed_torque.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/timing/timed_path.hpp>

#include <random>

#include "harness.hpp"

using namespace harness;

namespace {
struct Scene {
  nrplanar::Modeld model = nrplanar::Modeld::uniform(3, 0.5, 1.5, 0.05);
  nrplanar::JointPath<double> path{VecX::LinSpaced(5, 0, 1),
                                   (MatX(5, 3) << 0.0, 0.3, -0.2, 0.4, 0.1, 0.2, 0.9, -0.3, 0.5, 1.2, -0.4, 0.3,
                                    1.4, -0.2, -0.1).finished()};
  nrplanar::PathLimits<double> lim;
  nrplanar::TimeOptimalResult<double> r;
  Scene() {
    lim.qd_max = VecX::Constant(3, 2.0);
    lim.qdd_max = VecX::Constant(3, 6.0);
    lim.tau_max = VecX::Constant(3, 40.0);
    nrplanar::TimeOptimalOptions o;
    o.grid = 400;
    r = nrplanar::time_optimal(model, path, lim, o);
  }
};
}  // namespace

TEST_CASE("at the grid times the timed path is the result's samples") {
  const Scene c;
  CHECK(nrplanar::TimedPath<double>(c.model, c.path, c.r, 0.5).duration() == Approx(0.5 + c.r.duration).epsilon(1e-15));
  const nrplanar::TimedPath<double> timed(c.model, c.path, c.r);
  VecX q(3), qd(3), qdd(3);
  for (long i = 1; i < c.r.s.size() - 1; ++i) {  // at t_i the interval i begins (at t_0 the arm still waits)
    timed.joint_reference(c.r.t(i), q, qd, qdd);
    CHECK((q - c.r.q.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((qd - c.r.qd.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-12);
    CHECK((qdd - c.r.qdd.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-9);
  }
  CHECK((timed.q_r(0.0) - c.r.q.row(0).transpose()).norm() == 0);            // waiting at the start
  CHECK((timed.q_r(99.0) - c.r.q.bottomRows(1).transpose()).norm() < 1e-15);  // and at the end
  CHECK(timed.qd_r(99.0).norm() == 0);
}

TEST_CASE("between grid times its derivatives are those of q(s(t)), and the tip follows the kinematics") {
  const Scene c;
  const nrplanar::TimedPath<double> timed(c.model, c.path, c.r);
  nrplanar::Data<double> data(c.model);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> when(0.0, c.r.duration);
  const double h = 1e-6;
  for (int trial = 0; trial < 200; ++trial) {
    const double t = when(rng);
    double s0, s1, sd, sdd, dummy;
    timed.path_state(t - h, s0, dummy, dummy);
    timed.path_state(t + h, s1, dummy, dummy);
    timed.path_state(t, dummy, sd, sdd);
    const VecX dq = (timed.q_r(t + h) - timed.q_r(t - h)) / (2 * h), ddq = (timed.qd_r(t + h) - timed.qd_r(t - h)) / (2 * h);
    // a grid time in between: s_ddot jumps, the central difference of qd is not its derivative
    const bool smooth = std::abs((timed.qdd_r(t + h) - timed.qdd_r(t - h)).norm()) < 1e-3;
    CHECK((s1 - s0) / (2 * h) == Approx(sd).margin(1e-7));
    CHECK((dq - timed.qd_r(t)).cwiseAbs().maxCoeff() < 1e-7);
    if (smooth) CHECK((ddq - timed.qdd_r(t)).cwiseAbs().maxCoeff() < 1e-6);
    nrplanar::TaskReference<double> ref, ra, rb;
    timed(t, ref);
    timed(t - h, ra);
    timed(t + h, rb);
    nrplanar::fast_kinematics(c.model, data, timed.q_r(t), timed.qd_r(t));
    CHECK((ref.x - data.x).norm() < 1e-15);
    CHECK(((rb.x - ra.x) / (2 * h) - ref.xd).norm() < 1e-7);
    if (smooth) CHECK(((rb.xd - ra.xd) / (2 * h) - ref.xdd).norm() < 1e-6);
  }
}

TEST_CASE("a computed-torque simulation tracks the time-optimal motion within the torque limits") {
  const Scene c;
  const nrplanar::TimedPath<double> timed(c.model, c.path, c.r);
  nrplanar::ComputedTorqueControl<double>::Params gains;
  gains.q_ref = timed.q_r(0.0);
  gains.Kp = 400.0;
  gains.Kv = 40.0;
  nrplanar::ComputedTorqueControl<double> ctc(c.model, gains);
  VecX q(3), qd(3), qdd(3);
  nrplanar::sim::Options o;
  o.t_end = c.r.duration;
  o.dt = 0.005;
  o.max_step = 1e-3;
  const auto run = nrplanar::sim::simulate(
      c.model,
      [&](double t, const VecX& x, const VecX& xd, const nrplanar::sim::Reference& ref, VecX& tau) {
        timed.joint_reference(t, q, qd, qdd);
        ctc.set_reference(q, qd, qdd);
        ctc.compute(t, x, xd, ref, tau);
      },
      [&](double t, nrplanar::sim::Reference& ref) { timed(t, ref); }, timed.q_r(0.0), VecX::Zero(3), o);
  double err = 0, worst = 0;
  for (long k = 0; k < run.t.size(); ++k) {
    err = std::max(err, (run.q.row(k).transpose() - timed.q_r(run.t(k))).cwiseAbs().maxCoeff());
    worst = std::max(worst, run.tau.row(k).cwiseAbs().maxCoeff() / 40.0);
  }
  INFO("tracking error " << err << " rad, worst torque ratio " << worst);
  CHECK(err < 1e-5);          // started on the reference with the exact model: it stays there
  CHECK(worst <= 1 + 1e-3);   // and the torques stay at their limits (interpolation: O(delta^2) between grid points)
  CHECK(worst > 0.999);       // touching them: the motion is time-optimal
}
