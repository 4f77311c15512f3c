/// @file kinematics.hpp
/// Direct kinematics in O(n): tip position, Jacobian, its time derivative, Jd qd, joint and centre-of-mass positions.
#pragma once

#include <nrplanar/abi.hpp>

#include "data.hpp"
#include "sincos.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief x = p(q), J, Jd and Jd qd of the tip (paper eq. 1) and the positions of all joints and centres of mass,
/// in O(n) instead of kinmodel's O(n^2).
///
/// One pass base to tip accumulates phi_i = phi_{i-1} + q_i (eq. 2), the joint positions p_{i+1} = p_i + r_i with
/// r_i = l_i (cos phi_i, sin phi_i), their velocities pd_{i+1} = pd_i + phid_i z x r_i (phid_i = qd_1 + ... + qd_i)
/// and the tip acceleration at qdd = 0, Jd qd = -sum_i phid_i^2 r_i. Then column j needs only the tip and joint j:
/// J(:, j) = z x (x - p_j) (eqs. 4-5) and Jd(:, j) = z x (xd - pd_j), where z x (a, b) = (-b, a).
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \return data, with data.x (2) [m], data.J (2 x n) [m/rad], data.Jd (2 x n) [m/(rad s)], data.Jdqd (2) [m/s^2],
///         data.joints (2 x (n+1)) [m] (base, joints 2..n, tip), data.joints_vel (2 x (n+1)) [m/s],
///         data.com (2 x n) [m], data.r (2 x n) [m] and data.phi, data.cphi, data.sphi: everything kinmodel fills.
/// \note The same results as kinmodel (eqs. 2-6) and Jdqd = Jd qd. 23 flops and one sin and cos per joint.
///       Featherstone, RBDA, ch. 4 (kinematics of a chain, planar case).
template <typename Scalar, int N, typename Dq, typename Dqd>
const Data<Scalar, N>& fast_kinematics(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                       const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd) {
  using Vector2 = typename Data<Scalar, N>::Vector2;
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  const int n = model.n();
  Scalar phi(0), phid(0);
  for (int i = 0; i < n; ++i) data.phi(i) = phi += q(i);
  detail::sincos(data.phi, data.sphi, data.cphi);  // one vectorised pass (double)
  data.joints.col(0).setZero();
  data.joints_vel.col(0).setZero();
  data.Jdqd.setZero();
  for (int i = 0; i < n; ++i) {  // base to tip
    phid += qd(i);
    const Vector2 e(data.cphi(i), data.sphi(i));
    const Vector2 ri = model.L()(i) * e;
    data.joints.col(i + 1) = data.joints.col(i) + ri;
    data.joints_vel.col(i + 1) = data.joints_vel.col(i) + phid * Vector2(-ri(1), ri(0));
    data.Jdqd -= (phid * phid) * ri;  // centripetal acceleration of each link vector
    data.com.col(i) = data.joints.col(i) + model.Lc()(i) * e;
  }
  data.x = data.joints.col(n);
  for (int j = 0; j < n; ++j) {
    data.r.col(j) = data.x - data.joints.col(j);
    data.J(0, j) = -data.r(1, j);
    data.J(1, j) = data.r(0, j);
    data.Jd(0, j) = data.joints_vel(1, j) - data.joints_vel(1, n);
    data.Jd(1, j) = data.joints_vel(0, n) - data.joints_vel(0, j);
  }
  return data;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
