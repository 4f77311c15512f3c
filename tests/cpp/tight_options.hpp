// The solver options of the closed-loop tests that check values near 1e-8 or below: BDF (the contacts and stops are
// stiff) at tight tolerances, with room for the many steps that takes.
#pragma once

#include <nrplanar/sim/options.hpp>

/// BDF to t_end [s] with output every dt [s] at rtol, atol.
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
