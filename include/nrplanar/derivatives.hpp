/// @file derivatives.hpp
/// Analytic derivatives of the inverse dynamics (O(n^2), recursive) and of the forward dynamics (via H^-1).
#pragma once

#include <nrplanar/abi.hpp>

#include "aba.hpp"
#include "forward_dynamics.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// One column of d tau / d(q or qd): the tangent of rnea along a direction that first acts at joint j.
/// dv, da: the tangents of v_j and a_j; dF: the extra tangent of the force passed on through X_j (its rotation).
/// Links before j do not move, so the forward tangents start at j; the backward one runs over the whole chain.
/// Needs data.v, data.a, data.f from rnea_passes.
template <typename Scalar, int N, typename Dqd, typename Dcol>
void rnea_tangent(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dqd>& qd, int j,
                  Vector3<Scalar> dv, Vector3<Scalar> da, const Vector3<Scalar>& dF, Dcol&& col) {
  const int n = model.n();
  for (int i = j; i < n; ++i) {  // forward: d v_i = X_i d v_{i-1}, d a_i = X_i d a_{i-1} + qd_i d v_i x S
    if (i > j) {
      const PlanarTransform<Scalar> X = joint_transform(model, data, i);
      dv = X.apply(dv);
      da = X.apply(da) + qd(i) * cross_axis(dv);
    }
    const LinkInertia<Scalar> I = link_inertia(model, i);
    const Vector3<Scalar> vi = data.v.col(i);
    data.df.col(i) = I * da + cross_force(dv, I * vi) + cross_force(vi, I * dv);
  }
  for (int i = n - 1; i > j; --i) {  // backward over the moving links
    col(i) = data.df(0, i);
    const Vector3<Scalar> fi = data.df.col(i);
    data.df.col(i - 1) += joint_transform(model, data, i).apply_transpose(fi);
  }
  col(j) = data.df(0, j);
  Vector3<Scalar> F = data.df.col(j) + dF;
  for (int i = j; i > 0; --i) {  // backward over the links before j, which only pass the force on
    F = joint_transform(model, data, i).apply_transpose(F);
    col(i - 1) = F(0);
  }
}
}  // namespace detail

/// \brief The partial derivatives of the inverse dynamics tau = rnea(q, qd, qdd): d tau / dq and d tau / dqd, O(n^2).
///
/// Differentiating the RNEA recursions: joint j enters only through X_j, and d(X_j m)/dq_j = (X_j m) x S,
/// d(X_j^T f)/dq_j = X_j^T (S x* f). So column j starts at link j with d v_j = v_j x S, d a_j = a_j x S (q_j)
/// or d v_j = S, d a_j = v_j x S (qd_j), propagates d v, d a outward as in the forward pass with
/// d f_i = I_i d a_i + d v_i x* I_i v_i + v_i x* I_i d v_i, and sums the force tangents inward, adding S x* f_j at
/// joint j for q_j. One O(n) pass per column; the friction adds B to d tau / dqd.
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param qdd   joint accelerations [rad/s^2] (dim n)
/// \return data.dtau_dq [N m/rad] (dim n x n); also data.dtau_dqd [N m s/rad] (dim n x n) and data.tau = rnea.
/// \note d tau / dqdd = crba(q). Cost: about 85 n^2 flops (OpCounter).
///       Carpentier and Mansard, "Analytical derivatives of rigid body dynamics
///       algorithms", RSS 2018; Featherstone, RBDA, ch. 5.3.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
const typename Data<Scalar, N>::Matrix& rnea_derivatives(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                         const Eigen::MatrixBase<Dq>& q,
                                                         const Eigen::MatrixBase<Dqd>& qd,
                                                         const Eigen::MatrixBase<Dqdd>& qdd) {
  using Vector3 = detail::Vector3<Scalar>;
  rnea(model, data, q, qd, qdd);
  const Vector3 S(Scalar(1), Scalar(0), Scalar(0));
  for (int j = 0; j < model.n(); ++j) {
    const Vector3 vj = data.v.col(j), aj = data.a.col(j), fj = data.f.col(j);
    detail::rnea_tangent(model, data, qd, j, detail::cross_axis(vj), detail::cross_axis(aj),
                         detail::axis_cross_force(fj), data.dtau_dq.col(j));
    detail::rnea_tangent(model, data, qd, j, S, detail::cross_axis(vj), Vector3(Vector3::Zero()),
                         data.dtau_dqd.col(j));
  }
  data.dtau_dqd += model.B();
  return data.dtau_dq;
}

/// \brief The partial derivatives of the forward dynamics qdd = aba(q, qd, tau): d qdd / dq, d qdd / dqd and
/// d qdd / dtau = H^-1.
///
/// Differentiating H(q) qdd + n(q, qd) = tau at the solution qdd gives H d qdd = d tau - (d rnea) (Carpentier and
/// Mansard), so d qdd / dq = -H^-1 d tau / dq and d qdd / dqd = -H^-1 d tau / dqd, with the rnea derivatives taken
/// at qdd. Cost: aba O(n), rnea_derivatives O(n^2), crba O(n^2), Cholesky n^3/6 and the solves 2 n^3 mul-adds.
///
/// \param model the arm (n joints); H must be positive definite
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param tau   joint torques [N m] (dim n)
/// \return data.dqdd_dq [1/s^2] (dim n x n); also data.dqdd_dqd [1/s] (dim n x n), data.Minv = d qdd / dtau
///         [1/(kg m^2)] (dim n x n), data.qdd, data.H, data.Hchol and the rnea derivatives.
/// \throws std::invalid_argument when H is not positive definite.
/// \note Linearisation: d qdd = dqdd_dq dq + dqdd_dqd dqd + Minv dtau. Carpentier and Mansard, RSS 2018.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dtau>
const typename Data<Scalar, N>::Matrix& aba_derivatives(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                        const Eigen::MatrixBase<Dq>& q,
                                                        const Eigen::MatrixBase<Dqd>& qd,
                                                        const Eigen::MatrixBase<Dtau>& tau) {
  aba(model, data, q, qd, tau);
  rnea_derivatives(model, data, q, qd, data.qdd);
  crba(model, data, q);
  data.Hchol = data.H;
  detail::cholesky_in_place(data.Hchol);
  const int n = model.n();
  data.Minv.setIdentity();
  data.dqdd_dq = -data.dtau_dq;
  data.dqdd_dqd = -data.dtau_dqd;
  for (int j = 0; j < n; ++j) {
    detail::cholesky_solve_in_place(data.Hchol, data.Minv.col(j));
    detail::cholesky_solve_in_place(data.Hchol, data.dqdd_dq.col(j));
    detail::cholesky_solve_in_place(data.Hchol, data.dqdd_dqd.col(j));
  }
  return data.dqdd_dq;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
