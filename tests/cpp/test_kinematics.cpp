// fast_kinematics against the paper's kinmodel (eqs. 2-6) and dynmodel's centres of mass, against AutoDiff and
// central differences of its own positions, every Scalar and N (float and double, N = 1, 2, 3, 5, 10, 30, Dynamic).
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

TEMPLATE_LIST_TEST_CASE("fast_kinematics in every Scalar and N: within tol of kinmodel and dynmodel's centres of "
                        "mass, fixed N is dynamic N bit for bit", "[cases]", Cases) {
  using S = typename TestType::Scalar;
  constexpr int N = TestType::N;
  using V = Eigen::Matrix<S, N, 1>;
  std::mt19937 rng(53);
  for (int n : case_sizes<N>({1, 3, 6, 10})) {
    const CaseArm<S, N> arm(n, rng);
    const Modeld& model = arm.model;
    const auto& smodel = arm.smodel;
    Data<S, N>& s = *arm.sdata;
    Data<double> data(model), ref(model);
    const VecX q = rounded<S>(uniform(n, -3, 3, rng)), qd = rounded<S>(uniform(n, -2, 2, rng));
    nrplanar::dynmodel(model, ref, q, qd);
    nrplanar::fast_kinematics(model, data, q, qd);
    nrplanar::fast_kinematics(smodel, s, V(q.cast<S>()), V(qd.cast<S>()));
    INFO("n = " << n);
    check_case<S, N>("fast_kinematics x vs kinmodel", VecX(s.x.template cast<double>()), data.x, ref.x, n, 1.0);
    check_case<S, N>("fast_kinematics J vs kinmodel", MatX(s.J.template cast<double>()), data.J, ref.J, n, 1.0);
    check_case<S, N>("fast_kinematics Jd vs kinmodel", MatX(s.Jd.template cast<double>()), data.Jd, ref.Jd, n, 1.0);
    check_case<S, N>("fast_kinematics Jdqd vs kinmodel Jd qd", VecX(s.Jdqd.template cast<double>()), data.Jdqd,
                     VecX(ref.Jd * qd), n, 1.0);
    check_case<S, N>("fast_kinematics joints vs kinmodel", MatX(s.joints.template cast<double>()), data.joints,
                     ref.joints, n, 1.0);
    check_case<S, N>("fast_kinematics com vs dynmodel", MatX(s.com.template cast<double>()), data.com, ref.com, n,
                     1.0);
  }
}
