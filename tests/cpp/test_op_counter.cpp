// The operation-counting scalar: hand-derived counts of small expressions, the same values as double through
// kinmodel and dynmodel, and the closed-form operation counts of kinmodel and dynmodel derived loop by loop from
// include/nrplanar/{kinmodel,dynmodel}.hpp (an independent route to the numbers the bench prints).
#include <nrplanar/scalar/op_counter.hpp>

#include <catch2/catch.hpp>
#include <cstdint>
#include <nrplanar/nrplanar.hpp>
#include <random>
#include <thread>

using nrplanar::OpCounter;
using nrplanar::OpCounts;
using C = OpCounter;
using u64 = std::uint64_t;

namespace {
OpCounts counts(u64 add, u64 sub, u64 mul, u64 div, u64 neg = 0) {
  OpCounts c;
  c.add = add;
  c.sub = sub;
  c.mul = mul;
  c.div = div;
  c.neg = neg;
  return c;
}

// kinmodel, loop by loop (include/nrplanar/kinmodel.hpp):
//   eq. (2):  phi += q_i                          n add, n sin, n cos
//   eq. (3):  x_i += L_i c_i, y_i += L_i s_i       2n mul, 2n add
//   eq. (5):  J = (-y_j, x_j), joints = x - r_j     n neg, 2n sub
//   eq. (6):  a += qd_k x_r, b += qd_k y_r (n^2)    2n^2 mul, 2n^2 add; Jd = (-a, -b): 2n neg
// so add = 2n^2 + 3n, sub = 2n, mul = 2n^2 + 2n, neg = 3n, sin = cos = n: flops = 4n^2 + 7n.
OpCounts kinmodel_counts(u64 n) {
  OpCounts c = counts(2 * n * n + 3 * n, 2 * n, 2 * n * n + 2 * n, 0, 3 * n);
  c.sin = n;
  c.cos = n;
  return c;
}

// detail::add_body for a body carried by m joints (include/nrplanar/dynmodel.hpp), with p = m(m+1)/2:
//   eq. (10):       JL = (p_y - C_y, C_x - p_x)                        2m sub
//   eqs. (13)-(14): a += qd_k (C_x - p_rx), b += ... (m^2 terms)        2m^2 sub, 2m^2 mul, 2m^2 add; 2m neg
//   eqs. (8), (11): Hjk = m (JLj.JLk) + I (p terms): 3 mul, 2 add; H(j,k) += : 1 add, H(k,j) += : m(m-1)/2 add
//   a = JLd qd:     2m mul, 2m add;  h_i += m JL_i.a: 3m mul, 2m add
OpCounts add_body_counts(u64 m) {
  const u64 p = m * (m + 1) / 2;
  return counts(2 * m * m + 3 * p + m * (m - 1) / 2 + 4 * m, 2 * m + 2 * m * m, 2 * m * m + 3 * p + 5 * m, 0, 2 * m);
}

// dynmodel = kinmodel + per link (com: 2 mul, 2 add; add_body(l + 1)) + add_body(n) for the load
//   + eq. (15): g_i = g0 (m_i lc_i + M_i l_i) c_i: 4 mul, 1 add per link; += g_{i+1}: n - 1 add; M += m_i: n add
OpCounts dynmodel_counts(u64 n) {
  OpCounts c = kinmodel_counts(n);
  auto plus = [&c](const OpCounts& b) {
    c.add += b.add;
    c.sub += b.sub;
    c.mul += b.mul;
    c.div += b.div;
    c.neg += b.neg;
  };
  for (u64 m = 1; m <= n; ++m) {
    plus(counts(2, 0, 2, 0));
    plus(add_body_counts(m));
  }
  plus(add_body_counts(n));
  plus(counts(3 * n - 1, 0, 4 * n, 0));
  return c;
}

// The same sums in closed form (sum m = n(n+1)/2, sum m^2 = n(n+1)(2n+1)/6), as flops only (m_load = 0):
//   add + sub + mul = 4n^2 + 7n (kin) + 4n (com) + sum_m [6m^2 + 6p + m(m-1)/2 + 11m] + 7n - 1 (g)
//   = (19 n^3 + 93 n^2 + 158 n - 6) / 6 after summing (p = m(m+1)/2)   [checked against the loop version below]
u64 dynmodel_flops_closed(u64 n) { return (19 * n * n * n + 93 * n * n + 158 * n - 6) / 6; }
// The load body, add_body(n): 6n^2 + 6p + n(n-1)/2 + 11n = (19 n^2 + 27 n) / 2 flops.
u64 load_body_flops(u64 n) { return (19 * n * n + 27 * n) / 2; }

template <int N>
nrplanar::Model<double, N> test_model(int n, double m_load) {
  using V = Eigen::Matrix<double, N, 1>;
  using M = Eigen::Matrix<double, N, N>;
  V L(n), Lc(n), m(n), I(n);
  for (int i = 0; i < n; ++i) {
    L(i) = 0.5 + 0.1 * i;
    Lc(i) = 0.4 * L(i);
    m(i) = 1.0 + 0.2 * i;
    I(i) = 0.05 + 0.01 * i;
  }
  return nrplanar::Model<double, N>(L, Lc, m, I, M::Zero(n, n), m_load, 9.81);
}

template <int N>
void check_same_values(int n, double m_load) {
  const auto model = test_model<N>(n, m_load);
  const auto model_c = model.template cast<C>();
  nrplanar::Data<double, N> d(model);
  nrplanar::Data<C, N> dc(model_c);
  std::mt19937 rng(42 + n);
  std::uniform_real_distribution<double> u(-2, 2);
  Eigen::Matrix<double, N, 1> q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q(i) = u(rng);
    qd(i) = u(rng);
  }
  const Eigen::Matrix<C, N, 1> qc = q.template cast<C>(), qdc = qd.template cast<C>();
  nrplanar::dynmodel(model, d, q, qd);
  nrplanar::dynmodel(model_c, dc, qc, qdc);
  auto same = [](const auto& a, const auto& b) {
    REQUIRE(a.rows() == b.rows());
    REQUIRE(a.cols() == b.cols());
    for (Eigen::Index i = 0; i < a.rows(); ++i)
      for (Eigen::Index j = 0; j < a.cols(); ++j) CHECK(b(i, j).value() == Approx(a(i, j)).epsilon(1e-14).margin(1e-14));
  };
  same(d.x, dc.x);
  same(d.J, dc.J);
  same(d.Jd, dc.Jd);
  same(d.H, dc.H);
  same(d.h, dc.h);
  same(d.g, dc.g);
  same(d.joints, dc.joints);
}

template <int N>
OpCounts measure(int n, bool dyn, bool load) {
  const auto model_c = test_model<N>(n, load ? 0.7 : 0.0).template cast<C>();
  nrplanar::Data<C, N> dc(model_c);
  Eigen::Matrix<C, N, 1> q(n), qd(n);
  for (int i = 0; i < n; ++i) {
    q(i) = 0.1 * i + 0.3;
    qd(i) = 0.2 - 0.05 * i;
  }
  OpCounts::reset();
  if (dyn)
    nrplanar::dynmodel(model_c, dc, q, qd);
  else
    nrplanar::kinmodel(model_c, dc, q, qd);
  return OpCounts::snapshot();
}
}  // namespace

TEST_CASE("OpCounter: arithmetic of small expressions", "[op_counter]") {
  const C a(1.5), b(-2.0), c(4.0);
  OpCounts::reset();
  C r = a * b + c;
  CHECK(r.value() == Approx(1.0));
  CHECK(OpCounts::snapshot() == counts(1, 0, 1, 0));

  OpCounts::reset();
  r = (a - b) / c;
  CHECK(r.value() == Approx(0.875));
  CHECK(OpCounts::snapshot() == counts(0, 1, 0, 1));

  OpCounts::reset();
  r = -a;
  r += b;
  r -= c;
  r *= a;
  r /= b;
  CHECK(r.value() == Approx((-1.5 - 2.0 - 4.0) * 1.5 / -2.0));
  CHECK(OpCounts::snapshot() == counts(1, 1, 1, 1, 1));

  // mixed with double and int literals: the literal converts for free, the operation counts once
  OpCounts::reset();
  r = 2.0 * a + 1 - b / 4;
  CHECK(r.value() == Approx(4.5));
  CHECK(OpCounts::snapshot() == counts(1, 1, 1, 1));
  CHECK(OpCounts::snapshot().flops() == 4);

  // construction, copy, assignment and value() count nothing
  OpCounts::reset();
  C z(0), o = 1, w = z;
  w = o;
  CHECK(w.value() == 1.0);
  CHECK(static_cast<double>(w) == 1.0);
  CHECK(OpCounts::snapshot() == OpCounts());
}

TEST_CASE("OpCounter: elementary functions and comparisons", "[op_counter]") {
  const C x(0.3), y(-0.4);
  OpCounts::reset();
  {
    using std::cos;
    using std::sin;
    using std::sqrt;
    const C s = sqrt(x * x + y * y);
    CHECK(s.value() == Approx(0.5));
    const C t = sin(x) * cos(y) + cos(x) * sin(y);
    CHECK(t.value() == Approx(std::sin(-0.1)));
  }
  OpCounts e = counts(2, 0, 4, 0);
  e.sqrt = 1;
  e.sin = 2;
  e.cos = 2;
  CHECK(OpCounts::snapshot() == e);
  CHECK(OpCounts::snapshot().functions() == 5);
  CHECK(OpCounts::snapshot().total() == 11);

  OpCounts::reset();
  {
    using std::abs;
    using std::atan2;
    using std::exp;
    using std::log;
    using std::pow;
    CHECK(atan2(y, x).value() == Approx(std::atan2(-0.4, 0.3)));
    CHECK(abs(y).value() == Approx(0.4));
    CHECK(exp(x).value() == Approx(std::exp(0.3)));
    CHECK(log(x).value() == Approx(std::log(0.3)));
    CHECK(pow(x, C(2)).value() == Approx(0.09));
  }
  const OpCounts f = OpCounts::snapshot();
  CHECK(f.atan2 == 1);
  CHECK(f.abs == 1);
  CHECK(f.exp == 1);
  CHECK(f.log == 1);
  CHECK(f.pow == 1);
  CHECK(f.flops() == 0);

  OpCounts::reset();
  CHECK(y < x);
  CHECK(x >= y);
  CHECK(x != y);
  CHECK_FALSE(x == y);
  CHECK(OpCounts::snapshot().cmp == 4);
  CHECK(OpCounts::snapshot().flops() == 0);
}

TEST_CASE("OpCounter: Eigen expressions count exactly", "[op_counter]") {
  Eigen::Matrix<C, 3, 1> u(C(1), C(2), C(3)), v(C(4), C(5), C(6));
  OpCounts::reset();
  const C d = u.dot(v);  // 3 mul, 2 add
  CHECK(d.value() == 32.0);
  CHECK(OpCounts::snapshot() == counts(2, 0, 3, 0));

  Eigen::Matrix<C, 2, 2> A;
  A << C(1), C(2), C(3), C(4);
  const Eigen::Matrix<C, 2, 1> x(C(1), C(-1));
  OpCounts::reset();
  const Eigen::Matrix<C, 2, 1> y = A * x;  // 2 rows x (2 mul, 1 add)
  CHECK(y(0).value() == -1.0);
  CHECK(y(1).value() == -1.0);
  CHECK(OpCounts::snapshot() == counts(2, 0, 4, 0));

  OpCounts::reset();
  const Eigen::Matrix<C, 3, 1> w = u - 2.0 * v;  // 3 mul, 3 sub
  CHECK(w(2).value() == -9.0);
  CHECK(OpCounts::snapshot() == counts(0, 3, 3, 0));

  OpCounts::reset();
  CHECK(u.squaredNorm().value() == 14.0);  // 3 mul, 2 add
  CHECK(OpCounts::snapshot() == counts(2, 0, 3, 0));
  CHECK(Eigen::NumTraits<C>::epsilon().value() == std::numeric_limits<double>::epsilon());
}

TEST_CASE("OpCounter: counters are per thread and snapshots subtract", "[op_counter]") {
  OpCounts::reset();
  C a(1.0);
  a += 1.0;
  const OpCounts before = OpCounts::snapshot();
  std::thread t([] {
    OpCounts::reset();
    C b(2.0);
    for (int i = 0; i < 10; ++i) b = b * b;
    CHECK(OpCounts::snapshot().mul == 10);
  });
  t.join();
  CHECK(OpCounts::snapshot() == before);
  a = a * a;
  CHECK((OpCounts::snapshot() - before) == counts(0, 0, 1, 0));
}

TEST_CASE("OpCounter: kinmodel and dynmodel give the same values as on double", "[op_counter]") {
  for (int n : {1, 2, 3, 5, 8}) {
    check_same_values<Eigen::Dynamic>(n, 0.0);
    check_same_values<Eigen::Dynamic>(n, 0.7);
  }
  check_same_values<3>(3, 0.0);
  check_same_values<5>(5, 0.7);
}

TEST_CASE("OpCounter: kinmodel's operation count is 4n^2 + 7n flops, n sin, n cos", "[op_counter]") {
  for (int n : {1, 2, 3, 4, 5, 10, 20, 50, 100}) {
    INFO("n = " << n);
    const OpCounts c = measure<Eigen::Dynamic>(n, false, false);
    CHECK(c == kinmodel_counts(n));
    CHECK(c.flops() == u64(4 * n * n + 7 * n));
    CHECK(c.sin == u64(n));
    CHECK(c.cos == u64(n));
  }
  CHECK(measure<4>(4, false, false) == kinmodel_counts(4));
}

TEST_CASE("OpCounter: dynmodel's operation count matches the loop-by-loop derivation", "[op_counter]") {
  for (int n : {1, 2, 3, 4, 5, 10, 20, 50}) {
    INFO("n = " << n);
    const OpCounts c = measure<Eigen::Dynamic>(n, true, false);
    // dynmodel adds the load body even for m_load = 0, so that derivatives with respect to m_load survive
    CHECK(c == dynmodel_counts(n));
    CHECK(c.flops() == dynmodel_flops_closed(n) + load_body_flops(n));
    CHECK(measure<Eigen::Dynamic>(n, true, true).flops() == dynmodel_flops_closed(n) + load_body_flops(n));
    CHECK(c.sin == u64(n));
    CHECK(c.cos == u64(n));
    CHECK(c.sqrt == 0);
    CHECK(measure<Eigen::Dynamic>(n, true, true) == dynmodel_counts(n));
  }
  CHECK(measure<5>(5, true, false) == dynmodel_counts(5));
}
