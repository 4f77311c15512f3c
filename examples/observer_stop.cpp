// An observer that stops a run: example 1 until its tip is within 1 mm of the line's end point. The observer sees
// the result after every output sample and returns false to stop; simulate() then throws SimulationError (flag 0)
// carrying the rows up to that sample. The checks: the run stopped on the first sample within 1 mm, and its rows
// are bit for bit the first rows of the full run (the observer watches, it does not change the integration).
#include <cstdio>
#include <cstdlib>

#include "example1.hpp"

int main() {
  const example1::Setup s;
  const double within = 1e-3;  // [m]
  auto distance = [&](const nrplanar::sim::Result& r, long k) { return (r.x.row(k).transpose() - s.line.x1).norm(); };
  nrplanar::sim::Options o;
  o.t_end = 4.0;
  o.dt = 0.01;
  const auto full = example1::simulate(s, o);
  o.observer = [&](const nrplanar::sim::Result& partial, long rows) { return distance(partial, rows - 1) > within; };
  nrplanar::sim::Result stopped;
  try {
    example1::simulate(s, o);
    std::printf("observer_stop: the run was not stopped\n");
    return 1;
  } catch (const nrplanar::sim::SimulationError& e) {
    std::printf("observer_stop: %s\n", e.what());
    stopped = e.partial_result();
  }
  const long last = stopped.size() - 1;
  long first_within = 0;
  while (first_within < full.size() && distance(full, first_within) > within) ++first_within;
  std::printf("  stopped at t = %g s of %g s (row %ld)\n", stopped.t(last), o.t_end, last);
  bool ok = example1::check("rows of the stopped run - first row within 1 mm", std::abs(last - first_within), 0);
  ok &= example1::check("tip's distance to x1 at the stop [m]", distance(stopped, last), within);
  ok &= example1::check("max |q - q_full| over the stopped rows [rad]",
                        (stopped.q - full.q.topRows(stopped.size())).cwiseAbs().maxCoeff(), 0.0);
  return ok ? 0 : 1;
}
