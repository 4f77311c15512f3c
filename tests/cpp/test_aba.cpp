// aba against rnea (its inverse), against the Cholesky solve of dynmodel's H, a closed-form pendulum,
// every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic), AutoDiff.
#include <catch2/catch.hpp>
#include <nrplanar/aba.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/rnea.hpp>
#include <nrplanar/scalar/op_counter.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("aba(q, qd, rnea(q, qd, qdd)) = qdd, n = 1..100") {
  std::mt19937 rng(31);
  for (int n : sizes) {
    for (int trial = 0; trial < 3; ++trial) {
      const Modeld model = random_model(n, rng);
      Data<double> data(model);
      const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
      const VecX tau = nrplanar::rnea(model, data, q, qd, qdd);
      INFO("n = " << n);
      // the round trip multiplies rounding by cond(H), which grows like n^4 for a chain
      CHECK(close(nrplanar::aba(model, data, q, qd, tau), qdd, n <= 10 ? 1e-11 : 1e-8,
                  n <= 10 ? "aba(rnea(qdd)) vs qdd, n <= 10" : "aba(rnea(qdd)) vs qdd, n > 10"));
    }
  }
}

TEST_CASE("aba equals the solve H^-1 (tau - h - B qd - g) with dynmodel's terms") {
  std::mt19937 rng(32);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), tau = uniform(n, -10, 10, rng);
    nrplanar::dynmodel(model, ref, q, qd);
    const VecX rhs = tau - ref.h - model.B() * qd - ref.g;
    const VecX qdd = ref.H.llt().solve(rhs);
    INFO("n = " << n);
    const VecX a = nrplanar::aba(model, data, q, qd, tau);
    // backward error: the residual of H qdd = rhs, relative to the size of the terms
    CHECK(close(VecX(ref.H * a), rhs, 1e-11, "aba residual |H qdd - rhs| / |rhs|", 1e-3));
    CHECK(close(a, qdd, n <= 10 ? 1e-10 : 1e-6, n <= 10 ? "aba vs Cholesky solve, n <= 10" : "aba vs Cholesky solve, n > 10"));
  }
}

TEST_CASE("aba of one link is the pendulum equation") {
  const Modeld model(Eigen::Matrix<double, 1, 1>(0.7), Eigen::Matrix<double, 1, 1>(0.3),
                     Eigen::Matrix<double, 1, 1>(2.0), Eigen::Matrix<double, 1, 1>(0.05),
                     Eigen::Matrix<double, 1, 1>(0.4), 0.5, 9.81);
  Data<double> data(model);
  const double q = -0.4, qd = 1.3, tau = 0.8;
  const double J = 0.05 + 2.0 * 0.3 * 0.3 + 0.5 * 0.7 * 0.7;
  const double expected = (tau - 0.4 * qd - 9.81 * (2.0 * 0.3 + 0.5 * 0.7) * std::cos(q)) / J;
  const auto v = [](double x) { return Eigen::Matrix<double, 1, 1>(x); };
  CHECK(nrplanar::aba(model, data, v(q), v(qd), v(tau))(0) == Approx(expected).epsilon(1e-14));
}

TEMPLATE_LIST_TEST_CASE("aba in every Scalar and N: rnea of its result gives tau back within tol (backward error), "
                        "float within tol of double, fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(33);
  for (int n : case_sizes<N>({1, 3, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng)),
               tau = rounded<S>(uniform(n, -5, 5, rng));
    const VecX qdd = nrplanar::aba(smodel, s, V(q.cast<S>()), V(qd.cast<S>()),
        V(tau.cast<S>())).template cast<double>();
    const VecX dyn = nrplanar::aba(model, data, q, qd, tau);
    // the backward error, on the scale of the terms of tau = H qdd + h + B qd + g (dynmodel's)
    nrplanar::dynmodel(model, ref, q, qd);
    const double scale = terms(model, ref, qd, qdd);
    INFO("n = " << n);
    CHECK(close(VecX(ref.H * qdd + ref.h + model.B() * qd + ref.g), tau, tol<S>(n),
                std::string("aba backward error vs dynmodel ") + scalar_name<S>(), scale));
    check_bits<S, N>(qdd, dyn);
    if constexpr (std::is_same_v<S, float>) CHECK(close(qdd, dyn, tol<S>(n), "aba float vs double"));
  }
}

TEST_CASE("aba with AutoDiff: d qdd / d tau_j is column j of H^-1") {
  std::mt19937 rng(34);
  for (int n : {1, 3, 10}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3, 3, rng), qd = uniform(n, -2, 2, rng), tau = uniform(n, -5, 5, rng);
    const VecX qdd = nrplanar::aba(model, data, q, qd, tau);
    nrplanar::dynmodel(model, ref, q, qd);
    const MatX Hinv = ref.H.inverse();
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    for (int j = 0; j < n; ++j) {
      const auto& aq = nrplanar::aba(amodel, adata, constant(q), constant(qd), along(tau, VecX::Unit(n, j)));
      CHECK(close(values(aq), qdd, 1e-15, "aba AutoDiff value"));
      CHECK(close(derivatives(aq), MatX(Hinv.col(j)), 1e-10, "aba AutoDiff d/dtau vs inverse of dynmodel H"));
    }
  }
}

TEST_CASE("aba rejects arguments of the wrong size") {
  const Modeld model = Modeld::uniform(3);
  Data<double> data(model);
  const VecX ok = VecX::Zero(3), bad = VecX::Zero(2);
  CHECK_THROWS_AS(nrplanar::aba(model, data, bad, ok, ok), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::aba(model, data, ok, bad, ok), std::invalid_argument);
  CHECK_THROWS_AS(nrplanar::aba(model, data, ok, ok, bad), std::invalid_argument);
}

TEST_CASE("aba is O(n): at most 101 flops and one sin and cos per joint besides B qd") {
  using C = nrplanar::OpCounter;
  const auto flops = [](int n) {
    const auto model = Modeld::uniform(n, 0.9, 1.3, 0.2, 0.4).cast<C>();
    Data<C> data(model);
    const Eigen::Matrix<C, Eigen::Dynamic, 1> q = VecX::LinSpaced(n, -1, 1).cast<C>();
    nrplanar::OpCounts::reset();
    nrplanar::aba(model, data, q, q, q);
    const nrplanar::OpCounts all = nrplanar::OpCounts::snapshot();
    CHECK(all.sin == std::uint64_t(n));
    CHECK(all.cos == std::uint64_t(n));
    return double(all.flops()) - 2.0 * n;  // tau - B qd with the diagonal B of uniform(): n mul, n add
  };
  const double f10 = flops(10), f20 = flops(20), f40 = flops(40);
  CHECK((f20 - f10) / 10 <= 101);
  CHECK(f40 - f20 == Approx(2 * (f20 - f10)));  // linear in n
}
