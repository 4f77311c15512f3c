// No heap allocation in kinmodel and dynmodel once Data exists, for fixed and dynamic N.
#include "no_malloc.hpp"  // first: before any Eigen include

#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>

TEST_CASE("the guard catches an allocation") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("kinmodel and dynmodel allocate nothing, fixed N") {
  const auto model = nrplanar::Model<double, 6>::uniform(6, 0.5, 2.0, 0.1, 0.5);
  nrplanar::Data<double, 6> data(model);
  const Eigen::Matrix<double, 6, 1> q = Eigen::Matrix<double, 6, 1>::LinSpaced(0.1, 0.6), qd = -q;
  NoMalloc guard;
  REQUIRE_NOTHROW(nrplanar::kinmodel(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::dynmodel(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::dynmodel(model, data, q.head<6>(), 2.0 * qd));  // expressions too
}

TEST_CASE("kinmodel and dynmodel allocate nothing after Data, dynamic N") {
  for (int n : {1, 7, 40}) {
    const auto model = nrplanar::Modeld::uniform(n, 0.5, 2.0, 0.1, 0.5);
    nrplanar::Data<double> data(model);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, 0.1, 0.6), qd = -q;
    NoMalloc guard;
    REQUIRE_NOTHROW(nrplanar::kinmodel(model, data, q, qd));
    REQUIRE_NOTHROW(nrplanar::dynmodel(model, data, q, qd));
    REQUIRE_NOTHROW(nrplanar::dynmodel(model, data, q.segment(0, n), 2.0 * qd));
  }
}
