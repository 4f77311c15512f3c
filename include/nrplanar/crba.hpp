/// @file crba.hpp
/// The joint-space inertia matrix H(q) by the composite-rigid-body algorithm in planar spatial vectors, O(n^2).
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief The inertia matrix H(q) of tau = H qdd + h + B qd + g (paper eq. 7) by the composite-rigid-body
/// algorithm, O(n^2).
///
/// Backward pass i = n..1: the composite inertia of links i..n (and the load) in frame i,
/// Ic_i = I_i + X_{i+1}^T Ic_{i+1} X_{i+1}; then F = Ic_i S gives H_ii = S^T F, and walking F down the chain,
/// F <- X_j^T F, gives H_ij = H_ji = S^T F for j = i-1..1.
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \return data.H [kg m^2] (dim n x n), full and symmetric (both triangles are written).
/// \note Equal to dynmodel's H (paper eqs. 8-11) and to the columns rnea(q, 0, e_j) - rnea(q, 0, 0) without
///       friction. H is positive definite when every joint carries some inertia. Cost (counted with OpCounter):
///       about 35 flops and one sin and cos per joint plus 8 per entry below the diagonal. Featherstone, RBDA, ch. 6.2 (Table 6.2).
template <typename Scalar, int N, typename Dq>
const typename Data<Scalar, N>::Matrix& crba(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                             const Eigen::MatrixBase<Dq>& q) {
  using Matrix3 = detail::Matrix3<Scalar>;
  using Vector3 = detail::Vector3<Scalar>;
  detail::check_joint_vector(model, data, "q", q);
  detail::update_joint_sincos(data, q);
  const int n = model.n();
  Matrix3 Ic = Matrix3::Zero();
  for (int i = n - 1; i >= 0; --i) {
    if (i + 1 < n) Ic = detail::joint_transform(model, data, i + 1).congruence_symmetric(Ic);
    detail::link_inertia(model, i).add_to(Ic);
    Vector3 F = Ic.col(0);
    data.H(i, i) = F(0);
    for (int j = i; j > 0; --j) {
      F = detail::joint_transform(model, data, j).apply_transpose(F);
      data.H(i, j - 1) = data.H(j - 1, i) = F(0);
    }
  }
  return data.H;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
