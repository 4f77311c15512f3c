// fast_kinematics against the paper's kinmodel (eqs. 2-6) and dynmodel's centres of mass, against AutoDiff and
// central differences of its own positions, fixed N and float.
#include <catch2/catch.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/kinematics.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;

TEST_CASE("fast_kinematics equals kinmodel and dynmodel's centres of mass, n = 1..100") {
  std::mt19937 rng(51);
  for (int n : sizes) {
    for (int trial = 0; trial < 3; ++trial) {
      const Modeld model = random_model(n, rng);
      Data<double> data(model), ref(model);
      const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
      nrplanar::dynmodel(model, ref, q, qd);
      nrplanar::fast_kinematics(model, data, q, qd);
      INFO("n = " << n);
      CHECK(close(data.x, ref.x, 1e-13, "fast_kinematics x vs kinmodel", 1.0));
      CHECK(close(data.J, ref.J, 1e-13, "fast_kinematics J vs kinmodel", 1.0));
      CHECK(close(data.Jd, ref.Jd, 1e-11, "fast_kinematics Jd vs kinmodel", 1.0));
      CHECK(close(data.joints, ref.joints, 1e-13, "fast_kinematics joints vs kinmodel", 1.0));
      CHECK(close(data.r, ref.r, 1e-13, "fast_kinematics r vs kinmodel", 1.0));
      CHECK(close(data.com, ref.com, 1e-13, "fast_kinematics com vs dynmodel", 1.0));
      CHECK(close(data.phi, ref.phi, 1e-15, "fast_kinematics phi vs kinmodel", 1.0));
      CHECK(close(data.Jdqd, VecX(ref.Jd * qd), 1e-11, "fast_kinematics Jdqd vs kinmodel Jd qd", 1.0));
    }
  }
}

TEST_CASE("fast_kinematics: J and the joint velocities by AutoDiff, Jd by central differences of J") {
  std::mt19937 rng(52);
  for (int n : {1, 2, 5, 30}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model), p(model), m(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
    nrplanar::fast_kinematics(model, data, q, qd);
    const auto amodel = model.cast<AD1>();
    Data<AD1> adata(amodel);
    // along q + t qd the time derivatives of the positions are their AutoDiff derivatives
    nrplanar::fast_kinematics(amodel, adata, along(q, qd), constant(qd));
    CHECK(close(derivatives(adata.joints), data.joints_vel, 1e-13, "joints_vel vs AutoDiff", 1.0));
    CHECK(close(derivatives(adata.J), data.Jd, 1e-13, "Jd vs AutoDiff of J", 1.0));
    for (int j = 0; j < n; ++j) {
      nrplanar::fast_kinematics(amodel, adata, along(q, VecX::Unit(n, j)), constant(qd));
      CHECK(close(derivatives(adata.x), MatX(data.J.col(j)), 1e-13, "J vs AutoDiff of x", 1.0));
    }
    const double e = 1e-6;
    nrplanar::fast_kinematics(model, p, VecX(q + e * qd), qd);
    nrplanar::fast_kinematics(model, m, VecX(q - e * qd), qd);
    CHECK(close(MatX((p.J - m.J) / (2 * e)), data.Jd, 1e-8, "Jd vs central differences of J", 1.0));
  }
}

template <int K>
void check_fixed(std::mt19937& rng) {
  const Modeld model = random_model(K, rng);
  const auto fmodel = fixed<K>(model);
  Data<double> data(model);
  auto fdata = std::make_unique<Data<double, K>>(fmodel);
  const VecX q = uniform(K, -3, 3, rng), qd = uniform(K, -2, 2, rng);
  nrplanar::fast_kinematics(model, data, q, qd);
  nrplanar::fast_kinematics(fmodel, *fdata, Eigen::Matrix<double, K, 1>(q), Eigen::Matrix<double, K, 1>(qd));
  INFO("N = " << K);
  CHECK(MatX(fdata->J) == data.J);
  CHECK(MatX(fdata->Jd) == data.Jd);
  CHECK(fdata->Jdqd == data.Jdqd);
  CHECK(MatX(fdata->joints) == data.joints);
  CHECK(MatX(fdata->com) == data.com);
}

TEST_CASE("fast_kinematics: fixed N gives the same numbers as dynamic N, float is close") {
  std::mt19937 rng(53);
  check_fixed<1>(rng);
  check_fixed<2>(rng);
  check_fixed<3>(rng);
  check_fixed<5>(rng);
  check_fixed<10>(rng);
  const Modeld model = random_model(6, rng);
  Data<double> data(model);
  const VecX q = uniform(6, -3, 3, rng), qd = uniform(6, -2, 2, rng);
  nrplanar::fast_kinematics(model, data, q, qd);
  const auto fmodel = model.cast<float>();
  Data<float> fdata(fmodel);
  nrplanar::fast_kinematics(fmodel, fdata, q.cast<float>(), qd.cast<float>());
  CHECK(close(MatX(fdata.J.cast<double>()), data.J, 1e-5, "fast_kinematics float J", 1.0));
  CHECK(close(MatX(fdata.Jd.cast<double>()), data.Jd, 1e-5, "fast_kinematics float Jd", 1.0));
}
