// The paper's example 1 (python/nrplanar/runs/line5r.toml) for the C++ examples: a 5-R arm (links 0.4 m, 2 kg,
// friction 0.1 N m s, a 0.5 kg load) whose tip moves along a straight line under the pseudoinverse control (16).
#pragma once

#include <cstdio>

#include <nrplanar/control/pseudoinverse.hpp>
#include <nrplanar/kinematics.hpp>
#include <nrplanar/sim/simulator.hpp>
#include <nrplanar/task/line.hpp>

namespace example1 {

using Eigen::VectorXd;

/// The arm, its start and the line: from the start's tip to (0.75, 0.55) m in T = 2 s, starting at t0 = 0.25 s.
struct Setup {
  nrplanar::Modeld model = nrplanar::Modeld::uniform(5, 0.4, 2.0, 0.1, 0.5);
  VectorXd q0 = (VectorXd(5) << 1.4, -0.5, -0.6, -0.5, -0.4).finished();  ///< [rad]
  VectorXd qd0 = VectorXd::Zero(5);                                       ///< [rad/s]
  nrplanar::LineParams<double> line = make_line(model, q0);
  nrplanar::PseudoinverseParams<double> gains = make_gains();

  static nrplanar::LineParams<double> make_line(const nrplanar::Modeld& model, const VectorXd& q0) {
    nrplanar::Data<double> data(model);
    nrplanar::LineParams<double> p;
    p.x0 = nrplanar::fast_kinematics(model, data, q0, VectorXd::Zero(5)).x;
    p.x1 = Eigen::Vector2d(0.75, 0.55);
    p.T = 2.0;
    p.t0 = 0.25;
    return p;
  }
  /// Kp = 400 1/s^2, Kv = 40 1/s (critically damped task error), self-motion damping 2 1/s.
  static nrplanar::PseudoinverseParams<double> make_gains() {
    nrplanar::PseudoinverseParams<double> p;
    p.Kp = 400.0;
    p.Kv = 40.0;
    p.null_damping = 2.0;
    return p;
  }
};

/// Example 1 through sim::simulate with the built-in control (16) and line task, under the options `o`.
inline nrplanar::sim::Result simulate(const Setup& s, const nrplanar::sim::Options& o) {
  const nrplanar::LineTask<double> task(s.line);
  nrplanar::PseudoinverseControl<double> control(s.model, s.gains);
  return nrplanar::sim::simulate(
      s.model,
      [&](double t, const VectorXd& q, const VectorXd& qd, const nrplanar::sim::Reference& ref, VectorXd& tau) {
        control.compute(t, q, qd, ref, tau);
      },
      [&](double t, nrplanar::sim::Reference& ref) { task(t, ref); }, s.q0, s.qd0, o);
}

/// The largest |x_ref - x| [m] over the rows of a result.
inline double max_task_error(const nrplanar::sim::Result& r) { return r.error.rowwise().norm().maxCoeff(); }

/// Prints "name: value (bound)" and whether value <= bound; returns that.
inline bool check(const char* name, double value, double bound) {
  const bool ok = value <= bound;
  std::printf("  %-44s %.3e  (bound %.1e)  %s\n", name, value, bound, ok ? "ok" : "FAILED");
  return ok;
}

}  // namespace example1
