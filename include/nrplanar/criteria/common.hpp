/// @file criteria/common.hpp
/// Pieces shared by the criteria: the contraction of a 2 x n matrix with dJ/dq_k for every k (eq. 6), the
/// adjugate route through singular J J^T, and 2 x 2 eigenvectors.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>

#include "../control/common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// <G, dJ/dq_k> for every k, with dJ(:, j)/dq_k = -r(:, max(j, k)) (eq. 6) from data.r: O(n^2) for all k.
/// Uses the running sums S_k = sum_{j<=k} G(:, j), since max(j, k) = k for j <= k and = j for j > k.
template <typename Scalar, int N, typename DG, typename Dout>
void contract_dJ(const Data<Scalar, N>& data, const Eigen::MatrixBase<DG>& G, Eigen::MatrixBase<Dout>& out) {
  const int n = data.n;
  // tail(k) = sum_{j>k} G(:, j).r(:, j), from the tip down.
  Scalar tail(0);
  for (int k = n - 1; k >= 0; --k) {
    out(k) = tail;
    tail += G(0, k) * data.r(0, k) + G(1, k) * data.r(1, k);
  }
  Scalar s0(0), s1(0);
  for (int k = 0; k < n; ++k) {
    s0 += G(0, k);
    s1 += G(1, k);
    out(k) = -(out(k) + s0 * data.r(0, k) + s1 * data.r(1, k));
  }
}

/// The adjugate of a 2 x 2 matrix: adj(A) = det(A) A^{-1}, defined (and polynomial) also where A is singular.
template <typename Scalar>
Matrix2<Scalar> adjugate2(const Matrix2<Scalar>& A) {
  Matrix2<Scalar> adj;
  adj << A(1, 1), -A(0, 1), -A(1, 0), A(0, 0);
  return adj;
}

/// sqrt(max(det A, 0)) for A = M M^T >= 0, whose computed determinant may come out a rounding error below 0.
template <typename Scalar>
Scalar sqrt_det_psd2(const Matrix2<Scalar>& A) {
  using std::sqrt;
  const Scalar det = A.determinant();
  return value_of(det) > 0 ? sqrt(det) : Scalar(0);
}

/// True when the symmetric positive semidefinite 2 x 2 matrix A = J J^T is singular to rounding:
/// sigma_min(J)/sigma_max(J) <= 1e-10, where what is computed from J is rounding noise, not geometry.
template <typename Scalar>
bool singular_to_rounding(const Matrix2<Scalar>& A) {
  Scalar lmin, lmax;
  eig2(A, lmin, lmax);
  return !(value_of(lmin) > 1e-20 * value_of(lmax));
}

/// A unit eigenvector of the symmetric 2 x 2 matrix A for its eigenvalue lambda.
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> eigvec2(const Matrix2<Scalar>& A, const Scalar& lambda) {
  Eigen::Matrix<Scalar, 2, 1> a(A(0, 1), lambda - A(0, 0)), b(lambda - A(1, 1), A(1, 0));
  Eigen::Matrix<Scalar, 2, 1> v = value_of(a.squaredNorm()) >= value_of(b.squaredNorm()) ? a : b;
  if (value_of(v.squaredNorm()) == 0) v << Scalar(1), Scalar(0);  // A is a multiple of I: any vector
  return v / v.norm();
}

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
