/// @file task/circle.hpp
/// A circle travelled at constant angular velocity.
#pragma once

#include <cmath>
#include <string>

#include "../scalar.hpp"
#include "reference.hpp"

namespace nrplanar {

/// x_r(t) = c + r (cos theta, sin theta), theta = theta0 + omega (t - t0).
template <typename Scalar>
class CircleTask {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// \param centre [m]; \param radius [m] > 0; \param omega angular velocity [rad/s] (sign: direction);
  /// \param theta0 angle at t0 [rad]; \param t0 [s]
  CircleTask(const Vector2& centre, const Scalar& radius, const Scalar& omega, const Scalar& theta0 = Scalar(0),
             const Scalar& t0 = Scalar(0))
      : c_(centre), r_(radius), w_(omega), th0_(theta0), t0_(t0) {
    if (!(value_of(radius) > 0)) detail::fail("radius", "must be > 0, got " + std::to_string(value_of(radius)));
  }

  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    using std::cos;
    using std::sin;
    const Scalar th = th0_ + w_ * (t - t0_);
    const Scalar c = cos(th), s = sin(th);
    ref.x << c_(0) + r_ * c, c_(1) + r_ * s;
    ref.xd << -r_ * w_ * s, r_ * w_ * c;
    ref.xdd << -r_ * w_ * w_ * c, -r_ * w_ * w_ * s;
  }

 private:
  Vector2 c_;
  Scalar r_, w_, th0_, t0_;
};

}  // namespace nrplanar
