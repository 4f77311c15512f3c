/// @file dynmodel.hpp
/// The Lagrangian model tau = H qdd + h + B qd + g (paper eq. 7) by the paper's route, eqs. (8)-(15), O(n^3).
#pragma once

#include <nrplanar/abi.hpp>

#include "kinmodel.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// Adds one body carried by joints 1..l+1 (mass m at centre C, inertia I about C) to data.H and data.h.
/// Needs data.joints from kinmodel; uses data.JL and data.JLd as workspace.
template <typename Scalar, int N, typename Dqd>
void add_body(Data<Scalar, N>& data, const Eigen::MatrixBase<Dqd>& qd, int l,
              const Eigen::Matrix<Scalar, 2, 1>& C, const Scalar& m, const Scalar& I) {
  for (int j = 0; j <= l; ++j) {  // eq. (10): JL(:, j) = e_z x (C - p_j)
    data.JL(0, j) = data.joints(1, j) - C(1);
    data.JL(1, j) = C(0) - data.joints(0, j);
  }
  for (int j = 0; j <= l; ++j) {  // eqs. (13)-(14): dJL(:, j)/dq_k = -(C - p_r), r = max(j, k)
    Scalar a(0), b(0);
    for (int k = 0; k <= l; ++k) {
      const int r = k > j ? k : j;
      a += qd(k) * (C(0) - data.joints(0, r));
      b += qd(k) * (C(1) - data.joints(1, r));
    }
    data.JLd(0, j) = -a;
    data.JLd(1, j) = -b;
  }
  for (int j = 0; j <= l; ++j)  // eqs. (8), (11)
    for (int k = 0; k <= j; ++k) {
      const Scalar Hjk = m * (data.JL(0, j) * data.JL(0, k) + data.JL(1, j) * data.JL(1, k)) + I;
      data.H(j, k) += Hjk;
      if (k != j) data.H(k, j) += Hjk;
    }
  // eq. (12) with dH/dq_k = m (dJL_k' JL + JL' dJL_k): sum_jk dH_ij/dq_k qd_j qd_k = m (JLd(:, i).v + JL(:, i).a)
  // and 1/2 sum_jk dH_jk/dq_i qd_j qd_k = m v.(dJL_i qd) = m v.JLd(:, i), because dJL(:, j)/dq_k is symmetric
  // in j and k (eq. 14). The v terms cancel, leaving h_i = m JL(:, i).a with v = JL qd, a = JLd qd.
  // The inertia I adds nothing: its Jacobian (eq. 11) does not depend on q.
  Scalar ax(0), ay(0);
  for (int k = 0; k <= l; ++k) {
    ax += data.JLd(0, k) * qd(k);
    ay += data.JLd(1, k) * qd(k);
  }
  for (int i = 0; i <= l; ++i) data.h(i) += m * (data.JL(0, i) * ax + data.JL(1, i) * ay);
}
}  // namespace detail

/// \brief The complete model of the M-file dynmodel: x, J, Jd (eqs. 2-6) and H, h, g of tau = H qdd + h + B qd + g (7).
///
/// H = sum_i m_i JL_i' JL_i + I_i [1_{i x i} 0; 0 0] (8)-(11) with the centre-of-mass Jacobians JL_i of (10);
/// h from h_ijk = dH_ij/dq_k - 1/2 dH_jk/dq_i (12) with the derivatives of JL_i (13)-(14); g by the recursion (15).
/// The load m_load enters as a point mass at the tip (its JL is J). Friction B qd is not part of h (eq. 7).
/// Note: the paper prints (15) with sum_{k=i}^n m_k; the links beyond joint i are k = i+1..n (the test against the
/// gradient of the potential energy shows it), so g_i = g_{i+1} + g0 (m_i l_ci + (sum_{k>i} m_k + m_load) l_i) cos phi_i.
///
/// \param q  joint angles [rad] (dim n)
/// \param qd joint velocities [rad/s] (dim n)
/// \return data, whose members hold the results: data.H (n x n, symmetric), data.h (n), data.g (n), data.com
///         (2 x n), and all of kinmodel's.
/// \note O(n^3) like the paper's Table 1; crba, rnea and gravity give the same in O(n^2) and O(n).
template <typename Scalar, int N, typename Dq, typename Dqd>
const Data<Scalar, N>& dynmodel(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                               const Eigen::MatrixBase<Dq>& q, const Eigen::MatrixBase<Dqd>& qd) {
  kinmodel(model, data, q, qd);
  detail::require_full(data, "dynmodel");
  const int n = model.n();
  const auto& Lc = model.Lc();
  data.H.setZero();
  data.h.setZero();
  for (int l = 0; l < n; ++l) {
    data.com(0, l) = data.joints(0, l) + Lc(l) * data.cphi(l);  // eq. (9)
    data.com(1, l) = data.joints(1, l) + Lc(l) * data.sphi(l);
    detail::add_body(data, qd, l, Eigen::Matrix<Scalar, 2, 1>(data.com.col(l)), model.m()(l), model.I()(l));
  }
  // always, even for m_load = 0: a branch on the value would drop the derivatives with respect to m_load
  detail::add_body(data, qd, n - 1, data.x, model.m_load(), Scalar(0));

  Scalar outboard = model.m_load();  // mass beyond joint i: sum_{k>i} m_k + m_load
  for (int i = n - 1; i >= 0; --i) {  // eq. (15), corrected sum
    data.g(i) = model.g0() * (model.m()(i) * Lc(i) + outboard * model.L()(i)) * data.cphi(i);
    if (i + 1 < n) data.g(i) += data.g(i + 1);
    outboard += model.m()(i);
  }
  return data;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
