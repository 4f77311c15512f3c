/// @file task/spline_path.hpp
/// A path through given points with cubic splines between them, travelled at constant path velocity (paper Fig. 3).
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <string>

#include "../catalog.hpp"
#include "target.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of SplinePathTask.
template <typename Scalar>
struct SplinePathParams : TaskTarget<Scalar> {
  /// The path's points, one per column [m] (dim 2 x m).
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "path", "SplinePathTask",
      "A natural cubic spline through the points, travelled at the constant path velocity v with a smooth start "
      "and stop of t_ramp each (the paper's Fig. 3)."};
  Points points;            ///< [m] (2 x m)
  Scalar v = Scalar(0.5);   ///< [m/s]
  Scalar t_ramp = Scalar(0.2);  ///< [s]
  Scalar t0 = Scalar(0);    ///< [s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(NRPLANAR_FIELD(points, "m", "the path's points, at least two, consecutive ones distinct",
                                       catalog::any(), catalog::required),
                        NRPLANAR_FIELD(v, "m/s", "path velocity on the constant segment", catalog::positive()),
                        NRPLANAR_FIELD(t_ramp, "s", "duration of the smooth start and of the stop",
                                       catalog::nonnegative()),
                        NRPLANAR_FIELD(t0, "s", "start time of the motion")),
        TaskTarget<Scalar>::fields());
  }
  /// At least two points, consecutive ones distinct (and the target's rule, TaskTarget::check).
  void check(long n) const {
    TaskTarget<Scalar>::check(n);
    if (points.cols() < 2)
      throw ParameterError("points", "points: a path needs at least 2 points, got " + std::to_string(points.cols()));
    for (long k = 1; k < points.cols(); ++k)
      if (!(value_of((points.col(k) - points.col(k - 1)).norm()) > 0))
        throw ParameterError("points", "points[" + std::to_string(k) + "]: coincides with point " +
                                           std::to_string(k - 1), k);
  }
};

/// \brief A natural cubic spline p(u) through the points, re-parametrised by its arc length s and timed so that the
/// path velocity |xd_r| is v on the whole path except a smooth start and stop.
///
/// The spline parameter u is the cumulative chord length. The arc length s(u) is tabulated once (five-point
/// Gauss-Legendre on `kSub` sub-intervals of every segment); at call time u(s) is found by a binary search of that
/// table and a bisection-safeguarded Newton iteration inside one sub-interval, so a call costs O(log m) and
/// allocates nothing, and construction is O(m). The path velocity rises from 0 to v over `t_ramp` as
/// v sigma(t/t_ramp), sigma the quintic blend (s_dot and s_ddot continuous, s_ddot = 0 at rest), and falls the same
/// way before the end. A path shorter than v t_ramp gets a ramp of length/v instead (no constant segment).
template <typename Scalar>
class SplinePathTask {
 public:
  /// Its parameters: the points, path velocity, ramp time, start time, and the target point.
  using Params = SplinePathParams<Scalar>;
  /// A planar point or vector in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// The path's points, one per column [m] (dim 2 x m).
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  static constexpr int kSub = 16;  ///< arc-length sub-intervals per spline segment

  /// \throws ParameterError naming the parameter that fails its catalog check (or the point that repeats).
  explicit SplinePathTask(const Params& params)
      : p_((catalog::check(params), params)), P_(params.points), v_(params.v), ta_(params.t_ramp), t0_(params.t0) {
    const long m = P_.cols();
    u_.resize(m);
    u_(0) = Scalar(0);
    for (long k = 1; k < m; ++k) u_(k) = u_(k - 1) + (P_.col(k) - P_.col(k - 1)).norm();
    natural_spline();
    tabulate_arc_length();
    if (value_of(v_ * ta_) > value_of(length_)) ta_ = length_ / v_;
    T_ = length_ / v_ + ta_;
  }

  /// Writes the reference at time t [s] into ref: x, xd, xdd of the point, and the orientation part if any.
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    Scalar s, sd, sdd;
    timing(t - t0_, s, sd, sdd);
    const Scalar u = parameter_at(s);
    Vector2 p, dp, ddp;
    eval(u, p, dp, ddp);
    // x(s) = p(u(s)): x' = p'/|p'|, x'' = (p'' - (t.p'') t)/|p'|^2 with the unit tangent t = x'.
    const Scalar speed = dp.norm();
    const Vector2 tangent = dp / speed;
    const Vector2 curvature = (ddp - tangent.dot(ddp) * tangent) / (speed * speed);
    ref.x = p;
    ref.xd = sd * tangent;
    ref.xdd = sdd * tangent + sd * sd * curvature;
    p_.target(t, ref);
  }

  /// Arc length of the whole path [m].
  const Scalar& length() const { return length_; }
  /// End time of the motion, t0 + length/v + t_ramp [s].
  Scalar duration() const { return t0_ + T_; }
  /// The ramp time actually used [s] (shortened for a short path).
  const Scalar& ramp() const { return ta_; }
  /// Arc length from the start to point k [m]: the path passes through point k at that s.
  Scalar arc_length_at_point(long k) const { return cum_(k * kSub); }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// Time at which the reference passes arc length s [s].
  Scalar time_at(const Scalar& s) const {
    // s(t) is monotone; bisection on the timing law is enough for this seldom-used query.
    Scalar lo(0), hi = T_;
    for (int it = 0; it < 200; ++it) {
      const Scalar mid = (lo + hi) / Scalar(2);
      Scalar sm, sd, sdd;
      timing(mid, sm, sd, sdd);
      if (value_of(sm) < value_of(s)) lo = mid; else hi = mid;
    }
    return t0_ + (lo + hi) / Scalar(2);
  }

 private:
  // Second derivatives M_k of the natural spline (M_0 = M_{m-1} = 0) by the Thomas algorithm, per coordinate.
  void natural_spline() {
    const long m = P_.cols();
    M_ = Points::Zero(2, m);
    if (m < 3) return;
    const long k = m - 2;  // unknowns M_1 .. M_{m-2}
    Eigen::Matrix<Scalar, Eigen::Dynamic, 1> diag(k), upper(k);
    Points rhs(2, k);
    for (long i = 1; i <= k; ++i) {
      const Scalar h0 = u_(i) - u_(i - 1), h1 = u_(i + 1) - u_(i);
      diag(i - 1) = Scalar(2) * (h0 + h1);
      upper(i - 1) = h1;
      rhs.col(i - 1) = Scalar(6) * ((P_.col(i + 1) - P_.col(i)) / h1 - (P_.col(i) - P_.col(i - 1)) / h0);
    }
    for (long i = 1; i < k; ++i) {  // the lower diagonal entry of row i is h0 of row i = upper(i - 1)
      const Scalar w = upper(i - 1) / diag(i - 1);
      diag(i) -= w * upper(i - 1);
      rhs.col(i) -= w * rhs.col(i - 1);
    }
    M_.col(k) = rhs.col(k - 1) / diag(k - 1);
    for (long i = k - 2; i >= 0; --i) M_.col(i + 1) = (rhs.col(i) - upper(i) * M_.col(i + 2)) / diag(i);
  }

  // The segment k with u_k <= u <= u_{k+1} (the first one for u at a knot), by bisection: O(log m).
  long segment_of(const Scalar& u) const {
    long lo = 0, hi = P_.cols() - 1;
    while (hi - lo > 1) {
      const long mid = (lo + hi) / 2;
      if (value_of(u) > value_of(u_(mid))) lo = mid; else hi = mid;
    }
    return lo;
  }

  void eval(const Scalar& u, Vector2& p, Vector2& dp, Vector2& ddp) const { eval_in(segment_of(u), u, p, dp, ddp); }

  void eval_in(long k, const Scalar& u, Vector2& p, Vector2& dp, Vector2& ddp) const {
    const Scalar h = u_(k + 1) - u_(k);
    const Scalar a = (u_(k + 1) - u) / h, b = (u - u_(k)) / h;
    const auto M0 = M_.col(k), M1 = M_.col(k + 1);
    const auto P0 = P_.col(k), P1 = P_.col(k + 1);
    p = a * P0 + b * P1 + ((a * a * a - a) * M0 + (b * b * b - b) * M1) * (h * h / Scalar(6));
    dp = (P1 - P0) / h + ((Scalar(1) - Scalar(3) * a * a) * M0 + (Scalar(3) * b * b - Scalar(1)) * M1) * (h / Scalar(6));
    ddp = a * M0 + b * M1;
  }

  Scalar speed(long k, const Scalar& u) const {
    Vector2 p, dp, ddp;
    eval_in(k, u, p, dp, ddp);
    return dp.norm();
  }

  // Arc length from ua to ub inside spline segment k, 5-point Gauss-Legendre.
  Scalar gauss5(long k, const Scalar& ua, const Scalar& ub) const {
    static const double xg[5] = {0.0, -0.5384693101056831, 0.5384693101056831, -0.9061798459386640,
                                 0.9061798459386640};
    static const double wg[5] = {0.5688888888888889, 0.4786286704993665, 0.4786286704993665, 0.2369268850561891,
                                 0.2369268850561891};
    const Scalar mid = (ua + ub) / Scalar(2), half = (ub - ua) / Scalar(2);
    Scalar sum(0);
    for (int i = 0; i < 5; ++i) sum += Scalar(wg[i]) * speed(k, mid + half * Scalar(xg[i]));
    return half * sum;
  }

  void tabulate_arc_length() {
    const long segs = P_.cols() - 1;
    ut_.resize(segs * kSub + 1);
    cum_.resize(segs * kSub + 1);
    ut_(0) = Scalar(0);
    cum_(0) = Scalar(0);
    for (long k = 0; k < segs; ++k)
      for (int j = 0; j < kSub; ++j) {
        const long i = k * kSub + j;
        ut_(i + 1) = u_(k) + (u_(k + 1) - u_(k)) * Scalar(j + 1) / Scalar(kSub);
        cum_(i + 1) = cum_(i) + gauss5(k, ut_(i), ut_(i + 1));
      }
    length_ = cum_(segs * kSub);
  }

  // u(s): the table interval that holds s, then Newton on s_a + gauss5(u_a, u) = s, kept inside the interval.
  Scalar parameter_at(const Scalar& s_in) const {
    Scalar s = s_in;
    if (value_of(s) <= 0) return Scalar(0);
    if (value_of(s) >= value_of(length_)) return u_(u_.size() - 1);
    long lo = 0, hi = cum_.size() - 1;
    while (hi - lo > 1) {
      const long mid = (lo + hi) / 2;
      if (value_of(cum_(mid)) <= value_of(s)) lo = mid; else hi = mid;
    }
    const long seg = lo / kSub;
    Scalar a = ut_(lo), b = ut_(hi);
    Scalar u = a + (b - a) * (s - cum_(lo)) / (cum_(hi) - cum_(lo));
    for (int it = 0; it < 30; ++it) {
      const Scalar f = cum_(lo) + gauss5(seg, ut_(lo), u) - s;
      if (value_of(f) > 0) b = u; else a = u;
      Scalar next = u - f / speed(seg, u);
      if (!(value_of(next) > value_of(a) && value_of(next) < value_of(b))) next = (a + b) / Scalar(2);
      using std::abs;
      const bool done = value_of(abs(next - u)) <= 1e-15 * value_of(u_(u_.size() - 1));
      u = next;
      if (done) break;
    }
    return u;
  }

  // Timing law s(t) on [0, T]: quintic-blended ramp of the path velocity, constant v between the ramps.
  void timing(const Scalar& t, Scalar& s, Scalar& sd, Scalar& sdd) const {
    const double tv = value_of(t), ta = value_of(ta_), T = value_of(T_);
    if (tv <= 0) {
      s = Scalar(0); sd = Scalar(0); sdd = Scalar(0);
    } else if (tv >= T) {
      s = length_; sd = Scalar(0); sdd = Scalar(0);
    } else if (tv < ta) {
      ramp(t, s, sd, sdd);
    } else if (tv > T - ta) {
      ramp(T_ - t, s, sd, sdd);
      s = length_ - s;
      sdd = -sdd;
    } else {
      s = v_ * ta_ / Scalar(2) + v_ * (t - ta_);
      sd = v_;
      sdd = Scalar(0);
    }
  }

  // s_dot = v sigma(t/ta) with sigma the quintic blend; s is its integral, v ta (5/2 tau^4 - 3 tau^5 + tau^6).
  void ramp(const Scalar& t, Scalar& s, Scalar& sd, Scalar& sdd) const {
    const Scalar tau = t / ta_;
    Scalar sig, dsig, ddsig;
    detail::quintic_blend(tau, sig, dsig, ddsig);
    const Scalar t4 = tau * tau * tau * tau;
    s = v_ * ta_ * t4 * (Scalar(2.5) - Scalar(3) * tau + tau * tau);
    sd = v_ * sig;
    sdd = v_ * dsig / ta_;
  }

  Params p_;
  Points P_, M_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> u_, ut_, cum_;
  Scalar v_, ta_, t0_, T_{0}, length_{0};
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
