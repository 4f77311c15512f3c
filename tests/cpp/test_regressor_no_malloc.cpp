// The regressor calls allocate nothing once RegressorData is built, for fixed and dynamic N (no_malloc.hpp: the
// allocation guard, with a throwing eigen_assert so that the check also works under NDEBUG).
#include "no_malloc.hpp"

#include <catch2/catch.hpp>
#include <nrplanar/regressor.hpp>

namespace {
template <typename Model, typename RData, typename Vec>
void run_all(const Model& model, RData& rd, const Vec& q, const Vec& qd, const Vec& qdd) {
  NoMalloc guard;
  REQUIRE_NOTHROW(nrplanar::regressor(model, rd, q, qd, qdd));
  REQUIRE_NOTHROW(nrplanar::base_regressor(model, rd, q, qd, qdd));
  REQUIRE_NOTHROW(nrplanar::standard_parameters(model, rd));
  REQUIRE_NOTHROW(nrplanar::base_parameters(model, rd));
  REQUIRE_NOTHROW(nrplanar::base_regressor(model, rd, q, 2 * qd, qdd - qd));  // expressions as arguments
}
}  // namespace

TEST_CASE("the guard works: a dynamic vector cannot be built while it is alive") {
  NoMalloc guard;
  CHECK_THROWS(Eigen::VectorXd(100));
}

TEST_CASE("no allocation in the regressor calls, fixed N, full friction (the largest layout)") {
  using Vec = Eigen::Matrix<double, 7, 1>;
  using Mat = Eigen::Matrix<double, 7, 7>;
  const Mat B = Mat::Constant(0.05) + Mat::Identity() * 0.2;
  const nrplanar::Model<double, 7> model(Vec::Constant(0.8), Vec::Constant(0.3), Vec::Constant(1.2),
                                         Vec::Constant(0.05), B, 0.5, 9.81);
  nrplanar::RegressorData<double, 7> rd(model);
  REQUIRE(rd.friction == nrplanar::Friction::full);
  const Vec q = Vec::LinSpaced(7, -1, 1), qd = Vec::LinSpaced(7, 0.5, -0.5), qdd = Vec::LinSpaced(7, 1, 2);
  run_all(model, rd, q, qd, qdd);
}

TEST_CASE("no allocation in the regressor calls, dynamic N") {
  for (int n : {1, 7, 40}) {
    const auto model = nrplanar::Modeld::uniform(n, 0.7, 1.1, 0.3, 0.4, 9.81);
    nrplanar::RegressorData<double> rd(model);
    const Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(n, -1, 1), qd = Eigen::VectorXd::LinSpaced(n, 0.5, -0.5),
                          qdd = Eigen::VectorXd::LinSpaced(n, 1, 2);
    INFO("n = " << n);
    NoMalloc guard;
    REQUIRE_NOTHROW(nrplanar::regressor(model, rd, q, qd, qdd));
    REQUIRE_NOTHROW(nrplanar::base_regressor(model, rd, q, qd, qdd));
    REQUIRE_NOTHROW(nrplanar::standard_parameters(model, rd));
    REQUIRE_NOTHROW(nrplanar::base_parameters(model, rd));
    REQUIRE_NOTHROW(nrplanar::base_regressor(model, rd, q, 2 * qd, qdd - qd));
  }
}
