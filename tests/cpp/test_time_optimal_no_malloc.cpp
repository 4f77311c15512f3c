// TimeOptimal::solve allocates nothing once the solver is set up (fixed and dynamic N, with friction), and
// TimedPath's queries allocate nothing either.
#include "no_malloc.hpp"  // first: before any Eigen include

#include <catch2/catch.hpp>

#include <nrplanar/timing/timed_path.hpp>

namespace {

template <int N>
void check(int n) {
  const auto model = nrplanar::Model<double, N>::uniform(n, 0.5, 2.0, 0.1);  // with friction B = 0.1 I
  Eigen::Matrix<double, Eigen::Dynamic, N> Q(4, n);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < n; ++j) Q(i, j) = 0.3 * i * (j % 2 ? -1 : 1) + 0.1 * j;
  const nrplanar::JointPath<double, N> path(Eigen::VectorXd::LinSpaced(4, 0, 1), Q);
  nrplanar::PathLimits<double> lim;
  lim.qd_max = Eigen::VectorXd::Constant(n, 3.0);
  lim.qdd_max = Eigen::VectorXd::Constant(n, 10.0);
  lim.tau_max = Eigen::VectorXd::Constant(n, 10.0 * n * n + 20);  // above gravity: 9.81 m L n^2 / 2
  for (auto d : {nrplanar::Discretization::collocation, nrplanar::Discretization::interpolation}) {
    nrplanar::TimeOptimalOptions o;
    o.grid = 200;
    o.discretization = d;
    nrplanar::TimeOptimal<double, N> solver(model, lim, o);
    double T = 0;
    {
      NoMalloc guard;
      REQUIRE_NOTHROW(T = solver.solve(path).duration);
    }
    CHECK(T > 0);
    CHECK(solver.result().friction_iterations >= 2);
    const nrplanar::TimedPath<double, N> timed(model, path, solver.result());
    typename nrplanar::TimedPath<double, N>::Vector q(n), qd(n), qdd(n);
    nrplanar::TaskReference<double> ref;
    NoMalloc guard;
    REQUIRE_NOTHROW(timed.joint_reference(0.37 * T, q, qd, qdd));
    REQUIRE_NOTHROW(timed(0.37 * T, ref));
  }
}
}  // namespace

TEST_CASE("the guard catches an allocation") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("TimeOptimal::solve allocates nothing, fixed and dynamic N, with friction") {
  check<3>(3);
  check<Eigen::Dynamic>(3);
  check<Eigen::Dynamic>(12);
}
