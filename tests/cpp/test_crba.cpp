// crba against the paper's H (dynmodel, eqs. 8-11), against columns of rnea, symmetry and positive definiteness,
// every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic), AutoDiff.
#include <catch2/catch.hpp>
#include <nrplanar/crba.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/rnea.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("crba equals dynmodel's H and is symmetric positive definite, n = 1..100") {
  std::mt19937 rng(21);
  for (int n : sizes) {
    for (int trial = 0; trial < 3; ++trial) {
      const Modeld model = random_model(n, rng);
      Data<double> data(model), ref(model);
      const VecX q = uniform(n, -3.2, 3.2, rng);
      nrplanar::dynmodel(model, ref, q, VecX::Zero(n));
      INFO("n = " << n);
      const MatX H = nrplanar::crba(model, data, q);
      CHECK(close(H, MatX(ref.H), 1e-11, "crba vs dynmodel H"));
      CHECK(H == H.transpose());
      CHECK(Eigen::LLT<MatX>(H).info() == Eigen::Success);
    }
  }
}

TEST_CASE("column j of crba is rnea(q, 0, e_j) - rnea(q, 0, 0)") {
  std::mt19937 rng(22);
  for (int n : {1, 2, 5, 30}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), zero = VecX::Zero(n);
    const MatX H = nrplanar::crba(model, data, q);
    const VecX g = nrplanar::gravity(model, data, q);
    MatX Hr(n, n);
    for (int j = 0; j < n; ++j) Hr.col(j) = nrplanar::rnea(model, data, q, zero, VecX::Unit(n, j)) - g;
    CHECK(close(H, Hr, 1e-11, "crba vs rnea columns"));
  }
}

TEST_CASE("crba of two links is the textbook 2-R inertia matrix") {
  // Spong & Vidyasagar: H11 = J1 + J2 + m2 l1^2 + 2 m2 l1 lc2 cos q2, H12 = J2 + m2 l1 lc2 cos q2, H22 = J2,
  // with J_i the inertia of link i about its joint (load merged into link 2).
  Eigen::Vector2d L(0.8, 0.6), Lc(0.35, 0.25), m(1.5, 0.9), I(0.07, 0.03);
  const double ml = 0.4, q2 = 0.9;
  const Modeld model(L, Lc, m, I, Eigen::Matrix2d::Zero(), ml, 9.81);
  Data<double> data(model);
  const double M2 = m(1) + ml, h2 = m(1) * Lc(1) + ml * L(1), J2 = I(1) + m(1) * Lc(1) * Lc(1) + ml * L(1) * L(1);
  const double J1 = I(0) + m(0) * Lc(0) * Lc(0);
  Eigen::Matrix2d H;
  H << J1 + J2 + M2 * L(0) * L(0) + 2 * h2 * L(0) * std::cos(q2), J2 + h2 * L(0) * std::cos(q2),
      J2 + h2 * L(0) * std::cos(q2), J2;
  CHECK(close(MatX(nrplanar::crba(model, data, Eigen::Vector2d(0.3, q2))), MatX(H), 1e-14, "crba vs 2-R closed form"));
}

TEMPLATE_LIST_TEST_CASE("crba in every Scalar and N: within tol of dynmodel's H, fixed N is dynamic N bit for bit",
                        "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  std::mt19937 rng(23);
  for (int n : case_sizes<N>({1, 3, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng));
    nrplanar::dynmodel(model, ref, q, VecX::Zero(n));
    INFO("n = " << n);
    const MatX H = nrplanar::crba(smodel, s, Eigen::Matrix<S, N, 1>(q.cast<S>())).template cast<double>();
    check_case<S, N>("crba vs dynmodel H", H, nrplanar::crba(model, data, q), MatX(ref.H), n);
    CHECK(H == H.transpose());
  }
}

TEST_CASE("crba with AutoDiff against central differences of dynmodel's H") {
  std::mt19937 rng(24);
  for (int n : {1, 3, 10}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3, 3, rng), dir = uniform(n, -1, 1, rng);
    const MatX H = nrplanar::crba(model, data, q);

    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    const auto& aH = nrplanar::crba(amodel, adata, along(q, dir));
    const double e = 1e-5;
    nrplanar::dynmodel(model, ref, VecX(q + e * dir), VecX::Zero(n));
    const MatX Hp = ref.H;
    nrplanar::dynmodel(model, ref, VecX(q - e * dir), VecX::Zero(n));
    const MatX dH = (Hp - ref.H) / (2 * e);
    // double takes the vectorised sin and cos of sincos.hpp (within 2 ulp of libm), AutoDiff libm's
    CHECK(close(values(aH), H, 1e-15, "crba AutoDiff value"));
    CHECK(close(derivatives(aH), dH, 1e-8, "crba AutoDiff dH vs central differences"));
  }
}
