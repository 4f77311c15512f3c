// The operation-counting scalar: hand-derived counts of small expressions, the same values as double through
// kinmodel and dynmodel, and the closed-form operation counts of kinmodel, dynmodel and the recursive algorithms
// derived loop by loop from include/nrplanar/{kinmodel,dynmodel,rnea,aba,crba,derivatives}.hpp (an independent
// route to the numbers the bench prints).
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

// The recursive algorithms, loop by loop (flops only: + - * /; unary minus is not one). Shared pieces:
//   PlanarTransform::apply, apply_transpose: 5 mul 3 add = 8 each; rotate_block: 18 (cc, ss, cs: 3; 2cs b: 2;
//   m11, m22: 4 each; m12: 5); congruence_symmetric: 18 + r1, r2 (6) + m00 (6) + m01, m02 (4) = 34;
//   congruence_projected: 18 + d m12, d m22, (d d) m22 = 22; link_inertia: h = m lc, J = I + h lc = 3, and for the
//   last link the load (always added, also for m_load = 0): 1 + 2 + 3 = 6; LinkInertia::add_to: 5;
//   bias_force: 6 mul 1 add = 7; net_force: 11 mul 6 add = 17; diagonal B qd: n mul n add.
// rnea: forward per link: v = X v + S qd (9), a = X a + S qdd + qd v x S (8 + 1 + 4), link_inertia (3), net_force
//   (17) = 42; backward for links n-1..1: X^T F + f (11); so 42 n + 6 + 11 (n - 1) = 53 n - 5, plus 2 n for B qd.
std::uint64_t rnea_flops(std::uint64_t n) { return 53 * n - 5 + 2 * n; }
// aba: tau - B qd (2 n); pass 1 per link: v (9), c = qd v x S (2), link_inertia (3 + 6), bias_force (7) = 21;
//   pass 2 per link: link_inertia again (3 + 6), add_to (5), pA += (3), u_i, 1/D, U/D, u/D (5) = 16; for links
//   n..2 also a, b, e (6), pa (1 + 6 + 6), congruence_projected (22), X^T pa (8) = 49; pass 3 per link: X a (8),
//   + c (2), a0 (4), qdd (1) = 15; so 2n + 21 n + 16 n + 12 + 49 (n - 1) + 15 n = 103 n - 37.
std::uint64_t aba_flops(std::uint64_t n) { return 103 * n - 37; }
// crba: per link link_inertia (3 + 6 once) and add_to (5); links n-1..1 congruence_symmetric (34); the walk for
//   j = n-1..1 moves the n - j columns below (8 each: fx 3, fy 3, moment 2): 8 n (n - 1) / 2;
//   so 8 n + 6 + 34 (n - 1) + 4 n (n - 1) = 4 n^2 + 38 n - 28.
std::uint64_t crba_flops(std::uint64_t n) { return 4 * n * n + 38 * n - 28; }
// rnea_derivatives: rnea (53 n - 5 + 2 n); forward per link: the rotation to phi_i (6), u (4), w (8), v (5),
//   a (1 + 6 + 6), c (4), h, Jo (7), p += (4), I v (11), I a + v x* I v (19), beta (6) = 87, the load (10) once;
//   backward per link: the sums over j..n (9, links n-1..1), Y (11), Z (11), Ic S (4), gamma (4) = 30;
//   entries: n (n + 1) / 2 on and above the diagonal at 4 + 4, n (n - 1) / 2 below at 3 + 4, 2 u_j (2 n);
//   diagonal B: n. So 55 n - 5 + 87 n + 10 + 30 n + 9 (n - 1) + 4 n (n + 1) + 7 n (n - 1) / 2 + 2 n + n
//   = (15 n^2 + 369 n - 8) / 2.
std::uint64_t rnea_derivatives_flops(std::uint64_t n) { return (15 * n * n + 369 * n - 8) / 2; }
// aba_derivatives: aba (103 n - 37), rnea_derivatives, and the solve of 3 n right-hand sides: backward per link
//   1/D (1) and per right-hand side 14 (links n..2: u/D 2, pa 4, X^T 8) or 2 (link 1); forward per link and
//   right-hand side: X a (8), a0 (4), x (1) = 13. So 103 n - 37 + rnea_derivatives + n + 3 n (14 (n - 1) + 2)
//   + 39 n^2.
std::uint64_t aba_derivatives_flops(std::uint64_t n) {
  return 103 * n - 37 + rnea_derivatives_flops(n) + n + 3 * n * (14 * (n - 1) + 2) + 39 * n * n;
}

template <int N>
void check_recursive_counts(int n) {
  const auto model = nrplanar::Model<double, N>::uniform(n, 0.9, 1.3, 0.2, 0.4).template cast<C>();
  nrplanar::Data<C, N> data(model);
  Eigen::Matrix<C, N, 1> q(n);
  for (int i = 0; i < n; ++i) q(i) = C(0.1 * i - 0.4);
  const auto count = [&](auto&& run) {
    OpCounts::reset();
    run();
    const OpCounts c = OpCounts::snapshot();
    CHECK(c.sin == u64(n));
    CHECK(c.cos == u64(n));
    return c.flops();
  };
  INFO("n = " << n << (N == Eigen::Dynamic ? " (dynamic N)" : " (fixed N)"));
  CHECK(count([&] { nrplanar::rnea(model, data, q, q, q); }) == rnea_flops(n));
  CHECK(count([&] { nrplanar::aba(model, data, q, q, q); }) == aba_flops(n));
  CHECK(count([&] { nrplanar::crba(model, data, q); }) == crba_flops(n));
  CHECK(count([&] { nrplanar::rnea_derivatives(model, data, q, q, q); }) == rnea_derivatives_flops(n));
  OpCounts::reset();
  nrplanar::aba_derivatives(model, data, q, q, q);
  const OpCounts ad = OpCounts::snapshot();
  CHECK(ad.flops() == aba_derivatives_flops(n));
  CHECK(ad.sin == u64(2 * n));  // aba's and rnea_derivatives' own rnea
  CHECK(ad.div == u64(2 * n));  // one 1/D per link in aba and in the solve
}

TEST_CASE("OpCounter: rnea, aba, crba and the derivatives count as derived loop by loop", "[op_counter]") {
  for (int n : {1, 2, 3, 4, 5, 10, 20, 50}) check_recursive_counts<Eigen::Dynamic>(n);
  check_recursive_counts<1>(1);
  check_recursive_counts<4>(4);
}
