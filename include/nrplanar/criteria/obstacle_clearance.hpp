/// @file criteria/obstacle_clearance.hpp
/// The clearance of the arm among obstacles as a criterion with its gradient: the null-space term of any controller
/// climbs it to keep the links away from the obstacles (issue 12).
#pragma once

#include <nrplanar/abi.hpp>

#include "../world/clearance.hpp"
#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of ObstacleClearance.
template <typename Scalar>
struct ObstacleClearanceParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "obstacle_clearance", "ObstacleClearance",
      "The arm's clearance d(q), the smallest distance between a link and an obstacle: climb it (criterion_gain > "
      "0). With activation = d0 > 0, w = -(d0 - d)^2/2 below d0 and 0 above: a push that grows as the arm comes "
      "closer than d0 and leaves it alone farther away."};
  World<Scalar> obstacles;                ///< the obstacles [m]
  Scalar link_radius = Scalar(0);         ///< [m]
  Scalar activation = Scalar(0);          ///< [m]; 0: w = d everywhere
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(obstacles, "m", "the obstacles (a run file: the run's obstacles when left out)",
                       catalog::any(), catalog::from_world),
        NRPLANAR_FIELD(link_radius, "m", "every link is a capsule of this radius", catalog::nonnegative()),
        NRPLANAR_FIELD(activation, "m", "distance below which the criterion acts (0: w = d everywhere)",
                       catalog::nonnegative()));
  }
};

/// \brief The clearance criterion w(q) = d(q) (activation = 0), or w = -(d0 - d)^2/2 for d < d0 and 0 for d >= d0
/// (activation d0 > 0), d the arm's signed clearance (world/clearance.hpp: the smallest link-obstacle distance).
///
/// dw/dq = grad d, or (d0 - d) grad d below d0 and 0 above (w is C^1 in d), with grad d the analytic gradient of the
/// closest link-obstacle pair, (p - p_j) x n (Maciejewski and Klein's avoidance direction, projected onto the
/// joints). A null-space term with criterion_gain > 0 climbs it. Without obstacles d = +inf: w = +inf (activation
/// 0) or 0, and the gradient is 0. Allocation-free after construction.
template <typename Scalar, int N = Eigen::Dynamic>
class ObstacleClearance {
 public:
  /// Its parameters: the obstacles, the links' capsule radius and the activation distance.
  using Params = ObstacleClearanceParams<Scalar>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  ObstacleClearance(const Model<Scalar, N>& model, const Params& params)
      : model_(model), data_(model_, Storage::linear),
        p_((catalog::check(params, model.n()), params)), clearance_(model_),
        zero_(Vector::Zero(model.n())) {}

  /// w(q) [m] (activation 0) or [m^2].
  Scalar value(const Vector& q) {
    fast_kinematics(model_, data_, q, zero_);
    const Scalar& d = nrplanar::clearance(model_, data_, p_.obstacles, p_.link_radius, clearance_).distance;
    if (value_of(p_.activation) == 0) return d;
    if (!(value_of(d) < value_of(p_.activation))) return Scalar(0);
    const Scalar gap = p_.activation - d;
    return -gap * gap / Scalar(2);
  }
  /// Writes dw/dq [m/rad or m^2/rad] (dim n) and returns w.
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar w = value(q);
    const Scalar& d = clearance_.distance;
    if (value_of(p_.activation) == 0) grad = clearance_.gradient;
    else if (value_of(d) < value_of(p_.activation)) grad = (p_.activation - d) * clearance_.gradient;
    else grad.setZero();
    return w;
  }
  /// The clearance of the last call: distance, closest pair and gradient (world/clearance.hpp).
  const Clearance<Scalar, N>& clearance() const { return clearance_; }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  Clearance<Scalar, N> clearance_;
  Vector zero_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
