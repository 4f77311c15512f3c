// rnea, nonlinear_effects and gravity against the paper's Lagrangian route (dynmodel), the closed-form pendulum,
// every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic), AutoDiff.
#include <catch2/catch.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/rnea.hpp>
#include <nrplanar/scalar/op_counter.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("rnea equals H qdd + h + B qd + g of dynmodel, n = 1..100") {
  std::mt19937 rng(1);
  for (int n : sizes) {
    for (int trial = 0; trial < 3; ++trial) {
      const Modeld model = random_model(n, rng);
      Data<double> data(model), ref(model);
      const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
      nrplanar::dynmodel(model, ref, q, qd);
      const VecX tau = ref.H * qdd + ref.h + model.B() * qd + ref.g;
      INFO("n = " << n);
      CHECK(close(nrplanar::rnea(model, data, q, qd, qdd), tau, 1e-11, "rnea vs dynmodel"));
      CHECK(close(nrplanar::nonlinear_effects(model, data, q, qd), VecX(ref.h + model.B() * qd + ref.g), 1e-11,
                  "nonlinear_effects vs dynmodel"));
      CHECK(close(nrplanar::gravity(model, data, q), VecX(ref.g), 1e-11, "gravity vs dynmodel", 1e-12));
    }
  }
}

TEST_CASE("nonlinear_effects = rnea(q, qd, 0) and gravity = rnea(q, 0, 0)") {
  std::mt19937 rng(2);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), zero = VecX::Zero(n);
    const VecX tau0 = nrplanar::rnea(model, data, q, qd, zero);
    CHECK(close(nrplanar::nonlinear_effects(model, data, q, qd), tau0, 1e-15, "nle vs rnea(qdd=0)"));
    const VecX g0 = nrplanar::rnea(model, data, q, zero, zero);
    CHECK(close(nrplanar::gravity(model, data, q), g0, 1e-15, "gravity vs rnea(0,0)", 1e-12));
  }
}

TEST_CASE("rnea of one link is the pendulum equation") {
  const Modeld model(Eigen::Matrix<double, 1, 1>(0.7), Eigen::Matrix<double, 1, 1>(0.3),
                     Eigen::Matrix<double, 1, 1>(2.0), Eigen::Matrix<double, 1, 1>(0.05),
                     Eigen::Matrix<double, 1, 1>(0.4), 0.5, 9.81);
  Data<double> data(model);
  const double q = 0.4, qd = -1.3, qdd = 2.1;
  const double J = 0.05 + 2.0 * 0.3 * 0.3 + 0.5 * 0.7 * 0.7;
  const double expected = J * qdd + 0.4 * qd + 9.81 * (2.0 * 0.3 + 0.5 * 0.7) * std::cos(q);
  const auto v = [](double x) { return Eigen::Matrix<double, 1, 1>(x); };
  CHECK(nrplanar::rnea(model, data, v(q), v(qd), v(qdd))(0) == Approx(expected).epsilon(1e-14));
}

TEMPLATE_LIST_TEST_CASE("rnea, nonlinear_effects and gravity in every Scalar and N: within tol of dynmodel, "
                        "fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(3);
  for (int n : case_sizes<N>({1, 3, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng)),
               qdd = rounded<S>(uniform(n, -5, 5, rng));
    const V sq = q.cast<S>(), sqd = qd.cast<S>(), sqdd = qdd.cast<S>();
    nrplanar::dynmodel(model, ref, q, qd);
    const double scale = terms(model, ref, qd, qdd);
    INFO("n = " << n);
    check_case<S, N>("rnea vs dynmodel", VecX(nrplanar::rnea(smodel, s, sq, sqd, sqdd).template cast<double>()),
                     nrplanar::rnea(model, data, q, qd, qdd), VecX(ref.H * qdd + ref.h + model.B() * qd + ref.g), n,
                     scale);
    check_case<S, N>("nonlinear_effects vs dynmodel",
                     VecX(nrplanar::nonlinear_effects(smodel, s, sq, sqd).template cast<double>()),
                     nrplanar::nonlinear_effects(model, data, q, qd), VecX(ref.h + model.B() * qd + ref.g), n, scale);
    check_case<S, N>("gravity vs dynmodel", VecX(nrplanar::gravity(smodel, s, sq).template cast<double>()),
                     nrplanar::gravity(model, data, q), VecX(ref.g), n, scale);
  }
}

TEST_CASE("rnea with AutoDiff: its qdd-derivative is a column of H") {
  std::mt19937 rng(4);
  for (int n : {1, 3, 10}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3, 3, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    const VecX tau = nrplanar::rnea(model, data, q, qd, qdd);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    nrplanar::dynmodel(model, ref, q, qd);
    for (int j = 0; j < n; ++j) {
      const auto& atau = nrplanar::rnea(amodel, adata, constant(q), constant(qd), along(qdd, VecX::Unit(n, j)));
      CHECK(close(values(atau), tau, 1e-15, "rnea AutoDiff value"));
      CHECK(close(derivatives(atau), MatX(ref.H.col(j)), 1e-11, "rnea AutoDiff d/dqdd vs dynmodel H"));
    }
  }
}

TEST_CASE("rnea rejects arguments of the wrong size") {
  const Modeld model = Modeld::uniform(3);
  Data<double> data(model);
  const VecX ok = VecX::Zero(3), bad = VecX::Zero(4);
  CHECK_THROWS_AS(nrplanar::rnea(model, data, bad, ok, ok), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::rnea(model, data, ok, bad, ok), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::rnea(model, data, ok, ok, bad), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::gravity(model, data, bad), std::invalid_argument);
  Data<double> other(Modeld::uniform(4));
  CHECK_THROWS_AS(nrplanar::rnea(model, other, ok, ok, ok), std::invalid_argument);
}

TEST_CASE("rnea is O(n): at most 53 flops and one sin and cos per joint besides B qd") {
  using C = nrplanar::OpCounter;
  const auto flops = [](int n) {
    const auto model = Modeld::uniform(n, 0.9, 1.3, 0.2, 0.4).cast<C>();
    Data<C> data(model);
    const Eigen::Matrix<C, Eigen::Dynamic, 1> q = VecX::LinSpaced(n, -1, 1).cast<C>();
    nrplanar::OpCounts::reset();
    nrplanar::rnea(model, data, q, q, q);
    const nrplanar::OpCounts all = nrplanar::OpCounts::snapshot();
    CHECK(all.sin == std::uint64_t(n));
    CHECK(all.cos == std::uint64_t(n));
    return double(all.flops()) - 2.0 * n;  // B qd with the diagonal B of uniform(): n mul, n add
  };
  const double f10 = flops(10), f20 = flops(20), f40 = flops(40);
  CHECK((f20 - f10) / 10 <= 53);
  CHECK(f40 - f20 == Approx(2 * (f20 - f10)));  // linear in n
}
