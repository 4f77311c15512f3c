// forward_dynamics (Cholesky of H) against aba, against rnea (its inverse), against Eigen's LLT of dynmodel's H,
// every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic), AutoDiff, and the error on an inertia
// matrix that is not positive definite.
#include <catch2/catch.hpp>
#include <nrplanar/aba.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/forward_dynamics.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("forward_dynamics inverts rnea, matches aba and Eigen's LLT solve, n = 1..100") {
  std::mt19937 rng(41);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    const VecX tau = nrplanar::rnea(model, data, q, qd, qdd);
    INFO("n = " << n);
    const std::string big = n <= 10 ? ", n <= 10" : ", n > 10";
    const VecX fd = nrplanar::forward_dynamics(model, data, q, qd, tau);
    CHECK(close(fd, qdd, n <= 10 ? 1e-11 : 1e-7, "forward_dynamics(rnea(qdd)) vs qdd" + big));
    CHECK(close(MatX(data.Hchol.triangularView<Eigen::Lower>()) * MatX(data.Hchol.triangularView<Eigen::Lower>()).transpose(),
                MatX(data.H), 1e-14, "Hchol Hchol^T vs H"));
    CHECK(close(fd, VecX(nrplanar::aba(model, data, q, qd, tau)), n <= 10 ? 1e-11 : 1e-7, "forward_dynamics vs aba" + big));
    nrplanar::dynmodel(model, ref, q, qd);
    const VecX qdd_ref = ref.H.llt().solve(tau - ref.h - model.B() * qd - ref.g);
    CHECK(close(fd, qdd_ref, n <= 10 ? 1e-10 : 1e-6, "forward_dynamics vs Eigen LLT of dynmodel" + big));
  }
}

TEMPLATE_LIST_TEST_CASE("forward_dynamics in every Scalar and N: dynmodel's tau of its result within tol of tau "
                        "(backward error), float within tol of double, fixed N is dynamic N bit for bit", "[cases]",
                        Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(42);
  for (int n : case_sizes<N>({1, 3, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng)),
               tau = rounded<S>(uniform(n, -5, 5, rng));
    const VecX qdd =
        nrplanar::forward_dynamics(smodel, s, V(q.cast<S>()), V(qd.cast<S>()),
            V(tau.cast<S>())).template cast<double>();
    const VecX dyn = nrplanar::forward_dynamics(model, data, q, qd, tau);
    // the backward error, on the scale of the terms of tau = H qdd + h + B qd + g (dynmodel's)
    nrplanar::dynmodel(model, ref, q, qd);
    const double scale = terms(model, ref, qd, qdd);
    INFO("n = " << n);
    CHECK(close(VecX(ref.H * qdd + ref.h + model.B() * qd + ref.g), tau, tol<S>(n),
                std::string("forward_dynamics backward error vs dynmodel ") + scalar_name<S>(), scale));
    check_bits<S, N>(qdd, dyn);
    // the forward error of the Cholesky solve grows with cond(H) (that of aba, measured, with n only)
    if constexpr (std::is_same_v<S, float>)
      CHECK(close(qdd, dyn, tol<S>(cond(MatX(ref.H))), "forward_dynamics float vs double"));
  }
}

TEST_CASE("forward_dynamics with AutoDiff agrees with aba") {
  std::mt19937 rng(43);
  for (int n : {1, 3, 10}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    const VecX q = uniform(n, -3, 3, rng), qd = uniform(n, -2, 2, rng), tau = uniform(n, -5, 5, rng);
    const VecX qdd = nrplanar::forward_dynamics(model, data, q, qd, tau);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel), bdata(amodel);
    const VecX dir = uniform(n, -1, 1, rng);
    const auto& fd = nrplanar::forward_dynamics(amodel, adata, along(q, dir), constant(qd), constant(tau));
    const auto& ab = nrplanar::aba(amodel, bdata, along(q, dir), constant(qd), constant(tau));
    // double takes the vectorised sin and cos of sincos.hpp (within 2 ulp of libm), AutoDiff libm's; the solve with
    // H (cond up to ~1e3 here) amplifies that difference
    CHECK(close(values(fd), qdd, 1e-13, "forward_dynamics AutoDiff value"));
    CHECK(close(derivatives(fd), derivatives(ab), 1e-10, "forward_dynamics vs aba, AutoDiff d/dq"));
  }
}

TEST_CASE("forward_dynamics refuses an inertia matrix that is not positive definite") {
  // a massless, inertia-free last link makes H singular
  const Modeld model(Eigen::Vector2d(1, 1), Eigen::Vector2d(0.5, 0.5), Eigen::Vector2d(1, 0), Eigen::Vector2d(0.1, 0));
  Data<double> data(model);
  CHECK_THROWS_AS(nrplanar::forward_dynamics(model, data, Eigen::Vector2d(0.1, 0.2), Eigen::Vector2d::Zero(),
                                             Eigen::Vector2d::Zero()),
                  std::invalid_argument);
}
