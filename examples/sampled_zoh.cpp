// The sampled variant of example 1: a digital controller at 1 kHz with zero-order hold (Options::control_period =
// 1 ms): the controller runs once per tick on the state there and its torque is held until the next tick.
//
// Checked against an independent route: the same hold integrated by fixed-step RK4 (10 steps of 0.1 ms per tick,
// error ~ h^4) on the forward dynamics, which must agree with CVODE's run (at rtol 1e-11: the self-motion is only damped, so
// the solver's errors in q add up over the 3000 restarts) to 1e-7 rad; and the hold's cost in
// tracking: the task error stays below 1e-4 m (the continuous loop's is below 1e-6 m; a 1 ms hold lags by ~ the
// tick over which the reference's acceleration changes).
#include <cstdio>

#include <nrplanar/aba.hpp>

#include "example1.hpp"

int main() {
  const example1::Setup s;
  const nrplanar::LineTask<double> task(s.line);
  nrplanar::PseudoinverseControl<double> control(s.model, s.gains);
  auto controller = [&](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                        const nrplanar::sim::Reference& ref, Eigen::VectorXd& tau) { control.compute(t, q, qd, ref, tau); };
  auto reference = [&](double t, nrplanar::sim::Reference& ref) { task(t, ref); };
  const double period = 1e-3, t_end = 3.0;
  nrplanar::sim::Options o;
  o.t_end = t_end;
  o.dt = 0.01;
  o.control_period = period;
  o.rtol = 1e-11;
  o.atol = 1e-13;
  const auto r = nrplanar::sim::simulate(s.model, controller, reference, s.q0, s.qd0, o);

  // The independent route: RK4 on aba with the torque held over each tick.
  nrplanar::Data<double> data(s.model);
  Eigen::VectorXd q = s.q0, qd = s.qd0, tau(5);
  nrplanar::sim::Reference ref;
  auto acc = [&](const Eigen::VectorXd& qq, const Eigen::VectorXd& vv) -> Eigen::VectorXd {
    return nrplanar::aba(s.model, data, qq, vv, tau);
  };
  const long ticks = static_cast<long>(t_end / period + 0.5), sub = 10;
  const double h = period / sub;
  for (long k = 0; k < ticks; ++k) {
    reference(k * period, ref);
    controller(k * period, q, qd, ref, tau);
    for (long j = 0; j < sub; ++j) {
      const Eigen::VectorXd k1q = qd, k1v = acc(q, qd);
      const Eigen::VectorXd k2q = qd + h / 2 * k1v, k2v = acc(q + h / 2 * k1q, k2q);
      const Eigen::VectorXd k3q = qd + h / 2 * k2v, k3v = acc(q + h / 2 * k2q, k3q);
      const Eigen::VectorXd k4q = qd + h * k3v, k4v = acc(q + h * k3q, k4q);
      q += h / 6 * (k1q + 2 * k2q + 2 * k3q + k4q);
      qd += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v);
    }
  }
  const long last = r.size() - 1;
  std::printf("sampled_zoh: example 1 under a 1 kHz zero-order hold, %g s, %ld controller calls, %ld right-hand sides\n",
              r.t(last), r.stats.controller_calls, r.stats.rhs_evals);
  bool ok = example1::check("|q_cvode - q_rk4| at the end [rad]", (r.q.row(last).transpose() - q).norm(), 1e-7);
  ok &= example1::check("|qd_cvode - qd_rk4| at the end [rad/s]", (r.qd.row(last).transpose() - qd).norm(), 1e-8);
  ok &= example1::check("max task error |x_ref - x| [m]", example1::max_task_error(r), 1e-4);
  return ok ? 0 : 1;
}
