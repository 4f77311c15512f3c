/// @file coriolis.hpp
/// The Coriolis matrix C(q, qd) with C qd = h and Hdot - 2C skew-symmetric, by one forward and one backward pass,
/// O(n^2).
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief The Coriolis and centrifugal matrix C(q, qd): h(q, qd) = C qd (paper eq. 12) with Hdot = C + C^T.
///
/// H = sum_k J_k^T I_k J_k gives C = sum_k J_k^T (I_k Jd_k + B_k J_k) with the body matrix
/// B_k = 1/2 (crf(v_k) I_k - I_k crm(v_k) + (I_k v_k)x*bar), where (p)x*bar u = u x* p is skew, so B_k v_k = v_k x* I_k v_k
/// and B_k + B_k^T = dI_k/dt (Echeandia and Wensing). Grouping the sum by joints: forward pass, the link velocities
/// v_i and Sd_i = v_i x S; backward pass, the composites Ic_i = I_i + X^T Ic_{i+1} X and Bc_i = B_i + X^T Bc_{i+1} X,
/// then for j <= i, C_ij = (X_{i<-j}^T Ic_i S) . Sd_j + S^T X_{i<-j}^T Bc_i^T S and
/// C_ji = S^T X_{i<-j}^T (Ic_i Sd_i + Bc_i S), walked down the chain as in crba.
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \return data.C [kg m^2/s] (dim n x n); also data.v.
/// \note C qd = nonlinear_effects(q, qd) - B qd - gravity(q) = dynmodel's h; Hdot - 2C is skew-symmetric, i.e.
///       Hdot = C + C^T, and C is linear in qd (these are the Christoffel-symbol C). Cost: about 235 flops per joint
///       plus 31 per entry below the diagonal (OpCounter). Featherstone, RBDA, ch. 6
///       (composite inertias); S. Echeandia and P. M. Wensing, "Numerical methods to compute the Coriolis matrix and
///       Christoffel symbols for rigid-body systems", J. Comput. Nonlinear Dyn. 16(9), 2021.
template <typename Scalar, int N, typename Dq, typename Dqd>
const typename Data<Scalar, N>::Matrix& coriolis_matrix(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                        const Eigen::MatrixBase<Dq>& q,
                                                        const Eigen::MatrixBase<Dqd>& qd) {
  using Matrix3 = detail::Matrix3<Scalar>;
  using Vector3 = detail::Vector3<Scalar>;
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  detail::require_full(data, "coriolis_matrix");
  detail::update_joint_sincos(data, q);
  const int n = model.n();
  Vector3 v = Vector3::Zero();
  for (int i = 0; i < n; ++i) {  // forward: link velocities
    v = detail::joint_transform(model, data, i).apply(v);
    v(0) += qd(i);
    data.v.col(i) = v;
  }
  Matrix3 Ic = Matrix3::Zero(), Bc = Matrix3::Zero();
  for (int i = n - 1; i >= 0; --i) {  // backward: composites, then row and column i of C
    if (i + 1 < n) {
      const detail::PlanarTransform<Scalar> X = detail::joint_transform(model, data, i + 1);
      Ic = X.congruence_symmetric(Ic);
      Bc = X.congruence(Bc);
    }
    const Matrix3 I = detail::link_inertia(model, i).matrix();
    const Vector3 vi = data.v.col(i);
    const Vector3 p = I * vi;
    Matrix3 P = Matrix3::Zero();  // (p)x*bar: P u = u x* p
    P(0, 1) = p(2);
    P(0, 2) = -p(1);
    P(1, 0) = -p(2);
    P(2, 0) = p(1);
    const Matrix3 crm = detail::crm_matrix(vi);
    Ic += I;
    Bc += Scalar(0.5) * (-crm.transpose() * I - I * crm + P);
    Vector3 f1 = Ic.col(0);
    Vector3 f2 = Bc.row(0).transpose();
    Vector3 g = Ic * detail::cross_axis(vi) + Bc.col(0);
    data.C(i, i) = g(0);
    for (int j = i; j > 0; --j) {
      const detail::PlanarTransform<Scalar> X = detail::joint_transform(model, data, j);
      f1 = X.apply_transpose(f1);
      f2 = X.apply_transpose(f2);
      g = X.apply_transpose(g);
      const Vector3 Sd = detail::cross_axis(Vector3(data.v.col(j - 1)));
      data.C(i, j - 1) = f1.dot(Sd) + f2(0);
      data.C(j - 1, i) = g(0);
    }
  }
  return data.C;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
