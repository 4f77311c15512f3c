// Every recursive algorithm runs without a heap allocation once Data is built, for fixed and dynamic N.
#include "no_malloc.hpp"  // first: before any Eigen include

#include <catch2/catch.hpp>
#include <nrplanar/nrplanar.hpp>

namespace {
template <typename Model, typename Data, typename Vec>
void run_all(const Model& model, Data& data, const Vec& q, const Vec& qd, const Vec& qdd) {
  NoMalloc guard;
  REQUIRE_NOTHROW(nrplanar::rnea(model, data, q, qd, qdd));
  REQUIRE_NOTHROW(nrplanar::nonlinear_effects(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::gravity(model, data, q));
  REQUIRE_NOTHROW(nrplanar::crba(model, data, q));
  REQUIRE_NOTHROW(nrplanar::aba(model, data, q, qd, data.tau));
  REQUIRE_NOTHROW(nrplanar::forward_dynamics(model, data, q, qd, data.tau));
  REQUIRE_NOTHROW(nrplanar::coriolis_matrix(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::fast_kinematics(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::kinetic_energy(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::potential_energy(model, data, q));
  REQUIRE_NOTHROW(nrplanar::energy(model, data, q, qd));
  REQUIRE_NOTHROW(nrplanar::center_of_mass(model, data, q));
  REQUIRE_NOTHROW(nrplanar::jacobian_com(model, data, q));
  REQUIRE_NOTHROW(nrplanar::rnea_derivatives(model, data, q, qd, qdd));
  REQUIRE_NOTHROW(nrplanar::aba_derivatives(model, data, q, qd, data.tau));
  // expressions as arguments must not allocate either
  REQUIRE_NOTHROW(nrplanar::rnea(model, data, q, 2 * qd, qdd - qd));
  REQUIRE_NOTHROW(nrplanar::aba(model, data, q.head(model.n()), qd, data.g + data.nle));
}
}  // namespace

TEST_CASE("the guard works: a dynamic vector cannot be built while it is alive") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("no allocation in the recursive algorithms, fixed N") {
  using Vec = Eigen::Matrix<double, 7, 1>;
  Vec B = Vec::Constant(0.2);
  const nrplanar::Model<double, 7> model(Vec::Constant(0.8), Vec::Constant(0.3), Vec::Constant(1.2),
                                         Vec::Constant(0.05), Eigen::Matrix<double, 7, 7>(B.asDiagonal()), 0.5, 9.81);
  nrplanar::Data<double, 7> data(model);
  const Vec q = Vec::LinSpaced(7, -1, 1), qd = Vec::LinSpaced(7, 0.5, -0.5), qdd = Vec::LinSpaced(7, 1, 2);
  run_all(model, data, q, qd, qdd);
}

TEST_CASE("no allocation in the recursive algorithms, dynamic N") {
  for (int n : {1, 7, 40}) {
    const auto model = nrplanar::Modeld::uniform(n, 0.7, 1.1, 0.3, 0.4, 9.81);
    nrplanar::Data<double> data(model);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1, 1), qd = Eigen::VectorXd::LinSpaced(n, 0.5, -0.5),
                          qdd = Eigen::VectorXd::LinSpaced(n, 1, 2);
    INFO("n = " << n);
    run_all(model, data, q, qd, qdd);
  }
}

TEST_CASE("no allocation in the O(n) algorithms on a linear Data (Storage::linear), dynamic N") {
  for (int n : {1, 7, 40}) {
    const auto model = nrplanar::Modeld::uniform(n, 0.7, 1.1, 0.3, 0.4, 9.81);
    nrplanar::Data<double> data(model, nrplanar::Storage::linear);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1, 1), qd = Eigen::VectorXd::LinSpaced(n, 0.5, -0.5),
                          qdd = Eigen::VectorXd::LinSpaced(n, 1, 2);
    INFO("n = " << n);
    NoMalloc guard;
    REQUIRE_NOTHROW(nrplanar::rnea(model, data, q, qd, qdd));
    REQUIRE_NOTHROW(nrplanar::nonlinear_effects(model, data, q, qd));
    REQUIRE_NOTHROW(nrplanar::aba(model, data, q, qd, data.tau));
    REQUIRE_NOTHROW(nrplanar::fast_kinematics(model, data, q, qd));
    REQUIRE_NOTHROW(nrplanar::energy(model, data, q, qd));
    REQUIRE_NOTHROW(nrplanar::jacobian_com(model, data, q));
  }
}
