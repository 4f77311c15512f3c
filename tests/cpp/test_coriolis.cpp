// coriolis_matrix: C qd = h of dynmodel, Hdot = C + C^T with Hdot by AutoDiff (and central differences) of
// dynmodel's H, the Christoffel symbols of dynmodel's H, linearity in qd, every Scalar and N (float and double,
// N = 1, 2, 3, 5, 10, 30, Dynamic).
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

TEMPLATE_LIST_TEST_CASE("coriolis_matrix in every Scalar and N: C qd within tol of dynmodel's h, C + C^T of its "
                        "AutoDiff Hdot, float C of double C; fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(63);
  for (int n : case_sizes<N>({1, 3, 6, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng));
    nrplanar::dynmodel(model, ref, q, qd);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    nrplanar::dynmodel(amodel, adata, along(q, qd), constant(qd));
    const MatX Hdot = derivatives(adata.H);
    INFO("n = " << n);
    const MatX C = nrplanar::coriolis_matrix(smodel, s, V(q.cast<S>()), V(qd.cast<S>())).template cast<double>();
    const MatX dyn = nrplanar::coriolis_matrix(model, data, q, qd);
    check_case<S, N>("C qd vs dynmodel h", VecX(C * qd), VecX(dyn * qd), VecX(ref.h), n, 1.0);
    check_case<S, N>("C + C^T vs AutoDiff Hdot", MatX(C + C.transpose()), MatX(dyn + dyn.transpose()), Hdot, n, 1.0);
    check_bits<S, N>(C, dyn);
    if constexpr (std::is_same_v<S, float>) CHECK(close(C, dyn, tol<S>(n), "coriolis float vs double"));
  }
}
