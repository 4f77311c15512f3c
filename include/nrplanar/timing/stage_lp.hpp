/// @file timing/stage_lp.hpp
/// The two-variable linear programs of reachability analysis (TOPP-RA), solved exactly without an LP library.
#pragma once

#include <limits>

#include "../scalar.hpp"

namespace nrplanar::detail {

/// \brief The admissible set of one TOPP-RA stage in (u, x) = (s_ddot, s_dot^2), and the extreme x in it.
///
/// Every constraint of the stage is a half-plane; a half-plane with a u term is a line bounding u from above,
/// u <= p + q x, or from below, u >= p + q x; one without is a bound on x. Optionally two more lines keep the next
/// grid point inside its interval [x_lo', x_hi'] after a step of length delta: x + 2 delta u in [x_lo', x_hi'].
/// For a fixed x the admissible u form the interval [L(x), U(x)], U the minimum of the upper lines (concave and
/// piecewise linear), L the maximum of the lower lines (convex), so the gap D(x) = U(x) - L(x) is concave and the
/// admissible x are the interval {D >= 0} within the x bounds. Its ends are found by Newton's method on D with the
/// slope of the active pair of lines: from the infeasible side every step stays on that side (the line of the
/// active pair lies above the concave D) and D is linear between kinks, so the iteration ends exactly, after a few
/// steps from a start at the asymptotic pair's root. Each step is one O(m) pass over the m lines.
template <typename Scalar>
struct StageLp {
  enum class Status { ok, unbounded, infeasible };
  static constexpr long next_line = -1;  ///< index of the next-point line in the active-pair results
  static constexpr long no_line = -2;    ///< no line of that side

  const Scalar* up_p = nullptr;  ///< upper lines u <= up_p[k] + up_q[k] x, k < n_up
  const Scalar* up_q = nullptr;
  const Scalar* lo_p = nullptr;  ///< lower lines u >= lo_p[k] + lo_q[k] x, k < n_lo
  const Scalar* lo_q = nullptr;
  long n_up = 0, n_lo = 0;
  Scalar x_min = Scalar(0), x_max = inf();  ///< the bounds on x [unit of s^2/s^2]
  bool has_next = false;                    ///< with the next-point lines
  Scalar next_up = Scalar(0), next_lo = Scalar(0), next_q = Scalar(0);  ///< x_hi'/(2 delta), x_lo'/(2 delta), -1/(2 delta)

  static Scalar inf() { return Scalar(std::numeric_limits<double>::infinity()); }

  /// Keeps the next grid point in [lo, hi] after a step of length delta.
  void set_next(const Scalar& lo, const Scalar& hi, const Scalar& delta) {
    has_next = true;
    next_up = hi / (Scalar(2) * delta);
    next_lo = lo / (Scalar(2) * delta);
    next_q = Scalar(-1) / (Scalar(2) * delta);
  }

  /// U(x), the smallest upper bound on u at x, and its line (next_line, or no_line when there is none: +inf).
  Scalar upper(const Scalar& x, long& k) const {
    Scalar best = inf();
    k = no_line;
    for (long i = 0; i < n_up; ++i) {
      const Scalar v = up_p[i] + up_q[i] * x;
      if (v < best) { best = v; k = i; }
    }
    if (has_next) {
      const Scalar v = next_up + next_q * x;
      if (v < best) { best = v; k = next_line; }
    }
    return best;
  }

  /// L(x), the largest lower bound on u at x, and its line (-inf and no_line when there is none).
  Scalar lower(const Scalar& x, long& k) const {
    Scalar best = -inf();
    k = no_line;
    for (long i = 0; i < n_lo; ++i) {
      const Scalar v = lo_p[i] + lo_q[i] * x;
      if (v > best) { best = v; k = i; }
    }
    if (has_next) {
      const Scalar v = next_lo + next_q * x;
      if (v > best) { best = v; k = next_line; }
    }
    return best;
  }

  /// The largest admissible x; kU, kL: the active pair there, or (for infeasible) the pair that rules x out.
  Status max_x(Scalar& x, long& kU, long& kL) const { return extreme(true, x, kU, kL); }
  /// The smallest admissible x (the same conventions).
  Status min_x(Scalar& x, long& kU, long& kL) const { return extreme(false, x, kU, kL); }

 private:
  Scalar slope_up(long k) const { return k == next_line ? next_q : up_q[k]; }
  Scalar slope_lo(long k) const { return k == next_line ? next_q : lo_q[k]; }
  Scalar icpt_up(long k) const { return k == next_line ? next_up : up_p[k]; }
  Scalar icpt_lo(long k) const { return k == next_line ? next_lo : lo_p[k]; }

  // D(x) >= -tol counts as admissible: rounding of the line values, relative to their size.
  static bool admissible(const Scalar& U, const Scalar& L) {
    using std::abs;
    const Scalar scale = abs(U) + abs(L);
    return U - L >= Scalar(-1e-12) * scale;
  }

  Status extreme(bool maximise, Scalar& x, long& kU, long& kL) const {
    kU = kL = no_line;
    if (!(x_min <= x_max)) return Status::infeasible;
    const bool two_sided = (n_up > 0 || has_next) && (n_lo > 0 || has_next);
    if (!two_sided) {  // u is bounded on one side at most: every x within the bounds is admissible
      x = maximise ? x_max : x_min;
      return x == inf() ? Status::unbounded : Status::ok;
    }
    x = maximise ? x_max : x_min;
    if (maximise) {  // D <= the asymptotic pair's line: no admissible x beyond its root
      long a = no_line, b = no_line;
      Scalar qa = inf(), qb = -inf();
      for (long i = 0; i < n_up; ++i) if (up_q[i] < qa) { qa = up_q[i]; a = i; }
      if (has_next && next_q < qa) { qa = next_q; a = next_line; }
      for (long i = 0; i < n_lo; ++i) if (lo_q[i] > qb) { qb = lo_q[i]; b = i; }
      if (has_next && next_q > qb) { qb = next_q; b = next_line; }
      const Scalar s_inf = qa - qb;
      if (s_inf < Scalar(0)) {
        const Scalar root = (icpt_up(a) - icpt_lo(b)) / (-s_inf);
        if (root < x) x = root;
      } else if (x == inf()) {  // D is non-decreasing: admissible for all large x once admissible anywhere
        return Status::unbounded;
      }
    }
    for (int it = 0; it < 200; ++it) {
      const Scalar U = upper(x, kU), L = lower(x, kL);
      if (admissible(U, L)) return (maximise ? x >= x_min : x <= x_max) ? Status::ok : Status::infeasible;
      const Scalar g = slope_up(kU) - slope_lo(kL);  // a supergradient of D at x
      if (maximise ? !(g < Scalar(0)) : !(g > Scalar(0))) return Status::infeasible;
      x = x - (U - L) / g;
      if (maximise ? x < x_min : x > x_max) return Status::infeasible;
    }
    return Status::infeasible;  // not reached for piecewise-linear D; kept as a guard against NaN input
  }
};

}  // namespace nrplanar::detail
