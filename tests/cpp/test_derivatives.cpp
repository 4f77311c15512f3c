// rnea_derivatives and aba_derivatives against AutoDiff of rnea/aba and central finite differences of the paper's
// dynmodel route and of forward_dynamics, fixed N, float.
#include <catch2/catch.hpp>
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

template <int K>
void check_fixed(std::mt19937& rng) {
  const Modeld model = random_model(K, rng);
  const auto fmodel = fixed<K>(model);
  Data<double> data(model);
  auto fdata = std::make_unique<Data<double, K>>(fmodel);
  const VecX q = uniform(K, -3, 3, rng), qd = uniform(K, -2, 2, rng), a = uniform(K, -5, 5, rng);
  const Eigen::Matrix<double, K, 1> fq = q, fqd = qd, fa = a;
  INFO("N = " << K);
  CHECK(MatX(nrplanar::rnea_derivatives(fmodel, *fdata, fq, fqd, fa)) == nrplanar::rnea_derivatives(model, data, q, qd, a));
  CHECK(MatX(fdata->dtau_dqd) == data.dtau_dqd);
  CHECK(MatX(nrplanar::aba_derivatives(fmodel, *fdata, fq, fqd, fa)) == nrplanar::aba_derivatives(model, data, q, qd, a));
  CHECK(MatX(fdata->dqdd_dqd) == data.dqdd_dqd);
  CHECK(MatX(fdata->Minv) == data.Minv);
}

TEST_CASE("derivatives: fixed N gives the same numbers as dynamic N, float is close") {
  std::mt19937 rng(83);
  check_fixed<1>(rng);
  check_fixed<2>(rng);
  check_fixed<3>(rng);
  check_fixed<5>(rng);
  check_fixed<10>(rng);
  const Modeld model = random_model(4, rng);
  Data<double> data(model);
  const VecX q = uniform(4, -3, 3, rng), qd = uniform(4, -2, 2, rng), a = uniform(4, -5, 5, rng);
  const auto fmodel = model.cast<float>();
  Data<float> fdata(fmodel);
  const MatX dq = nrplanar::rnea_derivatives(model, data, q, qd, a);
  CHECK(close(MatX(nrplanar::rnea_derivatives(fmodel, fdata, q.cast<float>(), qd.cast<float>(), a.cast<float>())
                       .cast<double>()),
              dq, 1e-4, "rnea_derivatives float vs double"));
  const MatX dqq = nrplanar::aba_derivatives(model, data, q, qd, a);
  CHECK(close(MatX(nrplanar::aba_derivatives(fmodel, fdata, q.cast<float>(), qd.cast<float>(), a.cast<float>())
                       .cast<double>()),
              dqq, 1e-3, "aba_derivatives float vs double"));
}
