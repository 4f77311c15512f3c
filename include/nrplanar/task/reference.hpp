/// @file task/reference.hpp
/// The reference a task hands to a controller at one instant: x_r, xd_r, xdd_r of the tip, and the measured force.
#pragma once

#include <Eigen/Dense>

namespace nrplanar {

/// Tip reference at one time: position [m], velocity [m/s], acceleration [m/s^2], each (dim 2); and what a
/// force-controlled arm measures at that time.
template <typename Scalar>
struct TaskReference {
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  Vector2 x = Vector2::Zero();
  Vector2 xd = Vector2::Zero();
  Vector2 xdd = Vector2::Zero();
  /// The force the environment applies to the last link, as a wrist sensor measures it [N]: the simulator fills
  /// it from its contact model (Contact::tip_force) before each controller call; zero without contact. The force
  /// controllers close their loop on it; a task leaves it alone.
  Vector2 measured_force = Vector2::Zero();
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

}  // namespace nrplanar
