// The vectorised sin and cos of sincos.hpp against libm: random angles of every magnitude up to the polynomial
// route's limit, the multiples of pi/2 and pi/4 where the quadrant and the reduction change, the angles beyond it
// (libm), NaN and infinities, every length 1..19 (vector lanes and the scalar tail), expressions, float and
// AutoDiff (which take libm).
#include <catch2/catch.hpp>
#include <nrplanar/sincos.hpp>

#include <cmath>
#include <limits>
#include <random>
#include <unsupported/Eigen/AutoDiff>

using nrplanar::detail::sincos;
using VecX = Eigen::VectorXd;

namespace {
/// The largest error of sincos(x) against std::sin, std::cos: absolute, and in ulp of the exact value where that
/// is not tiny (|value| >= 1e-3, away from the zeros, where an absolute error says more).
struct Errors {
  double abs = 0, ulp = 0;
};

Errors errors(const VecX& x) {
  VecX s(x.size()), c(x.size());
  sincos(x, s, c);
  Errors e;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    for (const auto& [got, want] : {std::pair(s(i), std::sin(x(i))), std::pair(c(i), std::cos(x(i)))}) {
      const double d = std::abs(got - want);
      e.abs = std::max(e.abs, d);
      if (std::abs(want) >= 1e-3) {
        const double ulp = std::nextafter(std::abs(want), 2.0) - std::abs(want);
        e.ulp = std::max(e.ulp, d / ulp);
      }
    }
  }
  return e;
}
}  // namespace

TEST_CASE("sincos: within 2 ulp of libm for random angles up to 1e6 rad") {
  std::mt19937_64 rng(17);
  for (double range : {0.7, 3.2, 10.0, 100.0, 1e4, 1e6}) {
    std::uniform_real_distribution<double> u(-range, range);
    VecX x(100000);
    for (auto& v : x) v = u(rng);
    const Errors e = errors(x);
    INFO("|x| <= " << range);
    CHECK(e.ulp <= 2.0);
    CHECK(e.abs <= 2.3e-16);  // 2^-52: two ulp of 1
  }
}

TEST_CASE("sincos: the multiples of pi/4 and pi/2, ties of the reduction and the signs of every quadrant") {
  VecX x(4 * 2001);
  for (int k = -1000; k <= 1000; ++k)
    for (int j = 0; j < 4; ++j) {
      // k pi/4 and its neighbours one ulp away: quadrant boundaries (odd k) and exact multiples of pi/2 (even k)
      const double a = k * M_PI / 4;
      const double v[4] = {a, std::nextafter(a, 1e300), std::nextafter(a, -1e300), a + 1e-9};
      x(4 * (k + 1000) + j) = v[j];
    }
  const Errors e = errors(x);
  CHECK(e.ulp <= 2.0);
  CHECK(e.abs <= 2.3e-16);
  VecX s(4), c(4);
  sincos(VecX((VecX(4) << 0.0, M_PI / 2, M_PI, -M_PI / 2).finished()), s, c);
  CHECK(s(0) == 0.0);
  CHECK(c(0) == 1.0);
  CHECK(s(1) == 1.0);
  CHECK(std::abs(c(1)) <= 1e-16);
  CHECK(std::abs(s(2)) <= 2e-16);
  CHECK(c(2) == -1.0);
  CHECK(s(3) == -1.0);
}

TEST_CASE("sincos: beyond the polynomial's range, NaN and infinities are libm's") {
  const double inf = std::numeric_limits<double>::infinity(), nan = std::numeric_limits<double>::quiet_NaN();
  VecX x(8);
  x << 0.3, 1e6 + 1, -2e7, 1e300, inf, -inf, nan, -1.0;
  VecX s(8), c(8);
  sincos(x, s, c);
  for (int i : {0, 1, 2, 3, 7}) {
    CHECK(std::abs(s(i) - std::sin(x(i))) <= 2.3e-16);
    CHECK(std::abs(c(i) - std::cos(x(i))) <= 2.3e-16);
  }
  for (int i : {1, 2, 3}) {  // libm's own values, bit for bit
    CHECK(s(i) == std::sin(x(i)));
    CHECK(c(i) == std::cos(x(i)));
  }
  for (int i : {4, 5, 6}) {
    CHECK(std::isnan(s(i)));
    CHECK(std::isnan(c(i)));
  }
}

TEST_CASE("sincos: every length, expressions, fixed sizes, float and AutoDiff") {
  std::mt19937_64 rng(18);
  std::uniform_real_distribution<double> u(-7, 7);
  for (int n = 1; n <= 19; ++n) {
    VecX x(n);
    for (auto& v : x) v = u(rng);
    INFO("n = " << n);
    const Errors e = errors(x);
    CHECK(e.ulp <= 2.0);
    VecX s(n), c(n), s2(n), c2(n);
    sincos(x, s, c);
    sincos(2.0 * x - x, s2, c2);  // an expression: the same values
    CHECK(s2 == s);
    CHECK(c2 == c);
  }
  Eigen::Matrix<double, 5, 1> x5, s5, c5;
  x5 << 0.1, -2.0, 3.5, 6.0, -0.7;
  sincos(x5, s5, c5);
  VecX s(5), c(5);
  sincos(VecX(x5), s, c);
  CHECK(VecX(s5) == s);
  CHECK(VecX(c5) == c);

  Eigen::Matrix<float, 3, 1> xf(0.5f, -1.5f, 2.5f), sf, cf;
  sincos(xf, sf, cf);
  for (int i = 0; i < 3; ++i) {
    CHECK(sf(i) == std::sin(xf(i)));
    CHECK(cf(i) == std::cos(xf(i)));
  }
  using AD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 1, 1>>;
  Eigen::Matrix<AD, 2, 1> xa, sa, ca;
  xa << AD(0.4, Eigen::Matrix<double, 1, 1>(1.0)), AD(-2.0, Eigen::Matrix<double, 1, 1>(1.0));
  sincos(xa, sa, ca);
  for (int i = 0; i < 2; ++i) {
    CHECK(sa(i).value() == std::sin(xa(i).value()));
    CHECK(sa(i).derivatives()(0) == Approx(std::cos(xa(i).value())).epsilon(1e-15));
    CHECK(ca(i).derivatives()(0) == Approx(-std::sin(xa(i).value())).epsilon(1e-15));
  }
}
