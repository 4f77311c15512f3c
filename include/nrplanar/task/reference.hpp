/// @file task/reference.hpp
/// The reference a task hands to a controller at one instant: x_r, xd_r, xdd_r of the tip.
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Dense>

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Tip reference at one time: position [m], velocity [m/s], acceleration [m/s^2], each (dim 2).
template <typename Scalar>
struct TaskReference {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  Vector2 x = Vector2::Zero();
  Vector2 xd = Vector2::Zero();
  Vector2 xdd = Vector2::Zero();
};

namespace detail {
/// The quintic blend s(tau) = 10 tau^3 - 15 tau^4 + 6 tau^5 on [0, 1] and its first two derivatives: it starts and
/// stops with zero velocity and zero acceleration, so a task built on it needs no jump in torque.
template <typename Scalar>
void quintic_blend(const Scalar& tau, Scalar& s, Scalar& sd, Scalar& sdd) {
  const Scalar t2 = tau * tau;
  s = t2 * tau * (Scalar(10) - Scalar(15) * tau + Scalar(6) * t2);
  sd = t2 * (Scalar(30) - Scalar(60) * tau + Scalar(30) * t2);
  sdd = tau * (Scalar(60) - Scalar(180) * tau + Scalar(120) * t2);
}
}  // namespace detail

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
