// No heap allocation at call time in the controllers, criteria and tasks once they are built, fixed and dynamic N.
// EIGEN_RUNTIME_NO_MALLOC reports through eigen_assert, which NDEBUG silences; a throwing eigen_assert keeps the
// check alive in optimised builds. Both must come before any Eigen include.
#define EIGEN_RUNTIME_NO_MALLOC
#include <stdexcept>
#define eigen_assert(x)                       \
  do {                                        \
    if (!(x)) throw std::runtime_error(#x);   \
  } while (0)

#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/control.hpp>
#include <nrplanar/criteria.hpp>
#include <nrplanar/task.hpp>

using namespace nrplanar;

namespace {
struct NoMalloc {
  NoMalloc() { Eigen::internal::set_is_malloc_allowed(false); }
  ~NoMalloc() { Eigen::internal::set_is_malloc_allowed(true); }
};

template <int N>
void check_all(int n) {
  using Vector = Eigen::Matrix<double, N, 1>;
  const auto model = Model<double, N>::uniform(n, 0.5, 2.0, 0.1, 0.3);
  const Vector q = Vector::LinSpaced(n, 0.2, 0.7), qd = Vector::LinSpaced(n, -0.5, 0.4);
  Vector tau = Vector::Zero(n), grad = Vector::Zero(n);
  TaskReference<double> ref;
  ref.x << 0.5, 0.8;
  ref.xd << 0.1, -0.2;
  ref.xdd << 0.3, 0.1;

  NullSpaceTerm<double, N> ns;
  ns.damping = 2.0;
  ns.gain = 0.5;
  ns.gradient = gradient_of(Manipulability<double, N>(model));
  PdGravityControl<double, N> pd(model, q, 10.0, 2.0);
  ComputedTorqueControl<double, N> ct(model, q, 10.0, 2.0);
  PseudoinverseControl<double, N> pinv(model, TaskGains<double>(100, 20), ns);
  DampedLeastSquaresControl<double, N> dls(model, TaskGains<double>(100, 20), 0.05, 0.1, ns);
  OperationalSpaceControl<double, N> osc(model, TaskGains<double>(100, 20), ns);
  MinimumTorqueControl<double, N> mt(model, TaskGains<double>(100, 20), 1.0);
  ClikControl<double, N> clik(model, 10.0, ns);
  Manipulability<double, N> man(model);
  ConditionNumber<double, N> cond(model);
  DynamicManipulability<double, N> dyn(model);
  JointLimitDistance<double, N> lim(Vector::Constant(n, -2.0), Vector::Constant(n, 2.0));
  Eigen::Matrix<double, 2, Eigen::Dynamic> P(2, 4);
  P << 0.0, 0.5, 1.0, 1.2, 0.0, 0.4, 0.1, 0.6;
  const SplinePathTask<double> path(P, 0.3, 0.5);
  const LineTask<double> line(Eigen::Vector2d(0, 0), Eigen::Vector2d(1, 1), 2.0);
  const CircleTask<double> circle(Eigen::Vector2d(0, 0), 0.5, 1.0);
  const PointTask<double> point(Eigen::Vector2d(1, 0));

  NoMalloc guard;
  REQUIRE_NOTHROW(pd.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(ct.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(pinv.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(dls.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(osc.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(mt.compute(0.0, q, qd, ref, tau));
  REQUIRE_NOTHROW(clik.compute(0.0, q, ref, tau));
  REQUIRE_NOTHROW(man.gradient(q, grad));
  REQUIRE_NOTHROW(cond.gradient(q, grad));
  REQUIRE_NOTHROW(dyn.gradient(q, grad));
  REQUIRE_NOTHROW(lim.gradient(q, grad));
  for (double t : {0.0, 0.3, 1.0, 2.5, 10.0}) {
    REQUIRE_NOTHROW(path(t, ref));
    REQUIRE_NOTHROW(line(t, ref));
    REQUIRE_NOTHROW(circle(t, ref));
    REQUIRE_NOTHROW(point(t, ref));
  }
  CHECK(tau.allFinite());
}
}  // namespace

TEST_CASE("the guard catches an allocation") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("controllers, criteria and tasks allocate nothing at call time, fixed N") { check_all<5>(5); }

TEST_CASE("controllers, criteria and tasks allocate nothing at call time, dynamic N") {
  for (int n : {3, 12}) check_all<Eigen::Dynamic>(n);
}
