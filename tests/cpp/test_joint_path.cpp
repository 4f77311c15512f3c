// The cubic spline path q(s): polynomials it must reproduce, C^2 continuity, the not-a-knot and natural end
// conditions, derivatives against finite differences, fixed N against dynamic N, the bisection and bad input.
#include <catch2/catch.hpp>
#include <nrplanar/timing/joint_path.hpp>

#include <random>

using nrplanar::JointPath;
using nrplanar::SplineEnd;
using VecX = Eigen::VectorXd;
using MatX = Eigen::MatrixXd;

namespace {
VecX random_knots(long k, std::mt19937& rng) {  // strictly increasing, spacings in [0.2, 2)
  std::uniform_real_distribution<double> d(0.2, 2.0);
  VecX s(k);
  s(0) = -1.3;
  for (long i = 1; i < k; ++i) s(i) = s(i - 1) + d(rng);
  return s;
}

// q_j(s) = sum_p coeff(p, j) s^p and its first two derivatives.
void poly(const MatX& coeff, double s, VecX& q, VecX& dq, VecX& ddq) {
  const long n = coeff.cols();
  q = dq = ddq = VecX::Zero(n);
  for (long p = 0; p < coeff.rows(); ++p) {
    q += coeff.row(p).transpose() * std::pow(s, p);
    if (p >= 1) dq += p * coeff.row(p).transpose() * std::pow(s, p - 1);
    if (p >= 2) ddq += p * (p - 1) * coeff.row(p).transpose() * std::pow(s, p - 2);
  }
}

MatX sample(const MatX& coeff, const VecX& s) {
  MatX Q(s.size(), coeff.cols());
  VecX q, dq, ddq;
  for (long i = 0; i < s.size(); ++i) {
    poly(coeff, s(i), q, dq, ddq);
    Q.row(i) = q.transpose();
  }
  return Q;
}
}  // namespace

TEST_CASE("not-a-knot reproduces a cubic exactly, k = 4..40, and the parabola and line for k = 3, 2") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> c(-1, 1);
  for (long k : {2L, 3L, 4L, 5L, 7L, 40L}) {
    const int degree = k >= 4 ? 3 : static_cast<int>(k) - 1;
    MatX coeff(degree + 1, 3);
    for (long i = 0; i < coeff.size(); ++i) coeff(i) = c(rng);
    const VecX s = random_knots(k, rng);
    const JointPath<double> path(s, sample(coeff, s));
    VecX q(3), dq(3), ddq(3), rq, rdq, rddq;
    std::uniform_real_distribution<double> where(s(0) - 0.5, s(k - 1) + 0.5);  // extrapolation too
    for (int trial = 0; trial < 50; ++trial) {
      const double x = where(rng);
      path.eval(x, q, dq, ddq);
      poly(coeff, x, rq, rdq, rddq);
      INFO("k = " << k << ", s = " << x);
      CHECK((q - rq).cwiseAbs().maxCoeff() < 1e-12 * (1 + rq.cwiseAbs().maxCoeff()));
      CHECK((dq - rdq).cwiseAbs().maxCoeff() < 1e-12 * (1 + rdq.cwiseAbs().maxCoeff()));
      CHECK((ddq - rddq).cwiseAbs().maxCoeff() < 1e-12 * (1 + rddq.cwiseAbs().maxCoeff()));
    }
  }
}

TEST_CASE("the spline interpolates, is C^2, and its derivatives match finite differences") {
  std::mt19937 rng(4);
  std::normal_distribution<double> y(0, 1);
  for (SplineEnd end : {SplineEnd::not_a_knot, SplineEnd::natural}) {
    const long k = 12;
    const VecX s = random_knots(k, rng);
    MatX Q(k, 4);
    for (long i = 0; i < Q.size(); ++i) Q(i) = y(rng);
    const JointPath<double> path(s, Q, end);
    VecX q(4), dq(4), ddq(4), qa(4), dqa(4), ddqa(4), qb(4), dqb(4), ddqb(4);
    for (long i = 0; i < k; ++i) {
      path.eval(s(i), q, dq, ddq);
      CHECK((q - Q.row(i).transpose()).cwiseAbs().maxCoeff() < 1e-13);
    }
    const double eps = 1e-9;
    for (long i = 1; i + 1 < k; ++i) {  // one-sided limits at the interior knots
      path.eval(s(i) - eps, qa, dqa, ddqa);
      path.eval(s(i) + eps, qb, dqb, ddqb);
      CHECK((qa - qb).cwiseAbs().maxCoeff() < 1e-5);
      CHECK((dqa - dqb).cwiseAbs().maxCoeff() < 1e-5);
      CHECK((ddqa - ddqb).cwiseAbs().maxCoeff() < 1e-5);
    }
    std::uniform_real_distribution<double> where(s(0), s(k - 1));
    const double h = 1e-5;
    for (int trial = 0; trial < 30; ++trial) {
      const double x = where(rng);
      path.eval(x, q, dq, ddq);
      path.eval(x - h, qa, dqa, ddqa);
      path.eval(x + h, qb, dqb, ddqb);
      if (path.interval(x - h) != path.interval(x + h)) continue;  // a knot in between: not smooth there
      CHECK(((qb - qa) / (2 * h) - dq).cwiseAbs().maxCoeff() < 1e-8);
      CHECK(((dqb - dqa) / (2 * h) - ddq).cwiseAbs().maxCoeff() < 1e-8);
    }
    if (end == SplineEnd::natural) {
      path.eval(s(0), q, dq, ddq);
      CHECK(ddq.cwiseAbs().maxCoeff() < 1e-12);
      path.eval(s(k - 1), q, dq, ddq);
      CHECK(ddq.cwiseAbs().maxCoeff() < 1e-12);
    } else {  // q'' is linear on each interval: its slope (6 c3) is the same on both sides of s_1 and s_{k-2}
      for (long i : {1L, k - 2}) {
        const double hl = s(i) - s(i - 1), hr = s(i + 1) - s(i);
        path.eval(s(i - 1) + 0.25 * hl, qa, dqa, ddqa);
        path.eval(s(i - 1) + 0.75 * hl, qb, dqb, ddqb);
        const VecX left = (ddqb - ddqa) / (0.5 * hl);
        path.eval(s(i) + 0.25 * hr, qa, dqa, ddqa);
        path.eval(s(i) + 0.75 * hr, qb, dqb, ddqb);
        const VecX right = (ddqb - ddqa) / (0.5 * hr);
        CHECK((left - right).cwiseAbs().maxCoeff() < 1e-10 * (1 + left.cwiseAbs().maxCoeff()));
      }
    }
  }
}

TEST_CASE("fixed N equals dynamic N, and the interval search equals a linear search") {
  std::mt19937 rng(5);
  std::normal_distribution<double> y(0, 1);
  const long k = 33;
  const VecX s = random_knots(k, rng);
  MatX Q(k, 3);
  for (long i = 0; i < Q.size(); ++i) Q(i) = y(rng);
  const JointPath<double> dyn(s, Q);
  const JointPath<double, 3> fix(s, Eigen::Matrix<double, Eigen::Dynamic, 3>(Q));
  std::uniform_real_distribution<double> where(s(0) - 1, s(k - 1) + 1);
  for (int trial = 0; trial < 200; ++trial) {
    const double x = trial < k ? s(trial) : where(rng);
    long linear = 0;
    while (linear < k - 2 && s(linear + 1) <= x) ++linear;
    CHECK(dyn.interval(x) == linear);
    VecX q(3), dq(3), ddq(3);
    Eigen::Vector3d qf, dqf, ddqf;
    dyn.eval(x, q, dq, ddq);
    fix.eval(x, qf, dqf, ddqf);
    CHECK((q - qf).cwiseAbs().maxCoeff() == 0);
    CHECK((ddq - ddqf).cwiseAbs().maxCoeff() == 0);
  }
}

TEST_CASE("a bad path is refused by name") {
  VecX s(3);  // not a comma-initialised temporary: GCC 12 then warns of an uninitialised copy
  s << 0.0, 1.0, 1.0;
  const MatX Q = MatX::Zero(3, 2);
  CHECK_THROWS_WITH(JointPath<double>(s, Q), Catch::Contains("s[2]: must be > s[1]"));
  CHECK_THROWS_WITH(JointPath<double>(VecX::LinSpaced(4, 0, 1), Q), Catch::Contains("expected 4 rows"));
  CHECK_THROWS_WITH(JointPath<double>(VecX::Zero(1), MatX::Zero(1, 2)), Catch::Contains("at least 2 waypoints"));
  MatX bad = MatX::Zero(3, 2);
  bad(1, 1) = std::nan("");
  CHECK_THROWS_WITH(JointPath<double>(VecX::LinSpaced(3, 0, 1), bad), Catch::Contains("Q[1, 1]: must be finite"));
  CHECK_THROWS_AS(JointPath<double>(s, Q), nrplanar::ParameterError);
}
