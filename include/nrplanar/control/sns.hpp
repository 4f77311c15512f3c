/// @file control/sns.hpp
/// Saturation in the null space (SNS; Flacco, De Luca and Khatib 2012), acceleration level: control (16) within the
/// joints' position, velocity, acceleration and torque limits, saturating the most critical joint in the null space
/// until the task fits, and scaling the task down (reported) only when it cannot.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "common.hpp"
#include "null_space.hpp"
#include "task_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of SnsControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct SnsParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "sns", "SnsControl",
      "Saturation in the null space (Flacco, De Luca and Khatib): the least-norm qdd of (16) that keeps every "
      "joint within q_min, q_max, qd_max, qdd_max and every torque within tau_max, saturating the most critical "
      "joint in the null space until the task fits, and scaling the task acceleration down (scale < 1) only when "
      "no saturation can make it fit",
      catalog::follows_task};
  Vector q_min = catalog::unset<Vector>();    ///< [rad]; not given: no limit
  Vector q_max = catalog::unset<Vector>();    ///< [rad]
  Vector qd_max = catalog::unset<Vector>();   ///< [rad/s]
  Vector qdd_max = catalog::unset<Vector>();  ///< [rad/s^2]
  Vector tau_max = catalog::unset<Vector>();  ///< [N m]
  Scalar limit_gain = Scalar(10);             ///< [1/s]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        TaskGains<Scalar>::fields(),
        std::make_tuple(
            NRPLANAR_FIELD(q_min, "rad", "lower joint limits (none: no limit)"),
            NRPLANAR_FIELD(q_max, "rad", "upper joint limits, each above its q_min (none: no limit)"),
            NRPLANAR_FIELD(qd_max, "rad/s", "joint speed limits, |qd| <= qd_max (none: no limit)",
                           catalog::positive()),
            NRPLANAR_FIELD(qdd_max, "rad/s^2",
                           "joint acceleration limits, |qdd| <= qdd_max; also the braking budget at the position "
                           "limits (none: no limit)",
                           catalog::positive()),
            NRPLANAR_FIELD(tau_max, "N m", "joint torque limits, |tau| <= tau_max (none: no limit)",
                           catalog::positive()),
            NRPLANAR_FIELD(limit_gain, "1/s",
                           "rate of the limit barriers: a joint slows down as exp(-limit_gain t) towards its position "
                           "limit and recovers its speed limit at that rate",
                           catalog::positive())),
        NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
  /// The rule between the fields: q_max above q_min where both are given.
  void check(long /*n*/) const {
    if (catalog::is_unset(q_min) || catalog::is_unset(q_max)) return;
    for (Eigen::Index i = 0; i < q_min.size(); ++i)
      if (!(value_of(q_max(i)) > value_of(q_min(i))))
        detail::fail("q_max[" + std::to_string(i) + "]", "must exceed q_min[" + std::to_string(i) + "] = " +
                                                              detail::num(value_of(q_min(i))) + ", got " +
                                                              detail::num(value_of(q_max(i))));
  }
};

/// \brief Task-space control (16) under hard joint limits by saturation in the null space (Flacco, De Luca and
/// Khatib 2012, at the acceleration level).
///
/// Every limit becomes a bound on the joint acceleration at the current state, qdd_lo <= qdd <= qdd_hi, chosen so
/// that the continuous closed loop never crosses the limit (control barrier functions): a speed limit gives
/// qdd <= k (qd_max - qd); a position limit the braking-aware speed bound qd <= V(q_max - q) with
/// V(e) = sqrt(2 A e + (A/k)^2) - A/k (A = qdd_max; V(e) = k e without it), enforced as
/// qdd <= k (V(e) - qd) - V'(e) qd, so that the joint approaches q_max no faster than exp(-k t) and never needs to
/// brake harder than A; the same below. Where the bounds of one joint conflict (a state already beyond its limits),
/// positions come first, then speeds, then accelerations. Torque limits are the rows
/// -tau_max - n <= (H qdd)_i <= tau_max - n with n = h + B qd + g.
///
/// SNS: qdd is the least-norm correction of the null-space term xi, min |qdd - xi| subject to J qdd = s a and the
/// saturated rows C_S qdd = d_S (J qdd = a with no row saturated: eq. 16 with its null-space term). While a row
/// is violated at s = 1, the largest s in [0, 1] that keeps every free row inside its bounds is computed (and the
/// best such solution kept), and the most critical violated row (the one that limits s most) is saturated at the
/// bound it violates; once nothing is violated the task is met in full (s = 1). When the task rows lose rank on the joints
/// left free, the best scaled solution found is used: the task acceleration is scaled by scale() < 1. Solved by
/// an orthonormal basis of [J; C_S]'s rows (modified Gram-Schmidt, twice), the task's rows first: each saturation
/// appends one row, O(n (k + m)).
/// Allocation-free after construction. Throws SingularityError when the task itself loses rank.
template <typename Scalar, int N = Eigen::Dynamic>
class SnsControl {
 public:
  /// Its parameters: task gains, joint and torque limits, barrier rate, null-space term, singular tolerance.
  using Params = SnsParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A joint-space matrix (dim n x n).
  using Matrix = Eigen::Matrix<Scalar, N, N>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit SnsControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_), p_((catalog::check(params, model.n()), params)), point_(model_),
        Q_(Matrix::Zero(model.n(), model.n())), R_(Matrix::Zero(model.n(), model.n())),
        lo_(Vector::Zero(model.n())), hi_(Vector::Zero(model.n())), tlo_(Vector::Zero(model.n())),
        thi_(Vector::Zero(model.n())), qdd_(Vector::Zero(model.n())), best_(Vector::Zero(model.n())),
        xi_(Vector::Zero(model.n())), grad_(Vector::Zero(model.n())), alpha_(Vector::Zero(model.n())),
        beta_(Vector::Zero(model.n())), Ha_(Vector::Zero(model.n())), Hb_(Vector::Zero(model.n())),
        v_(Vector::Zero(model.n())), y_(Vector::Zero(model.n())), d_(Vector::Zero(model.n())),
        sat_(Vector::Zero(model.n())), saturated_(2 * model.n(), 0) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    const bool torque_rows = !catalog::is_unset(p_.tau_max);  // only they need H (and nle for their bounds)
    if (torque_rows) detail::controller_terms(model_, data_, q, qd);
    else fast_kinematics(model_, data_, q, qd);
    bounds(q, qd);
    if (p_.active()) p_.evaluate(q, qd, xi_, grad_);
    else xi_.setZero();
    detail::with_task(model_, data_, qd, ref, p_, point_, [&](const auto& J, const auto& a) { resolve(J, a); });
    if (torque_rows) {
      tau.noalias() = data_.H * qdd_;
      tau += data_.nle;
    } else {
      tau = rnea(model_, data_, q, qd, qdd_);  // O(n), without H
    }
  }

  /// What a run records after each call (catalog.hpp, sim::Result::signals): the task scale and the saturations.
  static auto signals() {
    return std::make_tuple(
        NRPLANAR_SIGNAL(scale, "", "task scale s: 1 when the task was met, < 1 when it was scaled down to fit the limits"),
        NRPLANAR_SIGNAL(saturated, "", "number of joint and torque rows saturated"));
  }

  /// The task scale s of the last call: 1 when the task was met, < 1 when it was scaled down to fit the limits.
  const Scalar& scale() const { return scale_; }
  /// The number of joint and torque rows saturated in the last call.
  int saturated() const { return nsat_; }
  /// The lower joint acceleration bounds of the last call [rad/s^2] (dim n; -inf where a joint has no limit).
  const Vector& lower() const { return lo_; }
  /// The upper joint acceleration bounds of the last call [rad/s^2] (dim n; +inf where a joint has no limit).
  const Vector& upper() const { return hi_; }
  const Vector& qdd() const { return qdd_; }  ///< the commanded joint acceleration of the last call [rad/s^2]
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics at its q, qd, and data().H and data().nle with torque limits.
  const Data<Scalar, N>& data() const { return data_; }

 private:
  static Scalar inf() { return Scalar(std::numeric_limits<double>::infinity()); }

  // [lo, hi] narrowed to [lo2, hi2] where they meet; where they do not, the point of [lo, hi] nearest to it.
  static void narrow(Scalar& lo, Scalar& hi, const Scalar& lo2, const Scalar& hi2) {
    const Scalar a = value_of(lo2) > value_of(lo) ? lo2 : lo, b = value_of(hi2) < value_of(hi) ? hi2 : hi;
    if (value_of(a) <= value_of(b)) {
      lo = a;
      hi = b;
    } else if (value_of(hi2) < value_of(lo)) {
      hi = lo;
    } else {
      lo = hi;
    }
  }

  // The braking-aware speed bound V(e) at distance e >= 0 from a position limit and its slope V'(e).
  void brake(int i, const Scalar& e, Scalar& V, Scalar& dV) const {
    using std::sqrt;
    const Scalar& k = p_.limit_gain;
    if (catalog::is_unset(p_.qdd_max) || !(value_of(e) > 0)) {  // V = k e (also its C^1 extension below e = 0)
      V = k * e;
      dV = k;
      return;
    }
    const Scalar A = p_.qdd_max(i), c = A / k, root = sqrt(Scalar(2) * A * e + c * c);
    V = root - c;
    dV = A / root;
  }

  // The acceleration bounds lo_, hi_ of every joint, and the torque rows' bounds tlo_, thi_.
  void bounds(const Vector& q, const Vector& qd) {
    const Scalar& k = p_.limit_gain;
    for (int i = 0; i < model_.n(); ++i) {
      Scalar lo = -inf(), hi = inf(), V, dV;
      if (!catalog::is_unset(p_.q_max)) {
        brake(i, p_.q_max(i) - q(i), V, dV);
        hi = k * (V - qd(i)) - dV * qd(i);
      }
      if (!catalog::is_unset(p_.q_min)) {
        brake(i, q(i) - p_.q_min(i), V, dV);
        lo = -k * (V + qd(i)) - dV * qd(i);
        if (value_of(lo) > value_of(hi)) lo = hi = (lo + hi) / Scalar(2);
      }
      if (!catalog::is_unset(p_.qd_max))
        narrow(lo, hi, Scalar(-k * (p_.qd_max(i) + qd(i))), Scalar(k * (p_.qd_max(i) - qd(i))));
      if (!catalog::is_unset(p_.qdd_max)) narrow(lo, hi, Scalar(-p_.qdd_max(i)), p_.qdd_max(i));
      lo_(i) = lo;
      hi_(i) = hi;
    }
    if (!catalog::is_unset(p_.tau_max)) {
      tlo_ = -p_.tau_max - data_.nle;
      thi_ = p_.tau_max - data_.nle;
    }
  }

  // Row r of the constraints: joint r (r < n) or the torque of joint r - n, into v_.
  void row(int r) {
    const int n = model_.n();
    if (r < n) v_ = Vector::Unit(n, r);
    else v_ = data_.H.row(r - n).transpose();
  }

  // v_ orthonormalised against Q_'s columns 0..c-1 (modified Gram-Schmidt, twice) as column c, its coefficients as
  // column c of R_ (so that the rows so far are R^T Q^T); false when v_ depends on those columns.
  bool append(int c) {
    const Scalar norm0 = v_.norm();
    R_.col(c).head(c).setZero();
    for (int pass = 0; pass < 2; ++pass)
      for (int j = 0; j < c; ++j) {
        const Scalar r = Q_.col(j).dot(v_);
        R_(j, c) += r;
        v_ -= r * Q_.col(j);
      }
    const Scalar norm = v_.norm();
    if (!(value_of(norm) > p_.singular_tolerance * value_of(norm0))) return false;
    R_(c, c) = norm;
    Q_.col(c) = v_ / norm;
    return true;
  }

  // x = Q y with R^T y = b (forward substitution) for the first r columns: the least-norm x with A x = b.
  template <typename Db>
  void solve(int r, const Eigen::MatrixBase<Db>& b, Vector& x) {
    for (int i = 0; i < r; ++i) {
      Scalar s = b(i);
      for (int j = 0; j < i; ++j) s -= R_(j, i) * y_(j);
      y_(i) = s / R_(i, i);
    }
    x.noalias() = Q_.leftCols(r).lazyProduct(y_.head(r));  // lazy: r, n <= a few dozen, the blocked kernel costs more
  }

  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a) {
    const int n = model_.n(), nrows = catalog::is_unset(p_.tau_max) ? n : 2 * n;
    std::fill(saturated_.begin(), saturated_.end(), 0);
    nsat_ = 0;
    Scalar best = Scalar(-1);
    // the task rows first, so that a saturation appends one row and leaves the task's columns as they are
    for (int i = 0; i < M; ++i) {
      v_ = J.row(i).transpose();
      if (!append(i)) singular(J);
    }
    while (true) {
      const int r = M + nsat_;
      // alpha: the task part (b = [a; 0]); beta: xi minus its part in the rows' span, plus the saturated values
      d_.head(M) = a;
      d_.segment(M, nsat_).setZero();
      solve(r, d_.head(r), alpha_);
      d_.head(M).setZero();
      d_.segment(M, nsat_) = sat_.head(nsat_);
      solve(r, d_.head(r), beta_);
      y_.head(r).noalias() = Q_.leftCols(r).transpose().lazyProduct(xi_);
      beta_ += xi_;
      beta_.noalias() -= Q_.leftCols(r).lazyProduct(y_.head(r));
      if (nrows > n) {
        Ha_.noalias() = data_.H * alpha_;
        Hb_.noalias() = data_.H * beta_;
      }
      // the rows violated at s = 1, the largest s keeping every free row inside, and the violated row that limits
      // it most (a row inside its bounds at s = 1 is never saturated: it would be held at a bound it does not touch)
      Scalar upper = inf(), lower = -inf(), critical_up = inf();
      int critical = -1;
      bool violated = false;
      for (int k = 0; k < nrows; ++k) {
        if (saturated_[k]) continue;
        const Scalar lo = k < n ? lo_(k) : tlo_(k - n), hi = k < n ? hi_(k) : thi_(k - n);
        if (!std::isfinite(value_of(lo)) && !std::isfinite(value_of(hi))) continue;
        const Scalar ra = k < n ? alpha_(k) : Ha_(k - n), rb = k < n ? beta_(k) : Hb_(k - n);
        const double v1 = value_of(ra + rb);
        const bool out = v1 > value_of(hi) + 1e-12 * (1 + std::abs(value_of(hi))) ||
                         v1 < value_of(lo) - 1e-12 * (1 + std::abs(value_of(lo)));
        violated = violated || out;
        Scalar up, dn;
        if (value_of(ra) > 0) {
          up = (hi - rb) / ra;
          dn = (lo - rb) / ra;
        } else if (value_of(ra) < 0) {
          up = (lo - rb) / ra;
          dn = (hi - rb) / ra;
        } else {
          up = value_of(rb) >= value_of(lo) && value_of(rb) <= value_of(hi) ? inf() : -inf();
          dn = -inf();
        }
        if (value_of(up) < value_of(upper)) upper = up;
        if (out && (critical < 0 || value_of(up) < value_of(critical_up))) {
          critical_up = up;
          critical = k;
        }
        if (value_of(dn) > value_of(lower)) lower = dn;
      }
      if (!violated) {
        qdd_ = alpha_ + beta_;
        scale_ = Scalar(1);
        return;
      }
      const bool none = value_of(lower) > value_of(upper) || value_of(upper) < 0 || value_of(lower) > 1;
      const Scalar s = none ? Scalar(0) : (value_of(upper) < 1 ? upper : Scalar(1));
      if (value_of(s) > value_of(best)) {
        best = s;
        best_ = beta_ + s * alpha_;
      }
      // saturate the critical row at the bound it crosses at s = 1
      const Scalar ra = critical < n ? alpha_(critical) : Ha_(critical - n);
      const Scalar rb = critical < n ? beta_(critical) : Hb_(critical - n);
      const Scalar hi = critical < n ? hi_(critical) : thi_(critical - n);
      const Scalar lo = critical < n ? lo_(critical) : tlo_(critical - n);
      row(critical);
      // no room left for the task on the free joints: the best scaled solution
      if (nsat_ + M >= n || !append(M + nsat_)) break;
      saturated_[critical] = 1;
      sat_(nsat_) = value_of(ra + rb) > value_of(hi) ? hi : lo;
      ++nsat_;
    }
    qdd_ = best_;
    scale_ = best;
  }

  template <typename DJ>
  [[noreturn]] void singular(const Eigen::MatrixBase<DJ>& J) const {
    constexpr int M = DJ::RowsAtCompileTime;
    const detail::MatrixM<Scalar, M> A = J * J.transpose();
    Scalar lmin, lmax;
    detail::sym_extremes(A, lmin, lmax);
    throw SingularityError(Params::kind.title, std::sqrt(std::max(value_of(lmin), 0.0)),
                           std::sqrt(std::max(value_of(lmax), 0.0)));
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  PointKinematics<Scalar, N> point_;
  Matrix Q_, R_;
  Vector lo_, hi_, tlo_, thi_, qdd_, best_, xi_, grad_, alpha_, beta_, Ha_, Hb_, v_, y_, d_;
  Vector sat_;                   ///< the values the saturated rows are held at, in order [rad/s^2 or N m]
  std::vector<char> saturated_;  ///< per row (joints 0..n-1, torques n..2n-1): saturated in this call
  Scalar scale_ = Scalar(1);
  int nsat_ = 0;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
