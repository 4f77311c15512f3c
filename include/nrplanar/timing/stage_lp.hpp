/// @file timing/stage_lp.hpp
/// The two-variable linear programs of reachability analysis (TOPP-RA), solved exactly without an LP library.
#pragma once

#include <nrplanar/abi.hpp>

#include <limits>

#include <Eigen/Dense>

#include "../scalar.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// \brief The admissible set of one TOPP-RA stage in (u, x) = (s_ddot, s_dot^2), and the extreme x in it.
///
/// Every constraint of the stage is a half-plane. A symmetric limit |A u + B x + C| <= l with A != 0 is an interval
/// of u, u in [c - w + q x, c + w + q x] (centre c = -C/A, half-width w = l/|A|, slope q = -B/A); any other half-plane
/// with a u term is a single line bounding u from above, u <= p + q x, or from below, u >= p + q x; one without a u
/// term is a bound on x. Optionally two more lines keep the next grid point inside its interval [x_lo', x_hi'] after
/// a step of length delta: x + 2 delta u in [x_lo', x_hi'].
/// For a fixed x the admissible u form the interval [L(x), U(x)], U the minimum of the upper lines (concave and
/// piecewise linear), L the maximum of the lower lines (convex), so the gap D(x) = U(x) - L(x) is concave and the
/// admissible x are the interval {D >= 0} within the x bounds. Its ends are found by Newton's method on D with the
/// slope of the active pair of lines: from the infeasible side every step stays on that side (the line of the
/// active pair lies above the concave D) and D is linear between kinks, so the iteration ends exactly, after a few
/// steps from a start at the asymptotic pair's root. Each step is one O(m) pass over the m lines.
template <typename Scalar>
struct StageLp {
  enum class Status { ok, unbounded, infeasible };
  /// Which line is active: an interval's upper or lower end, a single line, the next-point line, or none.
  enum class Source { interval, single, next, none };
  struct Line {
    Source source = Source::none;
    long index = -1;
  };
  using Map = Eigen::Map<const Eigen::Array<Scalar, Eigen::Dynamic, 1>>;

  const Scalar* c = nullptr;  ///< intervals u in [c - w + q x, c + w + q x], k < n_int
  const Scalar* w = nullptr;
  const Scalar* q = nullptr;
  long n_int = 0;
  const Scalar* up_p = nullptr;  ///< single upper lines u <= up_p[k] + up_q[k] x, k < n_up
  const Scalar* up_q = nullptr;
  const Scalar* lo_p = nullptr;  ///< single lower lines u >= lo_p[k] + lo_q[k] x, k < n_lo
  const Scalar* lo_q = nullptr;
  long n_up = 0, n_lo = 0;
  Scalar x_min = Scalar(0), x_max = inf();  ///< the bounds on x
  Scalar p_scale = Scalar(0), q_scale = Scalar(0);  ///< largest |intercept| and |slope|: the rounding scale
  bool has_next = false, has_next_up = false;  ///< with the next-point lines (the upper one when x_hi' is finite)
  Scalar next_up = Scalar(0), next_lo = Scalar(0), next_q = Scalar(0);  ///< x_hi'/(2 delta), x_lo'/(2 delta), -1/(2 delta)

  static Scalar inf() { return Scalar(std::numeric_limits<double>::infinity()); }

  /// Keeps the next grid point in [lo, hi] after a step of length delta.
  void set_next(const Scalar& lo, const Scalar& hi, const Scalar& delta) {
    has_next = true;
    has_next_up = hi < inf();
    next_up = has_next_up ? Scalar(hi / (Scalar(2) * delta)) : Scalar(0);
    next_lo = lo / (Scalar(2) * delta);
    next_q = Scalar(-1) / (Scalar(2) * delta);
    using std::abs;
    if (abs(next_up) > p_scale) p_scale = abs(next_up);
    if (abs(next_q) > q_scale) q_scale = abs(next_q);
  }

  /// U(x) and L(x), the bounds on u at x (+inf and -inf where nothing bounds u).
  void bounds(const Scalar& x, Scalar& U, Scalar& L) const {
    U = inf();
    L = -inf();
    if (n_int > 0) {
      const auto v = Map(c, n_int) + Map(q, n_int) * x;
      U = (v + Map(w, n_int)).minCoeff();
      L = (v - Map(w, n_int)).maxCoeff();
    }
    if (n_up > 0) {
      const Scalar m = (Map(up_p, n_up) + Map(up_q, n_up) * x).minCoeff();
      if (m < U) U = m;
    }
    if (n_lo > 0) {
      const Scalar m = (Map(lo_p, n_lo) + Map(lo_q, n_lo) * x).maxCoeff();
      if (m > L) L = m;
    }
    if (has_next) {
      const Scalar a = next_up + next_q * x, b = next_lo + next_q * x;
      if (has_next_up && a < U) U = a;
      if (b > L) L = b;
    }
  }

  /// True when some u is admissible at x (to rounding).
  bool admits(const Scalar& x) const {
    Scalar U, L;
    bounds(x, U, L);
    return x >= x_min && x <= x_max && admissible(x, U, L);
  }

  /// The lines that give U(x) and L(x).
  void active(const Scalar& x, Line& up, Line& lo) const {
    Scalar U = inf(), L = -inf();
    up = lo = Line{};
    for (long k = 0; k < n_int; ++k) {
      const Scalar v = c[k] + q[k] * x;
      if (v + w[k] < U) { U = v + w[k]; up = {Source::interval, k}; }
      if (v - w[k] > L) { L = v - w[k]; lo = {Source::interval, k}; }
    }
    for (long k = 0; k < n_up; ++k)
      if (up_p[k] + up_q[k] * x < U) { U = up_p[k] + up_q[k] * x; up = {Source::single, k}; }
    for (long k = 0; k < n_lo; ++k)
      if (lo_p[k] + lo_q[k] * x > L) { L = lo_p[k] + lo_q[k] * x; lo = {Source::single, k}; }
    if (has_next) {
      if (has_next_up && next_up + next_q * x < U) up = {Source::next, -1};
      if (next_lo + next_q * x > L) lo = {Source::next, -1};
    }
  }

  /// The largest admissible x; up, lo: the active pair there, or (for infeasible) the pair that rules x out.
  /// When up, lo hold a guess of the active pair (the last stage's), its root is tried first: if D is zero there,
  /// it is the largest admissible x (D lies below the pair's falling line), found with one pass over the lines.
  Status max_x(Scalar& x, Line& up, Line& lo) const {
    if (up.source != Source::none && lo.source != Source::none && valid(up, true) && valid(lo, false)) {
      const Scalar g = slope_up(up) - slope_lo(lo);
      if (g < Scalar(0)) {
        const Scalar r = (value_up(up, Scalar(0)) - value_lo(lo, Scalar(0))) / (-g);
        Scalar U, L;
        bounds(r, U, L);
        if (r >= x_min && r <= x_max && admissible(r, U, L)) {
          x = r;
          return Status::ok;
        }
      }
    }
    return extreme(true, x, up, lo);
  }
  /// The smallest admissible x (the same conventions).
  Status min_x(Scalar& x, Line& up, Line& lo) const { return extreme(false, x, up, lo); }

 private:
  Scalar slope(const Line& l) const {
    if (l.source == Source::next) return next_q;
    return l.source == Source::interval ? q[l.index] : Scalar(0);
  }
  Scalar slope_up(const Line& l) const { return l.source == Source::single ? up_q[l.index] : slope(l); }
  Scalar slope_lo(const Line& l) const { return l.source == Source::single ? lo_q[l.index] : slope(l); }
  Scalar value_up(const Line& l, const Scalar& x) const {
    if (l.source == Source::next) return next_up + next_q * x;
    if (l.source == Source::interval) return c[l.index] + w[l.index] + q[l.index] * x;
    return up_p[l.index] + up_q[l.index] * x;
  }
  Scalar value_lo(const Line& l, const Scalar& x) const {
    if (l.source == Source::next) return next_lo + next_q * x;
    if (l.source == Source::interval) return c[l.index] - w[l.index] + q[l.index] * x;
    return lo_p[l.index] + lo_q[l.index] * x;
  }
  bool valid(const Line& l, bool upper) const {
    if (l.source == Source::next) return has_next && (!upper || has_next_up);
    if (l.source == Source::interval) return l.index < n_int;
    return l.index < (upper ? n_up : n_lo);
  }

  // D(x) >= -tol counts as admissible: the rounding of the line values, from the largest terms of the stage.
  bool admissible(const Scalar& x, const Scalar& U, const Scalar& L) const {
    using std::abs;
    return U - L >= Scalar(-1e-12) * (p_scale + q_scale * abs(x));
  }

  bool two_sided() const {
    return n_int > 0 || (has_next_up && (has_next || n_lo > 0)) || (n_up > 0 && (n_lo > 0 || has_next));
  }

  // The root of the asymptotic pair (smallest upper slope against the largest lower slope): D lies below its line,
  // so no x beyond it is admissible. +inf when D is non-decreasing.
  Scalar asymptotic_root() const {
    Scalar qa = inf(), qb = -inf(), pa(0), pb(0);
    const auto take_up = [&](const Scalar& p, const Scalar& s) { if (s < qa || (s == qa && p < pa)) { qa = s; pa = p; } };
    const auto take_lo = [&](const Scalar& p, const Scalar& s) { if (s > qb || (s == qb && p > pb)) { qb = s; pb = p; } };
    for (long k = 0; k < n_int; ++k) {
      take_up(c[k] + w[k], q[k]);
      take_lo(c[k] - w[k], q[k]);
    }
    for (long k = 0; k < n_up; ++k) take_up(up_p[k], up_q[k]);
    for (long k = 0; k < n_lo; ++k) take_lo(lo_p[k], lo_q[k]);
    if (has_next) {
      if (has_next_up) take_up(next_up, next_q);
      take_lo(next_lo, next_q);
    }
    if (!(qa - qb < Scalar(0))) return inf();
    return (pa - pb) / (qb - qa);
  }

  Status extreme(bool maximise, Scalar& x, Line& up, Line& lo) const {
    up = lo = Line{};
    if (!(x_min <= x_max)) return Status::infeasible;
    x = maximise ? x_max : x_min;
    if (!two_sided()) return x == inf() ? Status::unbounded : Status::ok;  // u bounded on one side at most
    if (maximise) {
      const Scalar r = asymptotic_root();
      if (r < x) x = r;
      if (x == inf()) {  // D non-decreasing: unbounded if anything is admissible at all
        Scalar m;
        Line a, b;
        return extreme(false, m, a, b) == Status::ok ? Status::unbounded : Status::infeasible;
      }
    }
    for (int it = 0; it < 200; ++it) {
      Scalar U, L;
      bounds(x, U, L);
      const bool inside = maximise ? x >= x_min : x <= x_max;
      if (admissible(x, U, L)) return inside ? Status::ok : Status::infeasible;
      active(x, up, lo);
      const Scalar g = slope_up(up) - slope_lo(lo);  // a supergradient of D at x
      if (maximise ? !(g < Scalar(0)) : !(g > Scalar(0))) return Status::infeasible;
      const Scalar step = (U - L) / g;
      if (x - step == x) return inside ? Status::ok : Status::infeasible;  // at the root to rounding
      x = x - step;
      if (maximise ? x < x_min : x > x_max) return Status::infeasible;
    }
    return Status::infeasible;  // not reached for piecewise-linear D; a guard against NaN input
  }
};

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
