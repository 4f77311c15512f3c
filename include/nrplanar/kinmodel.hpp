/// @file kinmodel.hpp
/// Direct kinematics x, J, Jd of an n-R planar arm by the paper's recursive equations (2)-(6), O(n^2).
#pragma once

#include <nrplanar/abi.hpp>

#include "data.hpp"
#include "sincos.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief Tip position x = p(q), Jacobian J and its derivative Jd (paper eqs. 1-6), the M-file kinmodel.
///
/// phi_i = phi_{i-1} + q_i (2); (x_i, y_i) = (x_{i+1}, y_{i+1}) + l_i (cos phi_i, sin phi_i), i = n..1 (3),
/// where (x_i, y_i) is the tip relative to joint i; then J(:, j) = (-y_j, x_j) with no further work (4, 5), and
/// dJ(:, j)/dq_k = -(x_r, y_r) with r = max(j, k) (6), so Jd(:, j) = -sum_k qd_k (x_r, y_r).
/// Note: the paper prints (6) with the condition "j <= i and k <= i", which for the tip (i = 1) would keep only
/// j = k = 1; the second derivative of the tip has no such condition (the test against AutoDiff shows it).
///
/// \param q  joint angles [rad] (dim n)
/// \param qd joint velocities [rad/s] (dim n)
/// \return data, whose members hold the results: data.x (2), data.J (2 x n), data.Jd (2 x n), data.joints
///         (2 x (n+1)), and the partial results data.phi, data.cphi, data.sphi, data.r.
/// \note O(n^2) like the paper's Table 1; fast_kinematics gives the same in O(n).
template <typename Scalar, int N, typename Dq, typename Dqd>
const Data<Scalar, N>& kinmodel(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                               const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd) {
  detail::check_joint_vector(model, data, "q", q);
  detail::check_joint_vector(model, data, "qd", qd);
  const int n = model.n();
  const auto& L = model.L();

  Scalar phi(0);
  for (int i = 0; i < n; ++i) data.phi(i) = phi += q(i);  // eq. (2)
  detail::sincos(data.phi, data.sphi, data.cphi);
  Scalar xi(0), yi(0);
  for (int i = n - 1; i >= 0; --i) {  // eq. (3), from the tip down to the base
    xi += L(i) * data.cphi(i);
    yi += L(i) * data.sphi(i);
    data.r(0, i) = xi;
    data.r(1, i) = yi;
  }
  data.x = data.r.col(0);
  for (int j = 0; j < n; ++j) {  // eq. (5)
    data.J(0, j) = -data.r(1, j);
    data.J(1, j) = data.r(0, j);
    data.joints.col(j) = data.x - data.r.col(j);
  }
  data.joints.col(n) = data.x;
  for (int j = 0; j < n; ++j) {  // eq. (6): Jd(:, j) = -sum_k qd_k r(:, max(j, k))
    Scalar a(0), b(0);
    for (int k = 0; k < n; ++k) {
      const int r = k > j ? k : j;
      a += qd(k) * data.r(0, r);
      b += qd(k) * data.r(1, r);
    }
    data.Jd(0, j) = -a;
    data.Jd(1, j) = -b;
  }
  return data;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
