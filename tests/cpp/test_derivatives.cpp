// rnea_derivatives and aba_derivatives against AutoDiff of rnea/aba and central finite differences of the paper's
// dynmodel route and of forward_dynamics, every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic).
#include <catch2/catch.hpp>
#include <nrplanar/crba.hpp>
#include <nrplanar/derivatives.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/forward_dynamics.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

namespace {
/// tau = H qdd + h + B qd + g by the paper's route, for the finite differences.
VecX tau_dynmodel(const Modeld& model, Data<double>& ref, const VecX& q, const VecX& qd, const VecX& qdd) {
  nrplanar::dynmodel(model, ref, q, qd);
  return ref.H * qdd + ref.h + model.B() * qd + ref.g;
}
}  // namespace

TEST_CASE("rnea_derivatives against AutoDiff of rnea and central differences of dynmodel, n = 1..100") {
  std::mt19937 rng(81);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng);
    const MatX dq = nrplanar::rnea_derivatives(model, data, q, qd, qdd);
    const MatX dqd = data.dtau_dqd;
    INFO("n = " << n);
    CHECK(close(VecX(data.tau), tau_dynmodel(model, ref, q, qd, qdd), 1e-11, "rnea_derivatives tau vs dynmodel"));

    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    MatX ad_q(n, n), ad_qd(n, n);
    for (int j = 0; j < n; ++j) {
      ad_q.col(j) = derivatives(nrplanar::rnea(amodel, adata, along(q, VecX::Unit(n, j)), constant(qd), constant(qdd)));
      ad_qd.col(j) = derivatives(nrplanar::rnea(amodel, adata, constant(q), along(qd, VecX::Unit(n, j)), constant(qdd)));
    }
    CHECK(close(dq, ad_q, 1e-11, "dtau_dq vs AutoDiff"));
    CHECK(close(dqd, ad_qd, 1e-11, "dtau_dqd vs AutoDiff"));

    if (n <= 30) {  // dynmodel is O(n^3), so its central differences stop at 30 joints
      const double e = 1e-6;
      MatX fd_q(n, n), fd_qd(n, n);
      for (int j = 0; j < n; ++j) {
        const VecX d = e * VecX::Unit(n, j);
        fd_q.col(j) = (tau_dynmodel(model, ref, q + d, qd, qdd) - tau_dynmodel(model, ref, q - d, qd, qdd)) / (2 * e);
        fd_qd.col(j) = (tau_dynmodel(model, ref, q, qd + d, qdd) - tau_dynmodel(model, ref, q, qd - d, qdd)) / (2 * e);
      }
      CHECK(close(dq, fd_q, 1e-7, "dtau_dq vs central differences of dynmodel"));
      CHECK(close(dqd, fd_qd, 1e-7, "dtau_dqd vs central differences of dynmodel"));
    }
  }
}

TEST_CASE("aba_derivatives against AutoDiff of aba and central differences of forward_dynamics, n = 1..100") {
  std::mt19937 rng(82);
  for (int n : sizes) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), fd(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), tau = uniform(n, -5, 5, rng);
    const MatX dq = nrplanar::aba_derivatives(model, data, q, qd, tau);
    const MatX dqd = data.dqdd_dqd, dtau = data.Minv;
    INFO("n = " << n);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    MatX ad_q(n, n), ad_qd(n, n), ad_tau(n, n);
    for (int j = 0; j < n; ++j) {
      ad_q.col(j) = derivatives(nrplanar::aba(amodel, adata, along(q, VecX::Unit(n, j)), constant(qd), constant(tau)));
      ad_qd.col(j) = derivatives(nrplanar::aba(amodel, adata, constant(q), along(qd, VecX::Unit(n, j)), constant(tau)));
      ad_tau.col(j) = derivatives(nrplanar::aba(amodel, adata, constant(q), constant(qd), along(tau, VecX::Unit(n, j))));
    }
    // H^-1 amplifies rounding by cond(H), which grows quickly with n for a chain
    const double tol = n <= 10 ? 1e-11 : 1e-8;
    const std::string big = n <= 10 ? ", n <= 10" : ", n > 10";
    CHECK(close(dq, ad_q, tol, "dqdd_dq vs AutoDiff" + big));
    CHECK(close(dqd, ad_qd, tol, "dqdd_dqd vs AutoDiff" + big));
    CHECK(close(dtau, ad_tau, tol, "dqdd_dtau vs AutoDiff" + big));

    if (n <= 30) {
      const double e = 1e-6;
      MatX fd_q(n, n), fd_qd(n, n), fd_tau(n, n);
      for (int j = 0; j < n; ++j) {
        const VecX d = e * VecX::Unit(n, j);
        const auto f = [&](const VecX& a, const VecX& b, const VecX& c) {
          return VecX(nrplanar::forward_dynamics(model, fd, a, b, c));
        };
        fd_q.col(j) = (f(q + d, qd, tau) - f(q - d, qd, tau)) / (2 * e);
        fd_qd.col(j) = (f(q, qd + d, tau) - f(q, qd - d, tau)) / (2 * e);
        fd_tau.col(j) = (f(q, qd, tau + d) - f(q, qd, tau - d)) / (2 * e);
      }
      const double ftol = n <= 10 ? 1e-6 : 1e-4;
      CHECK(close(dq, fd_q, ftol, "dqdd_dq vs central differences of forward_dynamics" + big));
      CHECK(close(dqd, fd_qd, ftol, "dqdd_dqd vs central differences of forward_dynamics" + big));
      CHECK(close(dtau, fd_tau, ftol, "dqdd_dtau vs central differences of forward_dynamics" + big));
    }
  }
}

TEMPLATE_LIST_TEST_CASE("rnea_derivatives and aba_derivatives in every Scalar and N: within tol of AutoDiff through "
                        "double rnea and aba, fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(83);
  for (int n : case_sizes<N>({1, 3, 4, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng)),
               a = rounded<S>(uniform(n, -5, 5, rng));
    const V sq = q.cast<S>(), sqd = qd.cast<S>(), sa = a.cast<S>();
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    MatX tq(n, n), tqd(n, n), aq(n, n), aqd(n, n), atau(n, n);
    for (int j = 0; j < n; ++j) {
      const VecX e = VecX::Unit(n, j);
      tq.col(j) = derivatives(nrplanar::rnea(amodel, adata, along(q, e), constant(qd), constant(a)));
      tqd.col(j) = derivatives(nrplanar::rnea(amodel, adata, constant(q), along(qd, e), constant(a)));
      aq.col(j) = derivatives(nrplanar::aba(amodel, adata, along(q, e), constant(qd), constant(a)));
      aqd.col(j) = derivatives(nrplanar::aba(amodel, adata, constant(q), along(qd, e), constant(a)));
      atau.col(j) = derivatives(nrplanar::aba(amodel, adata, constant(q), constant(qd), along(a, e)));
    }
    INFO("n = " << n);
    const MatX dq = nrplanar::rnea_derivatives(model, data, q, qd, a);
    check_case<S, N>("dtau_dq vs AutoDiff", MatX(nrplanar::rnea_derivatives(smodel, s, sq, sqd,
        sa).template cast<double>()),
                     dq, tq, n);
    check_case<S, N>("dtau_dqd vs AutoDiff", MatX(s.dtau_dqd.template cast<double>()), data.dtau_dqd, tqd, n);
    // the derivatives of qdd pass through H^-1: in float, compared forward, their rounding grows with cond(H)
    // instead of n; the backward identities H dqdd/dq = -dtau/dq at qdd, H dqdd/dqd = -dtau/dqd, H Minv = 1 do not
    const MatX dqq = nrplanar::aba_derivatives(model, data, q, qd, a);
    const MatX sdq = nrplanar::aba_derivatives(smodel, s, sq, sqd, sa).template cast<double>();
    const MatX sdqd = s.dqdd_dqd.template cast<double>(), sMinv = s.Minv.template cast<double>();
    const VecX qdd = nrplanar::aba(model, data, q, qd, a);
    Data<double> at(model);
    nrplanar::rnea_derivatives(model, at, q, qd, qdd);
    const MatX H = nrplanar::crba(model, at, q);
    const double growth = std::is_same_v<S, double> ? n : cond(H);
    check_case<S, N>("dqdd_dq vs AutoDiff", sdq, dqq, aq, growth);
    check_case<S, N>("dqdd_dqd vs AutoDiff", sdqd, data.dqdd_dqd, aqd, growth);
    check_case<S, N>("Minv vs AutoDiff d qdd / d tau", sMinv, data.Minv, atau, growth);
    const auto backward = [&](const char* what, const MatX& x, const MatX& rhs) {
      CHECK(close(MatX(H * x), rhs, tol<S>(n), std::string(what) + " " + scalar_name<S>(),
                  H.cwiseAbs().maxCoeff() * x.cwiseAbs().maxCoeff() + rhs.cwiseAbs().maxCoeff()));
    };
    backward("H dqdd_dq vs -dtau_dq at qdd", sdq, MatX(-at.dtau_dq));
    backward("H dqdd_dqd vs -dtau_dqd at qdd", sdqd, MatX(-at.dtau_dqd));
    backward("H Minv vs 1", sMinv, MatX::Identity(n, n));
  }
}
