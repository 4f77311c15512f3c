// TimeOptimalPathTask's calls allocate nothing once it is built (the reference at any time, before, during and after
// the motion).
#include "no_malloc.hpp"  // first: before any Eigen include

#include <catch2/catch.hpp>

#include <nrplanar/task.hpp>

TEST_CASE("TimeOptimalPathTask's reference allocates nothing") {
  const auto arm = nrplanar::Modeld::uniform(4, 0.5, 1.0, 0.02);
  const Eigen::VectorXd q0 = (Eigen::VectorXd(4) << 0.9, -0.6, -0.5, -0.4).finished();
  nrplanar::Data<double> d(arm);
  nrplanar::fast_kinematics(arm, d, q0, Eigen::VectorXd::Zero(4));
  nrplanar::TimeOptimalPathTask<double>::Params p;
  p.points.resize(2, 3);
  p.points << d.x, d.x + Eigen::Vector2d(-0.15, 0.1), d.x + Eigen::Vector2d(-0.3, 0.05);
  p.tau_max = {60.0, 35.0, 15.0, 5.0};
  p.grid = 200;
  p.t0 = 0.1;
  const nrplanar::TimeOptimalPathTask<double> task(arm, p, q0);
  nrplanar::TaskReference<double> ref;
  const double T = task.duration();
  NoMalloc guard;
  for (double t : {0.0, 0.1 + 0.37 * (T - 0.1), T + 1.0}) REQUIRE_NOTHROW(task(t, ref));
}
