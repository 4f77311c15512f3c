/// @file task/point.hpp
/// A fixed point: x_r = const, xd_r = xdd_r = 0 (regulation).
#pragma once

#include "reference.hpp"

namespace nrplanar {

/// Holds the tip at one point of the plane.
template <typename Scalar>
class PointTask {
 public:
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  explicit PointTask(const Vector2& x) : x_(x) {}

  /// \param t time [s] (unused: the point does not move)
  void operator()(const Scalar& /*t*/, TaskReference<Scalar>& ref) const {
    ref.x = x_;
    ref.xd.setZero();
    ref.xdd.setZero();
  }
  const Vector2& point() const { return x_; }

 private:
  Vector2 x_;
};

}  // namespace nrplanar
