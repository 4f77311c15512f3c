/// @file timing/timed_path.hpp
/// A time-optimal result as a task: the joint reference q_r(t), qd_r(t), qdd_r(t) and the tip reference x_r(t),
/// xd_r(t), xdd_r(t), for a simulation to track with any controller.
#pragma once

#include <nrplanar/abi.hpp>

#include "../kinematics.hpp"
#include "../task/reference.hpp"
#include "time_optimal.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief The motion s(t) of a TimeOptimalResult along its JointPath, at any time.
///
/// On grid interval i, s_ddot = u_i is constant (TOPP-RA's model), so with tau = t - t_i:
/// s = s_i + s_dot_i tau + u_i tau^2/2, s_dot = s_dot_i + u_i tau; then q = q(s), qd = q'(s) s_dot,
/// qdd = q'(s) s_ddot + q''(s) s_dot^2, and the tip x = p(q), xd = J qd, xdd = J qdd + Jd qd (fast_kinematics).
/// Before t0 the arm waits at the start, after t0 + duration at the end (at rest for a rest-to-rest result).
/// Queries are O(log grid + log k + n) and allocate nothing. The tip query writes a workspace: one TimedPath per
/// thread.
template <typename Scalar, int N = Eigen::Dynamic>
class TimedPath {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)

  /// \param model  the arm (n joints), for the tip reference
  /// \param path   the joint path that was timed (copied)
  /// \param result its time-optimal result (the grid s, t, s_dot, s_ddot are copied)
  /// \param t0     start time [s]
  TimedPath(const Model<Scalar, N>& model, const JointPath<Scalar, N>& path, const TimeOptimalResult<Scalar, N>& result,
            const Scalar& t0 = Scalar(0))
      : model_(model), data_(model_), path_(path), s_(result.s), t_(result.t), sd_(result.sd), sdd_(result.sdd),
        t0_(t0), q_(Vector::Zero(model.n())), qd_(Vector::Zero(model.n())), qdd_(Vector::Zero(model.n())) {
    detail::check_size("path", path.n(), model.n());
    if (s_.size() < 2 || t_.size() != s_.size() || sd_.size() != s_.size() || sdd_.size() != s_.size())
      detail::fail("result", "must hold a solved grid of at least 2 points");
  }

  /// The tip reference x_r [m], xd_r [m/s], xdd_r [m/s^2] at time t [s], as the tasks of task/ give it.
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    joint_reference(t, q_, qd_, qdd_);
    fast_kinematics(model_, data_, q_, qd_);
    ref.x = data_.x;
    ref.xd.noalias() = data_.J * qd_;
    ref.xdd.noalias() = data_.J * qdd_;
    ref.xdd += data_.Jdqd;
  }

  /// The joint reference at time t [s]: q [rad], qd [rad/s], qdd [rad/s^2] into preallocated vectors (dim n).
  template <typename D0, typename D1, typename D2>
  void joint_reference(const Scalar& t, Eigen::MatrixBase<D0>& q, Eigen::MatrixBase<D1>& qd,
                       Eigen::MatrixBase<D2>& qdd) const {
    Scalar s, sd, sdd;
    path_state(t, s, sd, sdd);
    path_.eval(s, q, qd, qdd);  // q, q', q''
    qdd = qd * sdd + qdd * (sd * sd);
    qd *= sd;
  }

  Vector q_r(const Scalar& t) const { return reference(t, 0); }    ///< q_r(t) [rad] (dim n)
  Vector qd_r(const Scalar& t) const { return reference(t, 1); }   ///< qd_r(t) [rad/s] (dim n)
  Vector qdd_r(const Scalar& t) const { return reference(t, 2); }  ///< qdd_r(t) [rad/s^2] (dim n)

  /// s(t), s_dot(t), s_ddot(t): the path parameter and its derivatives at time t [s].
  void path_state(const Scalar& t, Scalar& s, Scalar& sd, Scalar& sdd) const {
    const Scalar tau_all = t - t0_;
    const long last = s_.size() - 1;
    if (!(tau_all > Scalar(0))) {  // waiting at the start
      s = s_(0);
      sd = sd_(0);
      sdd = Scalar(0);
      return;
    }
    if (!(tau_all < t_(last))) {  // arrived
      s = s_(last);
      sd = sd_(last);
      sdd = Scalar(0);
      return;
    }
    long lo = 0, hi = last;  // the interval with t_lo <= tau < t_hi
    while (hi - lo > 1) {
      const long mid = (lo + hi) / 2;
      if (value_of(t_(mid)) <= value_of(tau_all)) lo = mid; else hi = mid;
    }
    const Scalar tau = tau_all - t_(lo), u = sdd_(lo);
    const Scalar s_t = s_(lo) + (sd_(lo) + u * tau / Scalar(2)) * tau;
    s = s_t < s_(hi) ? s_t : s_(hi);  // rounding at the interval's end
    sd = sd_(lo) + u * tau;
    sdd = u;
  }

  Scalar duration() const { return t0_ + t_(t_.size() - 1); }  ///< end time of the motion [s]

 private:
  Vector reference(const Scalar& t, int which) const {
    Vector v[3] = {Vector(model_.n()), Vector(model_.n()), Vector(model_.n())};
    joint_reference(t, v[0], v[1], v[2]);
    return v[which];
  }

  Model<Scalar, N> model_;
  mutable Data<Scalar, N> data_;
  JointPath<Scalar, N> path_;
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> s_, t_, sd_, sdd_;
  Scalar t0_;
  mutable Vector q_, qd_, qdd_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
