// The paper's example 1 in C++: sim::simulate with a built-in controller (the pseudoinverse control (16)) and a
// built-in task (nrplanar::LineTask). The control law linearises the task error exactly, e'' + Kv e' + Kp e = 0,
// and e(0) = 0, so the tip follows the line to the integrator's accuracy (rtol 1e-8, atol 1e-10): the run checks
// the task error stays below 1e-6 m and that the tip ends on the line's end point.
#include <cstdio>

#include "example1.hpp"

int main() {
  const example1::Setup s;
  nrplanar::sim::Options o;
  o.t_end = 4.0;
  o.dt = 0.01;
  const auto r = example1::simulate(s, o);
  const long last = r.size() - 1;
  std::printf("sim_line5r: 5-R arm along a line, %g s, %ld samples, %ld steps, %ld right-hand sides\n", r.t(last),
              r.size(), r.stats.steps, r.stats.rhs_evals);
  bool ok = example1::check("max task error |x_ref - x| [m]", example1::max_task_error(r), 1e-6);
  ok &= example1::check("final |x - x1| [m]", (r.x.row(last).transpose() - s.line.x1).norm(), 1e-6);
  ok &= example1::check("final |xd| [m/s]", r.xd.row(last).norm(), 1e-6);
  return ok ? 0 : 1;
}
