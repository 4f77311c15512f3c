// aba refuses an arm whose inertia matrix is singular, instead of returning NaN.
#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>

TEST_CASE("aba names the joint that carries no inertia") {
  // link 2 has no mass off its axis and no inertia: joint 2 moves nothing, H is singular everywhere
  const nrplanar::Modeld arm(Eigen::Vector2d(1, 1), Eigen::Vector2d(0.5, 0.0), Eigen::Vector2d(1, 3),
                             Eigen::Vector2d(0.1, 0));
  nrplanar::Data<double> data(arm);
  const Eigen::Vector2d q(0.3, 0.2), zero = Eigen::Vector2d::Zero();
  nrplanar::crba(arm, data, q);
  CHECK(data.H.determinant() == Approx(0).margin(1e-12));
  CHECK_THROWS_WITH(nrplanar::aba(arm, data, q, zero, Eigen::Vector2d(1, 1)),
                    Catch::Contains("joint 2 carries no inertia"));
  // with a moment of inertia the same arm is fine, and aba inverts rnea
  const nrplanar::Modeld ok(arm.L(), arm.Lc(), arm.m(), Eigen::Vector2d(0.1, 0.01));
  nrplanar::Data<double> d2(ok);
  const Eigen::Vector2d qdd(0.7, -1.1);
  const Eigen::Vector2d tau = nrplanar::rnea(ok, d2, q, zero, qdd);
  CHECK((nrplanar::aba(ok, d2, q, zero, tau) - qdd).norm() < 1e-12);
}
