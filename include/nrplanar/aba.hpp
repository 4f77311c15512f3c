/// @file aba.hpp
/// Forward dynamics by the articulated-body algorithm in planar spatial vectors, O(n).
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief Forward dynamics qdd = H^-1 (tau - h - B qd - g) (paper eq. 7) by the articulated-body algorithm, O(n).
///
/// Pass 1, i = 1..n: v_i = X_i v_{i-1} + S qd_i, c_i = qd_i v_i x S, IA_i = I_i, pA_i = v_i x* I_i v_i.
/// Pass 2, i = n..1: U_i = IA_i S, D_i = S^T U_i, u_i = tau_i - (B qd)_i - S^T pA_i, and the parent receives
///   IA_{i-1} += X_i^T (IA_i - U_i U_i^T / D_i) X_i, pA_{i-1} += X_i^T (pA_i + Ia_i c_i + U_i u_i / D_i).
/// Pass 3, i = 1..n: a' = X_i a_{i-1} + c_i, qdd_i = (u_i - U_i^T a') / D_i, a_i = a' + S qdd_i, a_0 = [0, 0, g0].
///
/// \param model the arm (n joints); every D_i must be > 0, i.e. H positive definite
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param tau   joint torques [N m] (dim n)
/// \return data.qdd [rad/s^2] (dim n); also data.v, data.a, data.c, data.pA, data.IA, data.u and data.UD.
/// \throws std::invalid_argument when a joint carries no inertia (nothing beyond it has mass off its axis or a
///         moment of inertia): H is singular there and qdd undefined.
/// \note aba(q, qd, rnea(q, qd, qdd)) = qdd, and aba = forward_dynamics (Cholesky of H) up to rounding.
///       Cost (counted with OpCounter): 101 flops and one sin and cos per joint (101 n - 37), plus 0, 2n or
///       2n^2 + n flops for B qd (no, diagonal or full friction).
///       Featherstone, RBDA, ch. 7.3 (Table 7.1), in the planar vectors of ch. 2.15.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dtau>
const typename Data<Scalar, N>::Vector& aba(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                            const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd,
                                            const Eigen::MatrixBase<Dtau>& tau) {
  using Vector3 = detail::Vector3<Scalar>;
  using Matrix3 = detail::Matrix3<Scalar>;
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  detail::check_joint_vector(model, data, "tau", tau);
  detail::update_joint_sincos(data, q);
  const int n = model.n();
  data.u = tau;
  detail::add_friction(model, -qd, data.u);  // tau - B qd

  Vector3 v = Vector3::Zero();
  for (int i = 0; i < n; ++i) {  // pass 1: velocities and the bias terms of each link on its own
    v = detail::joint_transform(model, data, i).apply(v);
    v(0) += qd(i);
    data.v.col(i) = v;
    data.c.col(i) << Scalar(0), qd(i) * v(2), -qd(i) * v(1);  // qd_i v_i x S
    data.pA.col(i) = detail::link_inertia(model, i).bias_force(v);
  }
  Matrix3 IA = Matrix3::Zero();  // what the links beyond i contribute to IA_i, then IA_i itself
  Vector3 pA = Vector3::Zero();
  for (int i = n - 1; i >= 0; --i) {  // pass 2: articulated inertias and bias forces, tip to base
    detail::link_inertia(model, i).add_to(IA);
    pA += data.pA.col(i);
    data.IA.template middleCols<3>(3 * i) = IA;
    data.pA.col(i) = pA;
    if (!(value_of(IA(0, 0)) > 0))  // nothing to accelerate: H is singular, qdd undefined
      detail::fail("aba", "joint " + std::to_string(i + 1) + " carries no inertia (the links beyond it have no mass "
                   "off its axis and no moment of inertia), so H is singular");
    // U = IA S = IA.col(0), D = U_0; pass 3 needs U_1 / D, U_2 / D and u / D, kept so that it divides nothing
    const Scalar ui = data.u(i) - pA(0), invD = Scalar(1) / IA(0, 0);
    const Scalar u1 = IA(1, 0) * invD, u2 = IA(2, 0) * invD, uD = ui * invD;
    data.u(i) = ui;
    data.UD.col(i) << u1, u2, uD;
    if (i == 0) break;
    // Ia = IA - U U^T / D has a zero first row and column (S^T Ia = 0), so only its 2 x 2 block [a b; b e] is
    // formed; c_i = [0, c1, c2] and U / D shorten pa = pA + Ia c + U u / D the same way.
    const Scalar a = IA(1, 1) - u1 * IA(1, 0), b = IA(2, 1) - u1 * IA(2, 0), e = IA(2, 2) - u2 * IA(2, 0);
    const Scalar c1 = data.c(1, i), c2 = data.c(2, i);
    const Vector3 pa(pA(0) + ui, pA(1) + a * c1 + b * c2 + IA(1, 0) * uD, pA(2) + b * c1 + e * c2 + IA(2, 0) * uD);
    const detail::PlanarTransform<Scalar> X = detail::joint_transform(model, data, i);
    IA = X.congruence_projected(a, b, e);  // X_i^T Ia X_i, what link i passes to its parent
    pA = X.apply_transpose(pa);
  }
  Vector3 a(Scalar(0), Scalar(0), model.g0());  // gravity as an upward acceleration of the base
  for (int i = 0; i < n; ++i) {                  // pass 3: accelerations, base to tip
    a = detail::joint_transform(model, data, i).apply(a);
    a(1) += data.c(1, i);
    a(2) += data.c(2, i);  // a' = X_i a_{i-1} + c_i
    // qdd_i = (u_i - U^T a') / D, so a_i(0) = a'(0) + qdd_i = u_i / D - (U_1 a'(1) + U_2 a'(2)) / D
    const Scalar a0 = data.UD(2, i) - data.UD(0, i) * a(1) - data.UD(1, i) * a(2);
    data.qdd(i) = a0 - a(0);
    a(0) = a0;
    data.a.col(i) = a;
  }
  return data.qdd;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
