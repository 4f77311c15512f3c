/// @file crba.hpp
/// The joint-space inertia matrix H(q) by the composite-rigid-body algorithm in planar spatial vectors, O(n^2).
#pragma once

#include <nrplanar/abi.hpp>

#include "spatial.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// One step of crba's walk down the chain: the columns F_i = [Fn_i, Fx_i, Fy_i] of links i = j..n-1, expressed in
/// frame j, go to frame j-1 by X_j^T (PlanarTransform::apply_transpose), and their moments S^T F_i are entries
/// H(i, j-1) and H(j-1, i): Fn holds H's column j and receives nothing, Fn_parent is H's column j-1 and Hrow its
/// row j-1 (stride `stride`). No two pointers reach the same entry, so the loop vectorises without checks.
template <typename Scalar>
void crba_walk(const PlanarTransform<Scalar>& X, int j, int n, int stride, const Scalar* __restrict Fn,
               Scalar* __restrict Fn_parent, Scalar* __restrict Hrow, Scalar* __restrict Fx, Scalar* __restrict Fy) {
  for (int i = j; i < n; ++i) {
    const Scalar fx = X.c * Fx[i] - X.s * Fy[i];
    const Scalar fy = X.s * Fx[i] + X.c * Fy[i];
    const Scalar moment = Fn[i] + X.d * fy;
    Fn_parent[i] = moment;
    Hrow[i * stride] = moment;
    Fx[i] = fx;
    Fy[i] = fy;
  }
}
}  // namespace detail

/// \brief The inertia matrix H(q) of tau = H qdd + h + B qd + g (paper eq. 7) by the composite-rigid-body
/// algorithm, O(n^2).
///
/// Backward pass j = n..1: the composite inertia of links j..n (and the load) in frame j,
/// Ic_j = I_j + X_{j+1}^T Ic_{j+1} X_{j+1}, whose first column F_j = Ic_j S gives H_jj = S^T F_j. Each F_i then
/// walks down the chain, F_i <- X_j^T F_i, and gives H_i,j-1 = S^T F_i (RBDA Table 6.2). Here the walk is done for
/// all the links beyond j at once: at step j every F_i, i >= j, is expressed in frame j and one transform X_j^T
/// takes them all to frame j-1, a loop over i that vectorises and writes H's column j-1 contiguously and its row
/// j-1 (the moment S^T F_i lives in H itself, the force parts in data.Fxy).
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \return data.H [kg m^2] (dim n x n), full and symmetric (both triangles are written).
/// \note Equal to dynmodel's H (paper eqs. 8-11) and to the columns rnea(q, 0, e_j) - rnea(q, 0, 0) without
///       friction. H is positive definite when every joint carries some inertia. Cost (counted with OpCounter):
///       42 flops and one sin and cos per joint and 8 per entry below the diagonal, 4 n^2 + 38 n - 28.
///       Featherstone, RBDA, ch. 6.2 (Table 6.2).
template <typename Scalar, int N, typename Dq>
const typename Data<Scalar, N>::Matrix& crba(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                             const Eigen::MatrixBase<Dq>& q) {
  using Matrix3 = detail::Matrix3<Scalar>;
  detail::check_joint_vector(model, data, "q", q);
  detail::require_full(data, "crba");
  detail::update_joint_sincos(data, q);
  const int n = model.n();
  Scalar* const Fx = data.Fxy.col(0).data();
  Scalar* const Fy = data.Fxy.col(1).data();
  Matrix3 Ic = Matrix3::Zero();
  for (int j = n - 1; j >= 0; --j) {
    if (j + 1 < n) Ic = detail::joint_transform(model, data, j + 1).congruence_symmetric(Ic);
    detail::link_inertia(model, j).add_to(Ic);
    data.H(j, j) = Ic(0, 0);  // F_j = Ic_j S joins the walk
    Fx[j] = Ic(1, 0);
    Fy[j] = Ic(2, 0);
    if (j == 0) break;
    detail::crba_walk(detail::joint_transform(model, data, j), j, n, static_cast<int>(data.H.outerStride()),
                      &data.H(0, j), &data.H(0, j - 1), &data.H(j - 1, 0), Fx, Fy);
  }
  return data.H;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
