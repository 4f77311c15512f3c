/// @file control/null_space.hpp
/// The optional self-motion term of the task-space controllers: damping of the self-motion and/or the gradient of a
/// performance criterion, projected into the null space of the task Jacobian.
#pragma once

#include <functional>

#include <Eigen/Dense>

namespace nrplanar {

/// xi = -damping qd + gain grad w(q): a joint acceleration (or velocity, for the kinematic controller) that the
/// controller projects into the null space of J, so it changes the self-motion only, never the task motion.
/// gain > 0 climbs the criterion (e.g. manipulability), gain < 0 descends it (e.g. joint-limit distance).
template <typename Scalar, int N = Eigen::Dynamic>
struct NullSpaceTerm {
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  Scalar damping = Scalar(0);  ///< self-motion damping [1/s]
  Scalar gain = Scalar(0);     ///< criterion gain
  /// Writes grad w(q) into its second argument; empty means no criterion. Must not allocate (criteria.hpp's don't).
  std::function<void(const Vector& q, Vector& grad)> gradient;

  bool active() const { return damping != Scalar(0) || (gradient && gain != Scalar(0)); }

  /// xi into `xi`, using `grad` as workspace (both dim n, preallocated).
  void evaluate(const Vector& q, const Vector& qd, Vector& xi, Vector& grad) const {
    xi = -damping * qd;
    if (gradient && gain != Scalar(0)) {
      gradient(q, grad);
      xi += gain * grad;
    }
  }
};

}  // namespace nrplanar
