// The structure of the friction matrix: found at construction, and rnea, nonlinear_effects and aba give B qd
// for none, diagonal and full B alike.
#include <catch2/catch.hpp>

#include <nrplanar/nrplanar.hpp>

#include "harness.hpp"

using nrplanar::Friction;
using nrplanar::Modeld;

TEST_CASE("the friction structure is found from B") {
  std::mt19937 rng(31);
  const Modeld full = harness::random_model(4, rng);
  CHECK(full.friction() == Friction::full);
  CHECK(Modeld::uniform(4).friction() == Friction::none);
  CHECK(Modeld::uniform(4, 1.0, 1.0, 0.3).friction() == Friction::diagonal);
  CHECK(full.cast<float>().friction() == Friction::full);
}

TEST_CASE("B qd enters rnea, nonlinear_effects and aba the same for every structure") {
  std::mt19937 rng(32);
  const Modeld base = harness::random_model(5, rng);
  Eigen::MatrixXd diagonal = Eigen::VectorXd::LinSpaced(5, 0.1, 0.5).asDiagonal();
  for (const Eigen::MatrixXd& B : {Eigen::MatrixXd(Eigen::MatrixXd::Zero(5, 5)), diagonal, base.B()}) {
    const Modeld model(base.L(), base.Lc(), base.m(), base.I(), B, base.m_load(), base.g0());
    const Modeld frictionless(base.L(), base.Lc(), base.m(), base.I(), Eigen::MatrixXd::Zero(5, 5), base.m_load(),
                              base.g0());
    nrplanar::Data<double> d(model), d0(frictionless);
    const Eigen::VectorXd q = harness::random_vector(5, rng), qd = harness::random_vector(5, rng),
                          qdd = harness::random_vector(5, rng);
    const Eigen::VectorXd tau = nrplanar::rnea(model, d, q, qd, qdd);
    const Eigen::VectorXd expected = nrplanar::rnea(frictionless, d0, q, qd, qdd) + B * qd;
    CHECK(harness::close_each(tau, expected, 1e-13));
    CHECK(harness::close_each(nrplanar::nonlinear_effects(model, d, q, qd),
                     Eigen::VectorXd(nrplanar::nonlinear_effects(frictionless, d0, q, qd) + B * qd), 1e-13));
    CHECK(harness::close_each(nrplanar::aba(model, d, q, qd, tau), qdd, 1e-10));
  }
}
