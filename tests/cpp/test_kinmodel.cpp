// kinmodel (paper eqs. 2-6) against AutoDiff, finite differences and hand-derived closed forms.
#include <catch2/catch.hpp>
#include <nrplanar/nrplanar.hpp>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include "harness.hpp"

using nrplanar::Data;
using nrplanar::Modeld;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

namespace {
/// Tip Jacobian as the AutoDiff gradient of the reference tip position (a sum of link vectors).
Eigen::MatrixXd jacobian_by_autodiff(const Modeld& model, const Eigen::VectorXd& q) {
  const int n = model.n();
  harness::Vec<AD> qa(n);
  for (int i = 0; i < n; ++i) qa(i) = AD(q(i), n, i);
  const harness::Vec2<AD> x = harness::joint<AD>(model, qa, n);
  Eigen::MatrixXd J(2, n);
  J.row(0) = x(0).derivatives().transpose();
  J.row(1) = x(1).derivatives().transpose();
  return J;
}

/// Central finite differences of the reference tip position.
Eigen::MatrixXd jacobian_by_differences(const Modeld& model, const Eigen::VectorXd& q, double step) {
  const int n = model.n();
  Eigen::MatrixXd J(2, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp(j) += step;
    qm(j) -= step;
    J.col(j) = (harness::joint<double>(model, qp, n) - harness::joint<double>(model, qm, n)) / (2 * step);
  }
  return J;
}
}  // namespace

TEST_CASE("kinmodel: x and joint positions equal the sum of link vectors") {
  std::mt19937 rng(1);
  for (int n : {1, 2, 3, 5, 10, 30, 100}) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::kinmodel(model, data, q, qd);
    INFO("n = " << n);
    CHECK(harness::close_each(data.x, harness::joint<double>(model, q, n), 1e-12));
    for (int i = 0; i <= n; ++i) CHECK(harness::close_each(data.joints.col(i), harness::joint<double>(model, q, i),
        1e-12));
  }
}

TEST_CASE("kinmodel: J equals the AutoDiff and finite-difference Jacobians of x") {
  std::mt19937 rng(2);
  for (int n : {1, 2, 3, 5, 10, 30, 100}) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::kinmodel(model, data, q, qd);
    INFO("n = " << n);
    CHECK(harness::close_each(data.J, jacobian_by_autodiff(model, q), 1e-12));
    CHECK(harness::close_each(data.J, jacobian_by_differences(model, q, 1e-5), 1e-8));
  }
}

TEST_CASE("kinmodel: Jd equals the closed form, its finite differences along qd, and Jd qd the centripetal term") {
  std::mt19937 rng(3);
  for (int n : {1, 2, 3, 5, 10, 30, 100}) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::kinmodel(model, data, q, qd);
    const Eigen::MatrixXd Jd = data.Jd;
    // J(:, j) = sum_{k>=j} L_k (-sin phi_k, cos phi_k), so Jd(:, j) = -sum_{k>=j} L_k phidot_k (cos phi_k, sin phi_k)
    Eigen::MatrixXd Jd_closed = Eigen::MatrixXd::Zero(2, n);
    Eigen::Vector2d centripetal = Eigen::Vector2d::Zero();  // d^2/dt^2 x(q + t qd) = -sum_k L_k phidot_k^2 e_k
    for (int j = 0; j < n; ++j)
      for (int k = j; k < n; ++k) {
        const double phi = harness::angle<double>(q, k), phid = harness::angle<double>(qd, k);
        Jd_closed.col(j) -= model.L()(k) * phid * Eigen::Vector2d(std::cos(phi), std::sin(phi));
        if (j == 0) centripetal -= model.L()(k) * phid * phid * Eigen::Vector2d(std::cos(phi), std::sin(phi));
      }
    INFO("n = " << n);
    CHECK(harness::close_each(Jd, Jd_closed, 1e-12));
    CHECK(harness::close_each(Eigen::Vector2d(Jd * qd), centripetal, 1e-11));
    const double h = 1e-5;
    Data<double> dp(model), dm(model);
    nrplanar::kinmodel(model, dp, Eigen::VectorXd(q + h * qd), qd);
    nrplanar::kinmodel(model, dm, Eigen::VectorXd(q - h * qd), qd);
    CHECK(harness::close_each(Jd, Eigen::MatrixXd((dp.J - dm.J) / (2 * h)), 1e-7));
  }
}

TEST_CASE("kinmodel: fixed N and dynamic N give identical results; float and AutoDiff instantiate") {
  std::mt19937 rng(4);
  const Modeld model = harness::random_model(5, rng);
  const nrplanar::Model<double, 5> fixed(model.L(), model.Lc(), model.m(), model.I(), model.B(), model.m_load(),
                                         model.g0());
  Data<double> dd(model);
  Data<double, 5> df(fixed);
  const Eigen::VectorXd q = harness::random_vector(5, rng), qd = harness::random_vector(5, rng);
  nrplanar::kinmodel(model, dd, q, qd);
  nrplanar::kinmodel(fixed, df, q, qd);
  CHECK(harness::close_each(dd.x, df.x, 1e-15));
  CHECK(harness::close_each(dd.J, df.J, 1e-15));
  CHECK(harness::close_each(dd.Jd, df.Jd, 1e-15));

  const auto mf = model.cast<float>();
  Data<float> dfl(mf);
  nrplanar::kinmodel(mf, dfl, q.cast<float>(), qd.cast<float>());
  CHECK(harness::close_each(dfl.J.cast<double>(), dd.J, 1e-5));

  const auto ma = harness::coherent_cast<AD>(model, 5);
  Data<AD> da(ma);
  harness::Vec<AD> qa(5), qda(5);
  for (int i = 0; i < 5; ++i) {
    qa(i) = AD(q(i), 5, i);
    qda(i) = AD(qd(i), Eigen::VectorXd::Zero(5));
  }
  nrplanar::kinmodel(ma, da, qa, qda);
  CHECK(harness::close_each(Eigen::RowVectorXd(da.x(0).derivatives().transpose()), Eigen::RowVectorXd(dd.J.row(0)),
      1e-14));
}
