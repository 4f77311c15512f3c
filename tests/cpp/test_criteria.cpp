// Performance criteria: values against independent formulas (SVD, closed forms), gradients against central
// finite differences of the values.
#include <catch2/catch.hpp>

#include <cmath>
#include <iostream>
#include <random>

#include <nrplanar/nrplanar.hpp>
#include <nrplanar/criteria.hpp>

#include "harness.hpp"

using namespace nrplanar;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

template <typename C>
double fd_mismatch(C& c, const VectorXd& q) {
  const long n = q.size();
  VectorXd grad(n);
  c.gradient(q, grad);
  VectorXd fd(n);
  const double h = 1e-6;
  for (long k = 0; k < n; ++k) {
    VectorXd qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    fd(k) = (c.value(qp) - c.value(qm)) / (2 * h);
  }
  return (grad - fd).norm() / (1 + fd.norm());
}

MatrixXd jacobian_fd(const Modeld& model, const VectorXd& q) {
  // the Jacobian by differences of the summed link vectors: independent of kinmodel
  MatrixXd J(2, q.size());
  const double h = 1e-7;
  for (long k = 0; k < q.size(); ++k) {
    VectorXd qp = q, qm = q;
    qp(k) += h;
    qm(k) -= h;
    J.col(k) = (harness::joint<double>(model, qp, model.n()) - harness::joint<double>(model, qm, model.n())) / (2 * h);
  }
  return J;
}

}  // namespace

TEST_CASE("manipulability: closed form for 2-R, SVD in general, gradient") {
  const Modeld two(Eigen::Vector2d(0.7, 0.4), Eigen::Vector2d(0.3, 0.2), Eigen::Vector2d(1, 1), Eigen::Vector2d(0.1, 0.1));
  Manipulability<double> m2(two);
  for (double q2 : {0.3, 1.2, -2.0}) {
    VectorXd q(2);
    q << 0.4, q2;
    CHECK(m2.value(q) == Approx(0.7 * 0.4 * std::abs(std::sin(q2))).epsilon(1e-12));  // l1 l2 |sin q2|
  }
  std::mt19937 rng(1);
  double worst = 0;
  for (int n : {2, 3, 5, 9}) {
    const Modeld model = harness::random_model(n, rng);
    Manipulability<double> m(model);
    for (int trial = 0; trial < 4; ++trial) {
      const VectorXd q = harness::random_vector(n, rng);
      const Eigen::JacobiSVD<MatrixXd> svd(jacobian_fd(model, q));
      CHECK(m.value(q) == Approx(svd.singularValues().prod()).epsilon(1e-6));
      worst = std::max(worst, fd_mismatch(m, q));
    }
  }
  std::cout << "manipulability gradient vs finite differences: " << worst << "\n";
  CHECK(worst <= 1e-6);
}

TEST_CASE("condition number: SVD, gradient") {
  std::mt19937 rng(2);
  double worst = 0;
  for (int n : {2, 4, 7}) {
    const Modeld model = harness::random_model(n, rng);
    ConditionNumber<double> c(model);
    for (int trial = 0; trial < 4; ++trial) {
      const VectorXd q = harness::random_vector(n, rng);
      const Eigen::JacobiSVD<MatrixXd> svd(jacobian_fd(model, q));
      CHECK(c.value(q) == Approx(svd.singularValues()(0) / svd.singularValues()(1)).epsilon(1e-6));
      worst = std::max(worst, fd_mismatch(c, q));
    }
  }
  std::cout << "condition-number gradient vs finite differences: " << worst << "\n";
  CHECK(worst <= 1e-5);
}

TEST_CASE("dynamic manipulability: sqrt(det(J H^-2 J^T)), gradient, with and without a tip load") {
  std::mt19937 rng(3);
  double worst = 0;
  for (int n : {2, 3, 6}) {
    for (bool extras : {false, true}) {
      const Modeld model = harness::random_model(n, rng, extras);
      DynamicManipulability<double> d(model);
      Data<double> data(model);
      for (int trial = 0; trial < 3; ++trial) {
        const VectorXd q = harness::random_vector(n, rng);
        dynmodel(model, data, q, VectorXd::Zero(n));
        const MatrixXd Hinv = data.H.inverse();
        const MatrixXd A = data.J * Hinv * Hinv * data.J.transpose();
        CHECK(d.value(q) == Approx(std::sqrt(A.determinant())).epsilon(1e-10));
        worst = std::max(worst, fd_mismatch(d, q));
      }
    }
  }
  std::cout << "dynamic-manipulability gradient vs finite differences: " << worst << "\n";
  CHECK(worst <= 1e-6);
}

TEST_CASE("joint-limit distance: value and gradient") {
  VectorXd lo(3), hi(3), q(3);
  lo << -1, -2, 0;
  hi << 1, 2, 3;
  q << 0.5, -1.0, 2.0;
  const Modeld arm = Modeld::uniform(3);
  JointLimitDistanceParams<double> limits;
  limits.q_min = lo;
  limits.q_max = hi;
  JointLimitDistance<double> j(arm, limits);
  const double expected = (0.25 * 0.25 + 0.25 * 0.25 + (0.5 / 3) * (0.5 / 3)) / 6;
  CHECK(j.value(q) == Approx(expected).epsilon(1e-14));
  CHECK(j.value((lo + hi) / 2) == 0.0);
  CHECK(fd_mismatch(j, q) <= 1e-8);
  std::swap(limits.q_min, limits.q_max);
  CHECK_THROWS_WITH(JointLimitDistance<double>(arm, limits), Catch::Contains("q_max[0]: must exceed q_min[0]"));
  limits.q_min = VectorXd::Constant(2, -1.0);  // two limits for a 3-R arm
  CHECK_THROWS_WITH(JointLimitDistance<double>(arm, limits), Catch::Contains("q_min: expected 3 entries"));
}

TEST_CASE("at and near a singularity the criteria stay finite or refuse clearly") {
  // The stretched arm, along x and turned, is singular exactly in floating point: w = 0, the minimum of w >= 0.
  const Modeld arm = Modeld::uniform(3, 0.7);
  Manipulability<double> man(arm);
  DynamicManipulability<double> dyn(arm);
  ConditionNumber<double> cond(arm);
  VectorXd grad(3);
  for (const VectorXd& q : {VectorXd(VectorXd::Zero(3)), VectorXd((VectorXd(3) << 0.3, 0.0, 0.0).finished())}) {
    CHECK(man.gradient(q, grad) == 0.0);
    CHECK(grad.isZero(0.0));  // Clarke's generalised gradient at a minimum contains 0
    CHECK(dyn.gradient(q, grad) == 0.0);
    CHECK(grad.isZero(0.0));
    CHECK(std::isinf(cond.value(q)));
    CHECK_THROWS_AS(cond.gradient(q, grad), SingularityError);
  }
  // Just off the singularity the adjugate form keeps the gradient finite and right: the manipulability of a
  // stretched-then-bent 3-R arm against differences along a path that does not cross w = 0.
  VectorXd q(3);
  q << 0.2, 1e-5, 2e-5;
  const double w = man.gradient(q, grad);
  CHECK(w > 0);
  CHECK(grad.allFinite());
  CHECK(fd_mismatch(man, q) <= 1e-4);  // |sin q_k| is smooth on each side of 0 at this resolution
}
