/// @file task/circle.hpp
/// A circle travelled at constant angular velocity.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>

#include "../catalog.hpp"
#include "target.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of CircleTask.
template <typename Scalar>
struct CircleParams : TaskTarget<Scalar> {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "circle", "CircleTask",
      "A circle of centre center and radius radius at constant angular velocity omega: x_r = center + radius "
      "(cos theta, sin theta), theta = theta0 + omega (t - t0)."};
  Eigen::Matrix<Scalar, 2, 1> center = catalog::unset<Eigen::Matrix<Scalar, 2, 1>>();  ///< [m]
  Scalar radius = Scalar(0);                                                  ///< [m]
  Scalar omega = Scalar(1);                                                   ///< [rad/s]
  Scalar theta0 = Scalar(0);                                                  ///< [rad]
  Scalar t0 = Scalar(0);                                                      ///< [s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(NRPLANAR_FIELD(center, "m", "centre of the circle", catalog::any(), catalog::required),
                        NRPLANAR_FIELD(radius, "m", "radius of the circle", catalog::positive(), catalog::required),
                        NRPLANAR_FIELD(omega, "rad/s", "angular velocity (its sign gives the direction)"),
                        NRPLANAR_FIELD(theta0, "rad", "angle at t0, from the x axis"),
                        NRPLANAR_FIELD(t0, "s", "time at which the angle is theta0")),
        TaskTarget<Scalar>::fields());
  }
};

/// x_r(t) = c + r (cos theta, sin theta), theta = theta0 + omega (t - t0); it never ends.
template <typename Scalar>
class CircleTask {
 public:
  /// Its parameters: centre, radius, angular rate, start angle and time, and the target point.
  using Params = CircleParams<Scalar>;
  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit CircleTask(const Params& params) : p_((catalog::check(params), params)) {}

  /// Writes the reference at time t [s] into ref: x, xd, xdd of the point, and the orientation part if any.
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    using std::cos;
    using std::sin;
    const Scalar th = p_.theta0 + p_.omega * (t - p_.t0);
    const Scalar c = cos(th), s = sin(th), r = p_.radius, w = p_.omega;
    ref.x << p_.center(0) + r * c, p_.center(1) + r * s;
    ref.xd << -r * w * s, r * w * c;
    ref.xdd << -r * w * w * c, -r * w * w * s;
    p_.target(t, ref);
  }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
