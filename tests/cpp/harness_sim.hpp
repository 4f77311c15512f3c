// The harness's part for the closed-loop tests (nrplanar::sim): tight solver options, and a controller or task
// object as the simulator's std::function.
#pragma once

#include <nrplanar/sim/simulator.hpp>

namespace harness {

/// BDF (the contacts and stops are stiff) to t_end [s] with output every dt [s] at rtol, atol, with room for the
/// many steps that takes: the options of the runs that check values near 1e-8 or below.
inline nrplanar::sim::Options tight(double t_end, double dt = 0.01, double rtol = 1e-10, double atol = 1e-12) {
  nrplanar::sim::Options o;
  o.method = nrplanar::sim::Method::bdf;
  o.rtol = rtol;
  o.atol = atol;
  o.t_end = t_end;
  o.dt = dt;
  o.max_steps = 1000000;
  return o;
}

/// A controller object (compute(t, q, qd, reference, tau)) as the simulator's controller function; it owns a copy.
template <typename C>
nrplanar::sim::ControllerFunction wrap(C c) {
  return [c](double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const nrplanar::sim::Reference& r,
             Eigen::VectorXd& tau) mutable { c.compute(t, q, qd, r, tau); };
}

/// A task object (task(t, reference)) as the simulator's task function; it owns a copy.
template <typename T>
nrplanar::sim::TaskFunction wrap_task(T task) {
  return [task](double t, nrplanar::sim::Reference& r) { task(t, r); };
}

}  // namespace harness
