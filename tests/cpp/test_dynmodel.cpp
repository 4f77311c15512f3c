// dynmodel (paper eqs. 7-15) against energies written link by link, AutoDiff Christoffel symbols, the closed-form
// 2-R equations and the energy balance of the whole model.
#include <catch2/catch.hpp>
#include <nrplanar/nrplanar.hpp>
#include <unsupported/Eigen/AutoDiff>  // after Eigen/Core, which it needs

#include "harness.hpp"

using nrplanar::Data;
using nrplanar::Modeld;
using AD = Eigen::AutoDiffScalar<Eigen::VectorXd>;

namespace {
const int sizes[] = {1, 2, 3, 5, 10, 30};

harness::Vec<AD> seeded(const Eigen::VectorXd& v, int offset, int total) {
  harness::Vec<AD> a(v.size());
  for (int i = 0; i < v.size(); ++i) a(i) = offset < 0 ? AD(v(i), Eigen::VectorXd::Zero(total)) : AD(v(i), total, offset + i);
  return a;
}
}  // namespace

TEST_CASE("dynmodel: H is symmetric positive definite and 1/2 qd'H qd is the kinetic energy, entry by entry") {
  std::mt19937 rng(11);
  for (int n : sizes) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::dynmodel(model, data, q, qd);
    INFO("n = " << n);
    CHECK(data.H.isApprox(data.H.transpose(), 0));
    CHECK(Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(data.H).eigenvalues().minCoeff() > 0);
    CHECK(0.5 * qd.dot(data.H * qd) == Approx(harness::kinetic_energy<double>(model, q, qd)).epsilon(1e-12));
    // polarisation: H_ij = T(e_i + e_j) - T(e_i) - T(e_j), H_ii = 2 T(e_i)
    Eigen::MatrixXd H(n, n);
    const Eigen::MatrixXd E = Eigen::MatrixXd::Identity(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        H(i, j) = i == j ? 2 * harness::kinetic_energy<double>(model, q, Eigen::VectorXd(E.col(i)))
                         : harness::kinetic_energy<double>(model, q, Eigen::VectorXd(E.col(i) + E.col(j))) -
                               harness::kinetic_energy<double>(model, q, Eigen::VectorXd(E.col(i))) -
                               harness::kinetic_energy<double>(model, q, Eigen::VectorXd(E.col(j)));
    CHECK(harness::close_each(data.H, H, 1e-11));
  }
}

TEST_CASE("dynmodel: h equals the Christoffel form of eq. (12) with dH/dq by AutoDiff") {
  std::mt19937 rng(12);
  for (int n : sizes) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::dynmodel(model, data, q, qd);
    const auto ma = harness::coherent_cast<AD>(model, n);
    Data<AD> da(ma);
    nrplanar::dynmodel(ma, da, seeded(q, 0, n), seeded(qd, -1, n));
    Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k)
          h(i) += (da.H(i, j).derivatives()(k) - 0.5 * da.H(j, k).derivatives()(i)) * qd(j) * qd(k);
    INFO("n = " << n);
    CHECK(harness::close_each(data.h, h, 1e-11));
  }
}

TEST_CASE("dynmodel: g is the gradient of the potential energy") {
  std::mt19937 rng(13);
  for (int n : sizes) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::dynmodel(model, data, q, qd);
    const AD V = harness::potential_energy<AD>(model, seeded(q, 0, n));
    INFO("n = " << n);
    CHECK(harness::close_each(data.g, V.derivatives(), 1e-12));
  }
}

TEST_CASE("dynmodel: the 2-R arm matches the textbook closed form") {
  const double l1 = 0.8, lc1 = 0.35, lc2 = 0.3, m1 = 2.0, m2 = 1.3, I1 = 0.12, I2 = 0.05, g = 9.81;
  const Modeld model(Eigen::Vector2d(l1, 0.6), Eigen::Vector2d(lc1, lc2), Eigen::Vector2d(m1, m2),
                     Eigen::Vector2d(I1, I2));
  Data<double> data(model);
  const double q1 = 0.4, q2 = -1.1, qd1 = 0.7, qd2 = -1.9;
  nrplanar::dynmodel(model, data, Eigen::Vector2d(q1, q2), Eigen::Vector2d(qd1, qd2));
  const double c2 = std::cos(q2), s2 = std::sin(q2);
  Eigen::Matrix2d H;
  H << m1 * lc1 * lc1 + m2 * (l1 * l1 + lc2 * lc2 + 2 * l1 * lc2 * c2) + I1 + I2, m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2,
      m2 * (lc2 * lc2 + l1 * lc2 * c2) + I2, m2 * lc2 * lc2 + I2;
  const Eigen::Vector2d h(-m2 * l1 * lc2 * s2 * (2 * qd1 * qd2 + qd2 * qd2), m2 * l1 * lc2 * s2 * qd1 * qd1);
  const Eigen::Vector2d gv((m1 * lc1 + m2 * l1) * g * std::cos(q1) + m2 * lc2 * g * std::cos(q1 + q2),
                           m2 * lc2 * g * std::cos(q1 + q2));
  CHECK(harness::close_each(data.H, H, 1e-14));
  CHECK(harness::close_each(data.h, h, 1e-14));
  CHECK(harness::close_each(data.g, gv, 1e-14));
}

TEST_CASE("dynmodel: energy balance dE/dt = qd'(tau - B qd) of the whole model") {
  std::mt19937 rng(14);
  for (int n : sizes) {
    const Modeld model = harness::random_model(n, rng);
    Data<double> data(model);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    const Eigen::VectorXd tau = 10 * harness::random_vector(n, rng);
    nrplanar::dynmodel(model, data, q, qd);
    const Eigen::VectorXd qdd = data.H.llt().solve(tau - data.h - model.B() * qd - data.g);
    // E(q, qd) from the reference energies, differentiated by AutoDiff in all 2n variables
    const AD E = harness::kinetic_energy<AD>(model, seeded(q, 0, 2 * n), seeded(qd, n, 2 * n)) +
                 harness::potential_energy<AD>(model, seeded(q, 0, 2 * n));
    const double dEdt = E.derivatives().head(n).dot(qd) + E.derivatives().tail(n).dot(qdd);
    const double power = qd.dot(tau - model.B() * qd);
    INFO("n = " << n);
    CHECK(dEdt == Approx(power).epsilon(1e-10).margin(1e-10 * (std::abs(qd.dot(tau)) + 1)));
  }
}

TEST_CASE("dynmodel: a tip load equals the same mass merged into the last link") {
  std::mt19937 rng(15);
  for (int n : {1, 2, 4, 7}) {
    const Modeld arm = harness::random_model(n, rng);
    // merge m_load at distance L_n into link n: new mass, centre of mass and inertia (parallel-axis theorem)
    Eigen::VectorXd m = arm.m(), Lc = arm.Lc(), I = arm.I();
    const double mn = m(n - 1), ml = arm.m_load(), lc = Lc(n - 1), l = arm.L()(n - 1);
    m(n - 1) = mn + ml;
    Lc(n - 1) = (mn * lc + ml * l) / (mn + ml);
    I(n - 1) += mn * (lc - Lc(n - 1)) * (lc - Lc(n - 1)) + ml * (l - Lc(n - 1)) * (l - Lc(n - 1));
    const Modeld merged(arm.L(), Lc, m, I, arm.B(), 0.0, arm.g0());
    Data<double> a(arm), b(merged);
    const Eigen::VectorXd q = harness::random_vector(n, rng), qd = harness::random_vector(n, rng);
    nrplanar::dynmodel(arm, a, q, qd);
    nrplanar::dynmodel(merged, b, q, qd);
    INFO("n = " << n);
    CHECK(harness::close_each(a.H, b.H, 1e-12));
    CHECK(harness::close_each(a.h, b.h, 1e-12));
    CHECK(harness::close_each(a.g, b.g, 1e-12));
  }
}

TEST_CASE("dynmodel: fixed N equals dynamic N; float agrees; centres of mass are where the links put them") {
  std::mt19937 rng(16);
  const Modeld model = harness::random_model(4, rng);
  const nrplanar::Model<double, 4> fixed(model.L(), model.Lc(), model.m(), model.I(), model.B(), model.m_load(),
                                         model.g0());
  Data<double> dd(model);
  Data<double, 4> df(fixed);
  const Eigen::VectorXd q = harness::random_vector(4, rng), qd = harness::random_vector(4, rng);
  nrplanar::dynmodel(model, dd, q, qd);
  nrplanar::dynmodel(fixed, df, q, qd);
  CHECK(harness::close_each(dd.H, df.H, 1e-15));
  CHECK(harness::close_each(dd.h, df.h, 1e-15));
  CHECK(harness::close_each(dd.g, df.g, 1e-15));
  for (int i = 0; i < 4; ++i) CHECK(harness::close_each(dd.com.col(i), harness::com<double>(model, q, i), 1e-13));
  const auto mf = model.cast<float>();
  Data<float> dfl(mf);
  nrplanar::dynmodel(mf, dfl, q.cast<float>(), qd.cast<float>());
  CHECK(harness::close_each(dfl.H.cast<double>(), dd.H, 1e-4));
  CHECK(harness::close_each(dfl.h.cast<double>(), dd.h, 1e-4));
  CHECK(harness::close_each(dfl.g.cast<double>(), dd.g, 1e-4));
}
