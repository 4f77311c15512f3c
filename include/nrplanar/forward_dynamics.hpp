/// @file forward_dynamics.hpp
/// Forward dynamics by factoring the inertia matrix: crba, nonlinear_effects and a Cholesky solve,
/// O(n^2) + n^3/6 multiply-adds.
#pragma once

#include <nrplanar/abi.hpp>

#include "crba.hpp"
#include "rnea.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// L L^T = A in place: the lower triangle of A becomes L, the strict upper triangle is left alone.
/// Plain loops, so every Scalar works and nothing is allocated.
/// \throws std::invalid_argument when A is not (numerically) positive definite.
template <typename D>
void cholesky_in_place(Eigen::MatrixBase<D>& A) {
  using std::sqrt;
  using Scalar = typename D::Scalar;
  const Eigen::Index n = A.rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    Scalar d = A(j, j);
    for (Eigen::Index k = 0; k < j; ++k) d -= A(j, k) * A(j, k);
    if (!(value_of(d) > 0)) fail("H", "is not positive definite (pivot " + std::to_string(j) + ")");
    A(j, j) = sqrt(d);
    for (Eigen::Index i = j + 1; i < n; ++i) {
      Scalar s = A(i, j);
      for (Eigen::Index k = 0; k < j; ++k) s -= A(i, k) * A(j, k);
      A(i, j) = s / A(j, j);
    }
  }
}

/// x <- (L L^T)^-1 x for the factor of cholesky_in_place; x is any vector expression (e.g. a matrix column).
template <typename DL, typename Dx>
void cholesky_solve_in_place(const Eigen::MatrixBase<DL>& L, Dx&& x) {
  using Scalar = typename DL::Scalar;
  const Eigen::Index n = L.rows();
  for (Eigen::Index i = 0; i < n; ++i) {  // L y = x
    Scalar s = x(i);
    for (Eigen::Index k = 0; k < i; ++k) s -= L(i, k) * x(k);
    x(i) = s / L(i, i);
  }
  for (Eigen::Index i = n - 1; i >= 0; --i) {  // L^T x = y
    Scalar s = x(i);
    for (Eigen::Index k = i + 1; k < n; ++k) s -= L(k, i) * x(k);
    x(i) = s / L(i, i);
  }
}
}  // namespace detail

/// \brief Forward dynamics qdd = H^-1 (tau - h - B qd - g) (paper eq. 7) by a Cholesky factorisation of H.
///
/// H from crba (O(n^2)), h + B qd + g from nonlinear_effects (O(n)), then H = L L^T (n^3/6 mul-adds) and two
/// triangular solves (n^2). Cheaper than aba only for small n; mainly the cross-check of aba.
///
/// \param model the arm (n joints); H must be positive definite
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param tau   joint torques [N m] (dim n)
/// \return data.qdd [rad/s^2] (dim n); also data.H, data.nle and the factor data.Hchol (lower triangle).
/// \throws std::invalid_argument when H is not positive definite.
/// \note Equal to aba(q, qd, tau) up to rounding. Featherstone, RBDA, ch. 6.1 and 6.5.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dtau>
const typename Data<Scalar, N>::Vector& forward_dynamics(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                         const Eigen::MatrixBase<Dq>& q,
                                                         const Eigen::MatrixBase<Dqd>& qd,
                                                         const Eigen::MatrixBase<Dtau>& tau) {
  detail::check_joint_vector(model, data, "tau", tau);
  detail::require_full(data, "forward_dynamics");
  crba(model, data, q);
  nonlinear_effects(model, data, q, qd);
  data.Hchol = data.H;
  detail::cholesky_in_place(data.Hchol);
  data.qdd = tau - data.nle;
  detail::cholesky_solve_in_place(data.Hchol, data.qdd);
  return data.qdd;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
