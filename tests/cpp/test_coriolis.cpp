// coriolis_matrix: C qd = h of dynmodel, Hdot = C + C^T with Hdot by AutoDiff (and central differences) of
// dynmodel's H, the Christoffel symbols of dynmodel's H, linearity in qd, fixed N, float.
#include <catch2/catch.hpp>
#include <nrplanar/coriolis.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/rnea.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("C qd = h and Hdot - 2C is skew, Hdot by AutoDiff of dynmodel's H, n = 1..100") {
  std::mt19937 rng(61);
  for (int n : sizes) {
    for (int trial = 0; trial < 2; ++trial) {
      const Modeld model = random_model(n, rng);
      Data<double> data(model), ref(model);
      const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
      nrplanar::dynmodel(model, ref, q, qd);
      const MatX C = nrplanar::coriolis_matrix(model, data, q, qd);
      INFO("n = " << n);
      CHECK(close(VecX(C * qd), VecX(ref.h), 1e-11, "C qd vs dynmodel h", 1.0));
      const VecX h = nrplanar::nonlinear_effects(model, data, q, qd) - model.B() * qd - nrplanar::gravity(model, data, q);
      CHECK(close(VecX(C * qd), h, 1e-11, "C qd vs nle - B qd - g", 1.0));
      const auto amodel = model.cast<AD1>();
      Data<AD1> adata(amodel);
      nrplanar::dynmodel(amodel, adata, along(q, qd), constant(qd));  // d/dt along the motion
      const MatX Hdot = derivatives(adata.H);
      CHECK(close(MatX(C + C.transpose()), Hdot, 1e-11, "C + C^T vs AutoDiff Hdot", 1.0));
      const MatX K = Hdot - 2 * C;
      CHECK(close(MatX(K + K.transpose()), MatX::Zero(n, n), 1e-11, "Hdot - 2C skew: |K + K^T| / |Hdot|",
                  std::max(1.0, Hdot.cwiseAbs().maxCoeff())));
    }
  }
}

TEST_CASE("coriolis_matrix is the Christoffel matrix of dynmodel's H, linear in qd, zero at rest") {
  std::mt19937 rng(62);
  for (int n : {1, 2, 3, 5, 10}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), ref(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    std::vector<MatX> dH(n);
    for (int k = 0; k < n; ++k) {
      nrplanar::dynmodel(amodel, adata, along(q, VecX::Unit(n, k)), constant(qd));
      dH[k] = derivatives(adata.H);
    }
    MatX Cref = MatX::Zero(n, n);  // C_ij = 1/2 sum_k (dH_ij/dq_k + dH_ik/dq_j - dH_jk/dq_i) qd_k
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) Cref(i, j) += 0.5 * (dH[k](i, j) + dH[j](i, k) - dH[i](j, k)) * qd(k);
    const MatX C = nrplanar::coriolis_matrix(model, data, q, qd);
    INFO("n = " << n);
    CHECK(close(C, Cref, 1e-11, "C vs Christoffel symbols of dynmodel H", 1.0));
    CHECK(close(MatX(nrplanar::coriolis_matrix(model, data, q, VecX(2.5 * qd))), MatX(2.5 * C), 1e-14,
                "C linear in qd", 1.0));
    CHECK(MatX(nrplanar::coriolis_matrix(model, data, q, VecX::Zero(n))).isZero(0));
    // Hdot by central differences as a second, AutoDiff-free route
    const double e = 1e-6;
    nrplanar::dynmodel(model, ref, VecX(q + e * qd), qd);
    const MatX Hp = ref.H;
    nrplanar::dynmodel(model, ref, VecX(q - e * qd), qd);
    CHECK(close(MatX(C + C.transpose()), MatX((Hp - ref.H) / (2 * e)), 1e-8, "C + C^T vs central-difference Hdot",
                1.0));
  }
}

template <int K>
void check_fixed(std::mt19937& rng) {
  const Modeld model = random_model(K, rng);
  const auto fmodel = fixed<K>(model);
  Data<double> data(model);
  auto fdata = std::make_unique<Data<double, K>>(fmodel);
  const VecX q = uniform(K, -3, 3, rng), qd = uniform(K, -2, 2, rng);
  INFO("N = " << K);
  CHECK(MatX(nrplanar::coriolis_matrix(fmodel, *fdata, Eigen::Matrix<double, K, 1>(q), Eigen::Matrix<double, K, 1>(qd))) ==
        nrplanar::coriolis_matrix(model, data, q, qd));
}

TEST_CASE("coriolis_matrix: fixed N gives the same numbers as dynamic N, float is close") {
  std::mt19937 rng(63);
  check_fixed<1>(rng);
  check_fixed<2>(rng);
  check_fixed<3>(rng);
  check_fixed<5>(rng);
  check_fixed<10>(rng);
  const Modeld model = random_model(6, rng);
  Data<double> data(model);
  const VecX q = uniform(6, -3, 3, rng), qd = uniform(6, -2, 2, rng);
  const MatX C = nrplanar::coriolis_matrix(model, data, q, qd);
  const auto fmodel = model.cast<float>();
  Data<float> fdata(fmodel);
  CHECK(close(MatX(nrplanar::coriolis_matrix(fmodel, fdata, q.cast<float>(), qd.cast<float>()).cast<double>()), C,
              1e-4, "coriolis float vs double"));
}
