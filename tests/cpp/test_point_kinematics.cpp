// point_kinematics against the reference routes of harness.hpp (the arm written out link by link): the position as a
// sum of link vectors, the velocity differentiated by hand, J column by column as the velocity of a unit joint
// rate, Jd and Jd qd as AutoDiff derivatives of those along q + t qd; the tip against fast_kinematics bit for bit;
// the orientation row; fixed N, float and AutoDiff instantiations; bad links and distances.
#include <catch2/catch.hpp>

#include <cmath>

#include <nrplanar/kinematics.hpp>
#include <nrplanar/point_kinematics.hpp>

#include "harness.hpp"

using namespace harness;
using nrplanar::Data;
using nrplanar::Modeld;
using nrplanar::PointKinematics;

namespace {

/// The point at `along` on link k by the reference route: joint k plus along times the link's direction.
Eigen::Vector2d point_ref(const Modeld& model, const VecX& q, int k, double along) {
  const double phi = harness::angle<double>(q, k);
  return harness::joint<double>(model, q, k) + along * Eigen::Vector2d(std::cos(phi), std::sin(phi));
}

/// Everything point_kinematics returns, from the reference routes: J(:, j) is the point's velocity at qd = e_j;
/// along q(t) = q + t qd with qdd = 0, d/dt of the velocity is Jd qd and d/dt of J(:, j) is Jd(:, j) (AutoDiff).
struct Expected {
  Eigen::Vector2d x, xd, Jdqd;
  MatX J, Jd;
};
Expected expected(const Modeld& model, const VecX& q, const VecX& qd, int k, double along) {
  const int n = model.n();
  Expected e{point_ref(model, q, k, along), harness::point_velocity<double>(model, q, qd, k, along), {}, MatX(2, n),
             MatX(2, n)};
  const auto qt = harness::along(q, qd);
  e.Jdqd = derivatives(harness::point_velocity<AD1>(model, qt, qd, k, along));
  for (int j = 0; j < n; ++j) {
    e.J.col(j) = harness::point_velocity<double>(model, q, VecX::Unit(n, j), k, along);
    e.Jd.col(j) = derivatives(harness::point_velocity<AD1>(model, qt, VecX::Unit(n, j), k, along));
  }
  return e;
}

}  // namespace

TEST_CASE("point_kinematics of every link's points equals the reference routes, n = 1..30") {
  std::mt19937 rng(71);
  for (int n : {1, 2, 3, 5, 10, 30}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    PointKinematics<double> pk(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
    nrplanar::fast_kinematics(model, data, q, qd);
    for (int k = 0; k < n; ++k)
      for (double frac : {0.0, 0.37, 1.0, 1.6}) {  // the joint, a point inside, the next joint, a tool point beyond
        const double a = frac * model.L()(k);
        INFO("n = " << n << ", link " << k << ", along " << a);
        const Expected e = expected(model, q, qd, k, a);
        nrplanar::point_kinematics(model, data, qd, k, a, false, pk);
        CHECK(pk.m == 2);
        CHECK(close(pk.x.head<2>(), e.x, 1e-13, "point x vs sum of links", 1.0));
        CHECK(close(pk.xd.head<2>(), e.xd, 1e-13, "point xd vs hand-differentiated velocity", 1.0));
        CHECK(close(pk.J.topRows<2>(), e.J, 1e-13, "point J vs unit joint rates", 1.0));
        CHECK(close(pk.Jd.topRows<2>(), e.Jd, 1e-12, "point Jd vs AutoDiff of J", 1.0));
        CHECK(close(pk.Jdqd.head<2>(), e.Jdqd, 1e-12, "point Jd qd vs AutoDiff of xd", 1.0));
        CHECK(close(pk.Jdqd.head<2>(), VecX(pk.Jd.topRows<2>() * qd), 1e-12, "point Jd qd vs Jd times qd", 1.0));
        CHECK(close(pk.xd.head<2>(), VecX(pk.J.topRows<2>() * qd), 1e-13, "point xd vs J qd", 1.0));
      }
  }
}

TEST_CASE("point_kinematics: the tip is fast_kinematics' x, J, Jd, Jd qd bit for bit; the orientation row") {
  std::mt19937 rng(72);
  for (int n : {1, 4, 9}) {
    const Modeld model = random_model(n, rng);
    Data<double> data(model);
    PointKinematics<double> pk(model);
    const VecX q = uniform(n, -3.2, 3.2, rng), qd = uniform(n, -2, 2, rng);
    nrplanar::fast_kinematics(model, data, q, qd);
    nrplanar::point_kinematics(model, data, qd, -1, 123.0, true, pk);  // along is ignored for the tip
    CHECK(pk.m == 3);
    CHECK(pk.link == n - 1);
    CHECK(pk.along == model.L()(n - 1));
    CHECK(pk.x.head<2>() == data.x);
    CHECK(MatX(pk.J.topRows<2>()) == MatX(data.J));
    CHECK(MatX(pk.Jd.topRows<2>()) == MatX(data.Jd));
    CHECK(pk.Jdqd.head<2>() == data.Jdqd);
    // phi_n = q_1 + ... + q_n: its row of J is all ones, Jd's is zero
    CHECK(pk.x(2) == Approx(q.sum()).epsilon(1e-15));
    CHECK(pk.xd(2) == Approx(qd.sum()).epsilon(1e-15));
    CHECK(pk.J.row(2) == Eigen::RowVectorXd::Ones(n));
    CHECK(pk.Jd.row(2).isZero(0));
    CHECK(pk.Jdqd(2) == 0.0);
    // the reference overload reads link, along and orientation from a TaskReference
    nrplanar::TaskReference<double> r;
    r.link = n / 2;
    r.along = 0.25;
    nrplanar::point_kinematics(model, data, qd, r, pk);
    CHECK(pk.m == 2);
    CHECK(close(pk.x.head<2>(), point_ref(model, q, n / 2, 0.25), 1e-13, "point x vs sum of links", 1.0));
  }
}

TEST_CASE("point_kinematics: fixed N equals dynamic N, float is close, AutoDiff differentiates it") {
  std::mt19937 rng(73);
  const Modeld model = random_model(4, rng);
  const auto fmodel = fixed<4>(model);
  const VecX q = uniform(4, -3, 3, rng), qd = uniform(4, -2, 2, rng);
  Data<double> data(model);
  Data<double, 4> fdata(fmodel);
  PointKinematics<double> pk(model);
  PointKinematics<double, 4> fpk(fmodel);
  nrplanar::fast_kinematics(model, data, q, qd);
  nrplanar::fast_kinematics(fmodel, fdata, Eigen::Vector4d(q), Eigen::Vector4d(qd));
  nrplanar::point_kinematics(model, data, qd, 2, 0.3, true, pk);
  nrplanar::point_kinematics(fmodel, fdata, Eigen::Vector4d(qd), 2, 0.3, true, fpk);
  CHECK(pk.x == fpk.x);
  CHECK(MatX(pk.J) == MatX(fpk.J));
  CHECK(MatX(pk.Jd) == MatX(fpk.Jd));
  CHECK(pk.Jdqd == fpk.Jdqd);

  const nrplanar::Model<float> mf = model.cast<float>();
  Data<float> dataf(mf);
  PointKinematics<float> pkf(mf);
  nrplanar::fast_kinematics(mf, dataf, Eigen::VectorXf(q.cast<float>()), Eigen::VectorXf(qd.cast<float>()));
  nrplanar::point_kinematics(mf, dataf, Eigen::VectorXf(qd.cast<float>()), 2, 0.3f, true, pkf);
  CHECK((pkf.J.cast<double>() - pk.J).cwiseAbs().maxCoeff() <= 1e-5);

  // along q + t qd, the AutoDiff derivative of the point's position is its velocity, that of J is Jd
  const auto amodel = model.cast<AD1>();
  Data<AD1> adata(amodel);
  PointKinematics<AD1> apk(amodel);
  const auto aqd = constant(qd);
  nrplanar::fast_kinematics(amodel, adata, harness::along(q, qd), aqd);
  nrplanar::point_kinematics(amodel, adata, aqd, 2, AD1(0.3), true, apk);
  CHECK(close(derivatives(apk.x), MatX(pk.xd), 1e-13, "point x derivative vs xd (AutoDiff)", 1.0));
  CHECK(close(derivatives(apk.J), MatX(pk.Jd), 1e-13, "point J derivative vs Jd (AutoDiff)", 1.0));
}

TEST_CASE("point_kinematics refuses a link or distance that names no point of the arm") {
  std::mt19937 rng(74);
  const Modeld model = random_model(3, rng);
  Data<double> data(model);
  PointKinematics<double> pk(model);
  const VecX q = uniform(3, -3, 3, rng), qd = uniform(3, -2, 2, rng);
  nrplanar::fast_kinematics(model, data, q, qd);
  CHECK_THROWS_WITH(nrplanar::point_kinematics(model, data, qd, 3, 0.1, false, pk),
                    "link: must be -1 (the tip) or a link 0..2, got 3");
  CHECK_THROWS_AS(nrplanar::point_kinematics(model, data, qd, -2, 0.1, false, pk), nrplanar::ParameterError);
  CHECK_THROWS_WITH(nrplanar::point_kinematics(model, data, qd, 1, -0.1, false, pk),
                    "along: must be >= 0 and finite, got -0.1");
  CHECK_THROWS_WITH(nrplanar::point_kinematics(model, data, qd, 1, std::nan(""), false, pk),
                    Catch::Contains("along: must be >= 0 and finite"));
  const Modeld other = random_model(4, rng);
  PointKinematics<double> wrong(other);
  CHECK_THROWS_WITH(nrplanar::point_kinematics(model, data, qd, 1, 0.1, false, wrong),
                    Catch::Contains("out: was built for a model with 4 joints"));
}
