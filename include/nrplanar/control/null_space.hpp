/// @file control/null_space.hpp
/// The optional self-motion term of the task-space controllers: damping of the self-motion and/or the gradient of a
/// performance criterion, projected into the null space of the task Jacobian.
#pragma once

#include <nrplanar/abi.hpp>

#include <functional>

#include <Eigen/Dense>

#include "../catalog.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// xi = -null_damping qd + criterion_gain grad w(q): a joint acceleration (or velocity, for the kinematic
/// controller) that the controller projects into the null space of J, so that it changes the self-motion only,
/// never the task motion. criterion_gain > 0 climbs the criterion (manipulability), < 0 descends it (joint-limit
/// distance). A field group of the task-space controllers' parameters.
template <typename Scalar, int N = Eigen::Dynamic>
struct NullSpace {
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// Writes grad w(q) into its second argument; must not allocate (the criteria of criteria.hpp don't).
  using Gradient = std::function<void(const Vector& q, Vector& grad)>;

  Scalar null_damping = Scalar(0);    ///< [1/s]
  Gradient criterion;                 ///< empty: none
  Scalar criterion_gain = Scalar(0);  ///< [1/s^2] per unit of the criterion's gradient

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(null_damping, "1/s", "damping of the self-motion, -null_damping qd in the null space",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(criterion, "", "performance criterion whose gradient drives the self-motion (none: no term)"),
        NRPLANAR_FIELD(criterion_gain, "",
                       "gain on the criterion's gradient: > 0 climbs it (manipulability), < 0 descends it"));
  }

  /// True when the term is nonzero: null_damping != 0, or a criterion with criterion_gain != 0.
  bool active() const { return null_damping != Scalar(0) || (criterion && criterion_gain != Scalar(0)); }

  /// xi into `xi`, using `grad` as workspace (both dim n, preallocated). `qd` is ignored at the velocity level.
  void evaluate(const Vector& q, const Vector& qd, Vector& xi, Vector& grad) const {
    xi = -null_damping * qd;
    if (criterion && criterion_gain != Scalar(0)) {
      criterion(q, grad);
      xi += criterion_gain * grad;
    }
  }
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
