/// @file rnea.hpp
/// Inverse dynamics by the recursive Newton-Euler algorithm in planar spatial vectors, O(n): rnea,
/// nonlinear_effects and gravity.
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// The two passes of the RNEA without friction: out = H qdd + h + g. Leaves data.v, data.a and the joint
/// forces data.f (the force that link i-1 exerts on link i, in frame i) for the derivatives. Needs data.cq, data.sq.
template <typename Scalar, int N, typename Dqd, typename Dqdd, typename Dout>
void rnea_passes(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dqd>& qd,
                 const Eigen::MatrixBase<Dqdd>& qdd, Eigen::MatrixBase<Dout>& out) {
  const int n = model.n();
  Vector3<Scalar> v = Vector3<Scalar>::Zero();
  Vector3<Scalar> a(Scalar(0), Scalar(0), model.g0());  // gravity as an upward acceleration of the base
  for (int i = 0; i < n; ++i) {                           // forward: velocities, accelerations, net forces
    const PlanarTransform<Scalar> X = joint_transform(model, data, i);
    v = X.apply(v);
    v(0) += qd(i);  // v_i = X_i v_{i-1} + S qd_i
    a = X.apply(a);
    a(0) += qdd(i);  // a_i = X_i a_{i-1} + S qdd_i + v_i x S qd_i, with v x S = [0, vy, -vx]
    a(1) += qd(i) * v(2);
    a(2) -= qd(i) * v(1);
    data.v.col(i) = v;
    data.a.col(i) = a;
    data.f.col(i) = link_inertia(model, i).net_force(v, a);  // I_i a_i + v_i x* I_i v_i
  }
  Vector3<Scalar> F = data.f.col(n - 1);
  out(n - 1) = F(0);
  for (int i = n - 2; i >= 0; --i) {  // backward: f_i += X_{i+1}^T f_{i+1}, tau_i = S^T f_i
    F = joint_transform(model, data, i + 1).apply_transpose(F) + data.f.col(i);
    data.f.col(i) = F;
    out(i) = F(0);
  }
}
}  // namespace detail

/// \brief Inverse dynamics tau = H(q) qdd + h(q, qd) + B qd + g(q) (paper eq. 7) by the recursive Newton-Euler
/// algorithm, O(n).
///
/// Forward pass, link frames i = 1..n: v_i = X_i v_{i-1} + S qd_i, a_i = X_i a_{i-1} + S qdd_i + qd_i v_i x S,
/// f_i = I_i a_i + v_i x* I_i v_i, with a_0 = [0, 0, g0] (gravity as a base acceleration) and S = [1, 0, 0].
/// Backward pass, i = n..1: tau_i = S^T f_i, f_{i-1} += X_i^T f_i. The tip load is a point mass of link n.
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param qdd   joint accelerations [rad/s^2] (dim n)
/// \return data.tau, the joint torques [N m] (dim n); also data.v, data.a, data.f of every link.
/// \note rnea(q, qd, qdd) = crba(q) qdd + nonlinear_effects(q, qd), and rnea(q, 0, 0) = gravity(q).
///       Cost (counted with OpCounter): 53 flops and one sin and cos per joint (53 n - 5), plus 0, 2n or
///       2n^2 + n flops for B qd (no, diagonal or full friction).
///       Featherstone, RBDA, ch. 5.3 (Table 5.1), in the planar vectors of ch. 2.15.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
const typename Data<Scalar, N>::Vector& rnea(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                             const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd,
                                             const Eigen::MatrixBase<Dqdd>& qdd) {
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  detail::check_joint_vector(model, data, "qdd", qdd);
  detail::update_joint_sincos(data, q);
  detail::rnea_passes(model, data, qd, qdd, data.tau);
  detail::add_friction(model, qd, data.tau);
  return data.tau;
}

/// \brief The torques that keep the arm from accelerating: h(q, qd) + B qd + g(q), O(n).
///
/// \param q  joint angles [rad] (dim n)
/// \param qd joint velocities [rad/s] (dim n)
/// \return data.nle [N m] (dim n)
/// \note Equal to rnea(q, qd, 0); forward dynamics solves H qdd = tau - nonlinear_effects. Featherstone, RBDA, ch. 5.3.
template <typename Scalar, int N, typename Dq, typename Dqd>
const typename Data<Scalar, N>::Vector& nonlinear_effects(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                          const Eigen::MatrixBase<Dq>& q,
                                                          const Eigen::MatrixBase<Dqd>& qd) {
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  detail::update_joint_sincos(data, q);
  detail::rnea_passes(model, data, qd, Data<Scalar, N>::Vector::Zero(model.n()), data.nle);
  detail::add_friction(model, qd, data.nle);
  return data.nle;
}

/// \brief The gravity torques g(q) = dV/dq, O(n).
///
/// \param q joint angles [rad] (dim n)
/// \return data.g [N m] (dim n), the same vector dynmodel computes by the paper's eq. (15).
/// \note Equal to rnea(q, 0, 0) and to g0 M J_com(2, :)^T with the total mass M (energy.hpp). Featherstone, RBDA, ch. 5.3.
template <typename Scalar, int N, typename Dq>
const typename Data<Scalar, N>::Vector& gravity(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                const Eigen::MatrixBase<Dq>& q) {
  detail::check_joint_vector(model, data, "q", q);
  detail::update_joint_sincos(data, q);
  const auto zero = Data<Scalar, N>::Vector::Zero(model.n());
  detail::rnea_passes(model, data, zero, zero, data.g);
  return data.g;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
