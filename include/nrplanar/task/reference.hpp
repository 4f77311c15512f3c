/// @file task/reference.hpp
/// The reference a task hands to a controller at one instant: x_r, xd_r, xdd_r of the point the task moves (the
/// tip unless the task names another point of the arm), optionally of the orientation of the last link, and the
/// measured force.
#pragma once

#include <nrplanar/abi.hpp>

#include <Eigen/Dense>

#include "../scalar.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// The reference at one time: position [m], velocity [m/s], acceleration [m/s^2] (dim 2 each) of the point
/// (link, along), and, when `orientation` is set, the absolute angle phi_n = q_1 + ... + q_n of the last link with
/// its rates: a task of m = 3 rows (x, y, phi). The defaults are the tip without orientation (m = 2).
/// Also what a force-controlled arm measures at that time.
template <typename Scalar>
struct TaskReference {
  /// A planar point or vector in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// x_r, the point's reference position [m].
  Vector2 x = Vector2::Zero();
  /// xd_r, its reference velocity [m/s].
  Vector2 xd = Vector2::Zero();
  /// xdd_r, its reference acceleration [m/s^2].
  Vector2 xdd = Vector2::Zero();
  int link = -1;              ///< the link the point is on, 0..n-1 (link k runs from joint k to joint k+1); -1: the tip
  Scalar along = Scalar(0);   ///< distance of the point from joint `link` along its link [m] (unused for the tip)
  bool orientation = false;   ///< true: also track phi_n (m = 3)
  Scalar phi = Scalar(0);     ///< phi_n reference [rad] (when orientation)
  Scalar phid = Scalar(0);    ///< [rad/s]
  Scalar phidd = Scalar(0);   ///< [rad/s^2]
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

/// A rest-to-rest quintic move of T seconds from t0: the blend at tau = (t - t0)/T clamped to [0, 1]. Returns
/// true while moving (t0 < t < t0 + T); sd and sdd are derivatives with respect to tau (divide by T and T^2), to
/// be used only while moving (0 at rest).
template <typename Scalar>
bool quintic_move(const Scalar& t, const Scalar& t0, const Scalar& T, Scalar& s, Scalar& sd, Scalar& sdd) {
  Scalar tau = (t - t0) / T;
  if (value_of(tau) < 0) tau = Scalar(0);
  if (value_of(tau) > 1) tau = Scalar(1);
  quintic_blend(tau, s, sd, sdd);
  return value_of(t) > value_of(t0) && value_of(t) < value_of(t0 + T);
}
}  // namespace detail

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
