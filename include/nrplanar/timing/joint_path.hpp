/// @file timing/joint_path.hpp
/// A path q(s) through waypoints, one cubic spline per coordinate: the geometric path that time-optimal timing
/// parameterises (joint angles; with N = 2 also a tip path in the plane).
#pragma once

#include <nrplanar/abi.hpp>

#include <string>

#include <Eigen/Dense>

#include "../scalar.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The end conditions of a cubic spline.
enum class SplineEnd {
  not_a_knot,  ///< the third derivative is continuous at the second and the last-but-one knot (scipy's default)
  natural,     ///< q'' = 0 at both ends
};

/// \brief q(s) through waypoints Q_k at increasing s_k, a cubic polynomial per interval and coordinate, C^2 at
/// the knots (de Boor, A Practical Guide to Splines, ch. IV, slope form).
///
/// The knot slopes m_k = q'(s_k) solve the tridiagonal system of C^2 continuity,
/// h_k m_{k-1} + 2 (h_{k-1} + h_k) m_k + h_{k-1} m_{k+1} = 3 (h_k d_{k-1} + h_{k-1} d_k), with h_k = s_{k+1} - s_k and
/// the chord slopes d_k = (Q_{k+1} - Q_k)/h_k, closed by the end conditions. Not-a-knot, combined with the first
/// continuity row: h_1 m_0 + (h_0 + h_1) m_1 = (h_1 (3 h_0 + 2 h_1) d_0 + h_0^2 d_1)/(h_0 + h_1), mirrored at the end;
/// with 3 waypoints it is the parabola through them, with 2 the straight line. The system is solved by Thomas'
/// algorithm; no pivoting is needed: by induction every pivot of an interior row is >= 2 h_{k-1} + h_k, and the
/// end rows' pivots stay > 0.
/// Outside [s_0, s_{k-1}] the end polynomials are continued. Evaluation finds the interval by bisection, O(log k).
/// \tparam N number of coordinates at compile time, or Eigen::Dynamic.
template <typename Scalar, int N = Eigen::Dynamic>
class JointPath {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;                         ///< one point of the path (dim n)
  using Knots = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;             ///< (dim k)
  using Waypoints = Eigen::Matrix<Scalar, Eigen::Dynamic, N>;         ///< one waypoint per row (dim k x n)
  using Coefficients = Eigen::Matrix<Scalar, N, Eigen::Dynamic>;      ///< one interval per column (dim n x (k-1))

  /// \param s    path parameters of the waypoints, strictly increasing (dim k >= 2) [any unit, e.g. m or 1]
  /// \param Q    waypoints, row k at s_k (dim k x n) [rad for joint angles]
  /// \param end  the end conditions
  /// \throws ParameterError naming s or Q and the entry when sizes, order or finiteness are wrong.
  JointPath(const Knots& s, const Waypoints& Q, SplineEnd end = SplineEnd::not_a_knot) : s_(s) {
    const long k = s.size(), n = Q.cols();
    if (k < 2) detail::fail("s", "a path needs at least 2 waypoints, got " + std::to_string(k));
    if (Q.rows() != k)
      detail::fail("Q", "expected " + std::to_string(k) + " rows (one per entry of s), got " + std::to_string(Q.rows()));
    if (n < 1 || (N != Eigen::Dynamic && n != N)) detail::fail("Q", "expected " + std::to_string(N) + " columns");
    for (long i = 0; i < k; ++i) {
      if (!std::isfinite(value_of(s(i)))) detail::fail("s[" + std::to_string(i) + "]", "must be finite");
      if (i > 0 && !(value_of(s(i)) > value_of(s(i - 1))))
        detail::fail("s[" + std::to_string(i) + "]", "must be > s[" + std::to_string(i - 1) + "] = " +
                                                         detail::num(value_of(s(i - 1))) + ", got " +
                                                         detail::num(value_of(s(i))));
      for (long j = 0; j < n; ++j)
        if (!std::isfinite(value_of(Q(i, j))))
          detail::fail("Q[" + std::to_string(i) + ", " + std::to_string(j) + "]", "must be finite");
    }
    fit(Q, end);
  }

  int n() const { return static_cast<int>(c0_.rows()); }  ///< number of coordinates
  long waypoints() const { return s_.size(); }            ///< k
  const Scalar& s_begin() const { return s_(0); }         ///< s_0
  const Scalar& s_end() const { return s_(s_.size() - 1); }  ///< s_{k-1}
  const Knots& knots() const { return s_; }               ///< s (dim k)

  /// q(s), q'(s) = dq/ds and q''(s) into preallocated vectors (dim n each); allocation-free, O(log k).
  template <typename D0, typename D1, typename D2>
  void eval(const Scalar& s, Eigen::MatrixBase<D0>& q, Eigen::MatrixBase<D1>& dq, Eigen::MatrixBase<D2>& ddq) const {
    const long i = interval(s);
    const Scalar t = s - s_(i);
    q = c0_.col(i) + t * (c1_.col(i) + t * (c2_.col(i) + t * c3_.col(i)));
    dq = c1_.col(i) + t * (Scalar(2) * c2_.col(i) + Scalar(3) * t * c3_.col(i));
    ddq = Scalar(2) * c2_.col(i) + Scalar(6) * t * c3_.col(i);
  }

  /// q(s) (dim n).
  Vector operator()(const Scalar& s) const {
    Vector q(n()), dq(n()), ddq(n());
    eval(s, q, dq, ddq);
    return q;
  }

  /// The interval i with s_i <= s < s_{i+1}, clamped to [0, k-2] (bisection).
  long interval(const Scalar& s) const {
    long lo = 0, hi = s_.size() - 1;
    while (hi - lo > 1) {
      const long mid = (lo + hi) / 2;
      if (value_of(s_(mid)) <= value_of(s)) lo = mid; else hi = mid;
    }
    return lo;
  }

 private:
  // Knot slopes by Thomas' algorithm on the rows (lower l, diagonal d, upper u, right-hand side r), then the
  // Hermite coefficients of every interval: q = Q_i + m_i t + c2 t^2 + c3 t^3, t = s - s_i.
  void fit(const Waypoints& Q, SplineEnd end) {
    const long k = s_.size(), n = Q.cols();
    const Knots h = s_.tail(k - 1) - s_.head(k - 1);
    Waypoints d(k - 1, n);
    for (long i = 0; i + 1 < k; ++i) d.row(i) = (Q.row(i + 1) - Q.row(i)) / h(i);
    Knots l = Knots::Zero(k), dg = Knots::Ones(k), u = Knots::Zero(k);
    Waypoints r(k, n);
    for (long i = 1; i + 1 < k; ++i) {  // C^2 at the interior knots
      l(i) = h(i);
      dg(i) = Scalar(2) * (h(i - 1) + h(i));
      u(i) = h(i - 1);
      r.row(i) = Scalar(3) * (h(i) * d.row(i - 1) + h(i - 1) * d.row(i));
    }
    if (k == 2) {  // the straight line
      r.row(0) = d.row(0);
      r.row(1) = d.row(0);
    } else if (end == SplineEnd::natural) {  // q''(s_0) = 0: 2 m_0 + m_1 = 3 d_0, mirrored at the end
      dg(0) = Scalar(2);
      u(0) = Scalar(1);
      r.row(0) = Scalar(3) * d.row(0);
      l(k - 1) = Scalar(1);
      dg(k - 1) = Scalar(2);
      r.row(k - 1) = Scalar(3) * d.row(k - 2);
    } else if (k == 3) {  // the parabola: the mean of a linear q' over an interval is its chord slope
      u(0) = Scalar(1);
      r.row(0) = Scalar(2) * d.row(0);
      l(2) = Scalar(1);
      r.row(2) = Scalar(2) * d.row(1);
    } else {  // not-a-knot at s_1 and s_{k-2}, each combined with its neighbouring continuity row
      const Scalar h0 = h(0), h1 = h(1), a = h(k - 2), b = h(k - 3);
      dg(0) = h1;
      u(0) = h0 + h1;
      r.row(0) = (h1 * (Scalar(3) * h0 + Scalar(2) * h1) * d.row(0) + h0 * h0 * d.row(1)) / (h0 + h1);
      l(k - 1) = a + b;
      dg(k - 1) = b;
      r.row(k - 1) = (b * (Scalar(3) * a + Scalar(2) * b) * d.row(k - 2) + a * a * d.row(k - 3)) / (a + b);
    }
    for (long i = 1; i < k; ++i) {  // forward elimination
      const Scalar w = l(i) / dg(i - 1);
      dg(i) -= w * u(i - 1);
      r.row(i) -= w * r.row(i - 1);
    }
    Waypoints m(k, n);
    m.row(k - 1) = r.row(k - 1) / dg(k - 1);
    for (long i = k - 2; i >= 0; --i) m.row(i) = (r.row(i) - u(i) * m.row(i + 1)) / dg(i);
    c0_.resize(n, k - 1);
    c1_.resize(n, k - 1);
    c2_.resize(n, k - 1);
    c3_.resize(n, k - 1);
    for (long i = 0; i + 1 < k; ++i) {
      c0_.col(i) = Q.row(i).transpose();
      c1_.col(i) = m.row(i).transpose();
      c2_.col(i) = ((Scalar(3) * d.row(i) - Scalar(2) * m.row(i) - m.row(i + 1)) / h(i)).transpose();
      c3_.col(i) = ((m.row(i) + m.row(i + 1) - Scalar(2) * d.row(i)) / (h(i) * h(i))).transpose();
    }
  }

  Knots s_;
  Coefficients c0_, c1_, c2_, c3_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
