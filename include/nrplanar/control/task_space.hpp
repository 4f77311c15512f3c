/// @file control/task_space.hpp
/// The task a reference names, as the task-space controllers use it: the tip by the closed-form 2-row path, any
/// other point of the arm and the last link's orientation (m = 3) through point_kinematics.
#pragma once

#include <nrplanar/abi.hpp>

#include <utility>

#include "../point_kinematics.hpp"
#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// True for a reference on the tip alone (m = 2), which the controllers resolve with data.J as they always have.
template <typename Scalar>
bool tip_only(const TaskReference<Scalar>& ref) {
  return ref.link < 0 && !ref.orientation;
}

/// The commanded acceleration of (16) for the point and orientation in pk (rows 0..M-1):
/// xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd, and phidd_r + Kv (phid_r - phid) + Kp (phi_r - phi) in row 2.
template <int M, typename Scalar, int N>
Eigen::Matrix<Scalar, M, 1> point_acceleration(const PointKinematics<Scalar, N>& pk, const TaskReference<Scalar>& ref,
                                               const TaskGains<Scalar>& g) {
  Eigen::Matrix<Scalar, M, 1> a;
  a.template head<2>() = ref.xdd + g.Kv * (ref.xd - pk.xd.template head<2>()) +
                         g.Kp * (ref.x - pk.x.template head<2>()) - pk.Jdqd.template head<2>();
  if constexpr (M == 3) a(2) = ref.phidd + g.Kv * (ref.phid - pk.xd(2)) + g.Kp * (ref.phi - pk.x(2));
  return a;
}

/// The commanded task velocity of closed-loop inverse kinematics for pk (rows 0..M-1): xd_r + K (x_r - x), and
/// phid_r + K (phi_r - phi) in row 2.
template <int M, typename Scalar, int N>
Eigen::Matrix<Scalar, M, 1> point_velocity(const PointKinematics<Scalar, N>& pk, const TaskReference<Scalar>& ref,
                                           const Scalar& K) {
  Eigen::Matrix<Scalar, M, 1> v;
  v.template head<2>() = ref.xd + K * (ref.x - pk.x.template head<2>());
  if constexpr (M == 3) v(2) = ref.phid + K * (ref.phi - pk.x(2));
  return v;
}

/// \brief Calls law(J, a) for the task of `ref`: J its Jacobian (M x n, M = 2 or 3) and a its commanded
/// acceleration (M), at the state of the last controller_terms (or fast_kinematics) call with these qd.
/// The tip alone takes data.J and task_acceleration, exactly the controllers' original path; any other point or
/// an orientation part goes through point_kinematics into pk.
template <typename Scalar, int N, typename Dqd, typename Law>
void with_task(const Model<Scalar, N>& model, const Data<Scalar, N>& data, const Eigen::MatrixBase<Dqd>& qd,
               const TaskReference<Scalar>& ref, const TaskGains<Scalar>& gains, PointKinematics<Scalar, N>& pk,
               Law&& law) {
  if (tip_only(ref)) return law(data.J, task_acceleration(data, qd, ref, gains));
  point_kinematics(model, data, qd, ref, pk);
  if (pk.m == 2) law(pk.J.template topRows<2>(), point_acceleration<2>(pk, ref, gains));
  else law(pk.J, point_acceleration<3>(pk, ref, gains));
}

/// with_task at the velocity level: law(J, v) with v = xd_r + K (x_r - x) (and its phi row), after
/// fast_kinematics(model, data, q, zero) with zero the zero vector given here.
template <typename Scalar, int N, typename Dz, typename Law>
void with_task_velocity(const Model<Scalar, N>& model, const Data<Scalar, N>& data, const Eigen::MatrixBase<Dz>& zero,
                        const TaskReference<Scalar>& ref, const Scalar& K, PointKinematics<Scalar, N>& pk, Law&& law) {
  if (tip_only(ref)) return law(data.J, Eigen::Matrix<Scalar, 2, 1>(ref.xd + K * (ref.x - data.x)));
  point_kinematics(model, data, zero, ref, pk);
  if (pk.m == 2) law(pk.J.template topRows<2>(), point_velocity<2>(pk, ref, K));
  else law(pk.J, point_velocity<3>(pk, ref, K));
}

/// One n x M matrix for each task size M = 2, 3 (a controller's task-space inverse, sized once), so that the
/// 2-row and the 3-row paths each work in a fixed-size matrix of their own.
template <typename Scalar, int N>
struct TaskColumns {
  explicit TaskColumns(int n) : two(Eigen::Matrix<Scalar, N, 2>::Zero(n, 2)), three(Eigen::Matrix<Scalar, N, 3>::Zero(n, 3)) {}
  template <int M>
  Eigen::Matrix<Scalar, N, M>& get() {
    if constexpr (M == 2) return two;
    else return three;
  }
  Eigen::Matrix<Scalar, N, 2> two;
  Eigen::Matrix<Scalar, N, 3> three;
};

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
