// Each fast route against the route it replaced (previous_routes.hpp): rnea, nonlinear_effects, gravity, crba,
// aba, rnea_derivatives and aba_derivatives, on random models without, with diagonal and with full friction,
// without and with a tip load, n = 1..100 with dynamic N and fixed N = 1, 2, 3, 5, 10, 30. Held to 1e-12 relative
// (max |a - b| / max |b|); what solves with H (aba, aba_derivatives) to 100 cond(H) eps, and aba also through its
// residual to 1e-12.
#include <catch2/catch.hpp>
#include <nrplanar/nrplanar.hpp>

#include "previous_routes.hpp"
#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

namespace {
enum class FrictionKind { none, diagonal, full };

/// Random links with the given friction structure and tip load.
Modeld make_model(int n, FrictionKind friction, bool load, std::mt19937& rng) {
  const VecX L = uniform(n, 0.2, 1.5, rng), Lc = L.cwiseProduct(uniform(n, -0.2, 1.1, rng));
  const VecX m = uniform(n, 0.3, 3.0, rng), I = uniform(n, 0.01, 0.4, rng);
  MatX B = MatX::Zero(n, n);
  if (friction == FrictionKind::diagonal) B.diagonal() = uniform(n, 0.05, 1.0, rng);
  if (friction == FrictionKind::full) {
    const MatX A = MatX(uniform(n * n, -0.5, 0.5, rng).reshaped(n, n));
    B = A * A.transpose() / n + 0.05 * MatX::Identity(n, n);
  }
  return Modeld(L, Lc, m, I, B, load ? uniform(1, 0.1, 2.0, rng)(0) : 0.0, uniform(1, -3.0, 15.0, rng)(0));
}

double condition(const MatX& H) {
  const VecX ev = Eigen::SelfAdjointEigenSolver<MatX>(H, Eigen::EigenvaluesOnly).eigenvalues();
  return ev(ev.size() - 1) / ev(0);
}

/// The fast routes of one Data (any N) on one state, against the previous routes.
template <int K>
void compare(const Modeld& model, const VecX& q, const VecX& qd, const VecX& qdd, const VecX& tau) {
  using FModel = nrplanar::Model<double, K>;
  const FModel fm(model.L(), model.Lc(), model.m(), model.I(), model.B(), model.m_load(), model.g0());
  auto data = std::make_unique<Data<double, K>>(fm);
  const Eigen::Matrix<double, K, 1> fq = q, fqd = qd, fqdd = qdd, ftau = tau;
  const int n = model.n();
  const std::string tag = K == Eigen::Dynamic ? " (dynamic N)" : " (fixed N)";
  const VecX zero = VecX::Zero(n);

  CHECK(close(VecX(nrplanar::rnea(fm, *data, fq, fqd, fqdd)), previous::rnea(model, q, qd, qdd), 1e-12,
              "rnea vs previous rnea" + tag));
  CHECK(close(VecX(nrplanar::nonlinear_effects(fm, *data, fq, fqd)), previous::rnea(model, q, qd, zero), 1e-12,
              "nonlinear_effects vs previous rnea" + tag));
  CHECK(close(VecX(nrplanar::gravity(fm, *data, fq)), previous::rnea(model, q, zero, zero), 1e-12,
              "gravity vs previous rnea" + tag, 1e-12));
  const MatX H = previous::crba(model, q);
  CHECK(close(MatX(nrplanar::crba(fm, *data, fq)), H, 1e-12, "crba vs previous crba" + tag));
  CHECK(MatX(data->H) == MatX(data->H.transpose()));

  const double cond = condition(H), solve_tol = std::max(1e-12, 100 * cond * 2.2e-16);
  const VecX qdd_new = nrplanar::aba(fm, *data, fq, fqd, ftau);
  CHECK(close(qdd_new, previous::aba(model, q, qd, tau), solve_tol, "aba vs previous aba, cond-scaled" + tag));
  const VecX rhs = tau - previous::rnea(model, q, qd, zero);
  CHECK(close(VecX(H * qdd_new), rhs, 1e-12, "aba residual H qdd = tau - nle" + tag));

  const auto [dq, dqd] = previous::rnea_derivatives(model, q, qd, qdd);
  CHECK(close(MatX(nrplanar::rnea_derivatives(fm, *data, fq, fqd, fqdd)), dq, 1e-12,
              "rnea_derivatives dtau_dq vs previous" + tag));
  CHECK(close(MatX(data->dtau_dqd), dqd, 1e-12, "rnea_derivatives dtau_dqd vs previous" + tag));

  const previous::AbaDerivatives ad = previous::aba_derivatives(model, q, qd, tau);
  CHECK(close(MatX(nrplanar::aba_derivatives(fm, *data, fq, fqd, ftau)), ad.dq, solve_tol,
              "aba_derivatives dqdd_dq vs previous, cond-scaled" + tag));
  CHECK(close(MatX(data->dqdd_dqd), ad.dqd, solve_tol, "aba_derivatives dqdd_dqd vs previous, cond-scaled" + tag));
  CHECK(close(MatX(data->Minv), ad.Minv, solve_tol, "aba_derivatives Minv vs previous, cond-scaled" + tag));
  CHECK(close(MatX(H * data->Minv), MatX::Identity(n, n), solve_tol, "aba_derivatives H Minv = I, cond-scaled" + tag));
}

template <int K>
void compare_fixed(std::mt19937& rng) {
  for (FrictionKind f : {FrictionKind::none, FrictionKind::diagonal, FrictionKind::full})
    for (bool load : {false, true}) {
      const Modeld model = make_model(K, f, load, rng);
      const VecX q = uniform(K, -3.2, 3.2, rng), qd = uniform(K, -2, 2, rng), qdd = uniform(K, -5, 5, rng),
                 tau = uniform(K, -5, 5, rng);
      INFO("N = " << K << ", friction " << int(f) << ", load " << load);
      compare<K>(model, q, qd, qdd, tau);
    }
}
}  // namespace

TEST_CASE("fast routes equal the previous routes, dynamic N, n = 1..100, every friction structure, with and without load") {
  std::mt19937 rng(170);
  for (int n : sizes)
    for (FrictionKind f : {FrictionKind::none, FrictionKind::diagonal, FrictionKind::full})
      for (bool load : {false, true})
        for (int trial = 0; trial < 2; ++trial) {
          const Modeld model = make_model(n, f, load, rng);
          const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng),
                     tau = uniform(n, -5, 5, rng);
          INFO("n = " << n << ", friction " << int(f) << ", load " << load);
          compare<Eigen::Dynamic>(model, q, qd, qdd, tau);
        }
}

TEST_CASE("fast routes equal the previous routes, fixed N") {
  std::mt19937 rng(171);
  compare_fixed<1>(rng);
  compare_fixed<2>(rng);
  compare_fixed<3>(rng);
  compare_fixed<5>(rng);
  compare_fixed<10>(rng);
  compare_fixed<30>(rng);
}

TEST_CASE("fast routes with large joint angles (beyond the polynomial's range) and at q = 0") {
  std::mt19937 rng(172);
  for (int n : {2, 7}) {
    const Modeld model = make_model(n, FrictionKind::diagonal, true, rng);
    VecX q = uniform(n, -3, 3, rng);
    q(0) = 2e6;   // libm's route for this joint
    q(n - 1) = -123456.7;
    const VecX qd = uniform(n, -2, 2, rng), qdd = uniform(n, -5, 5, rng), tau = uniform(n, -5, 5, rng);
    compare<Eigen::Dynamic>(model, q, qd, qdd, tau);
    compare<Eigen::Dynamic>(model, VecX::Zero(n), qd, qdd, tau);
  }
}
