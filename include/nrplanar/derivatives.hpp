/// @file derivatives.hpp
/// Analytic derivatives of the inverse dynamics and of the forward dynamics, both O(n^2): per-joint terms in the
/// base frame from two O(n) passes, then one dot product per entry (rnea_derivatives); articulated-body solves
/// for all the columns at once (aba_derivatives).
#pragma once

#include <nrplanar/abi.hpp>

#include "aba.hpp"
#include "rnea.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

namespace detail {
/// The columns of Data::Dw: per-joint terms of rnea_derivatives in the base frame (planar vectors [omega, vx, vy]
/// and [n, fx, fy] taken at the base origin; S_i = [1, py_i, -px_i] is the axis of joint i there).
enum DerivativeTerm : int {
  kPx, kPy,          // position of joint i [m]
  kU1, kU2,          // u_j = S_j x v_{j-1} = [0, u1, u2]
  kW1, kW2,          // w_j = S_j x a_{j-1} - u_j x v_{j-1} = [0, w1, w2]
  kM, kHx, kHy,      // link i (and the load): mass, first moments m c_x, m c_y; then the same of links i..n
  kF0, kF1, kF2,     // link i: I_i a_i + v_i x* I_i v_i; then F_i, the force across joint i
  kB0, kB1, kB2,     // link i: beta_i, the first column of its velocity-product matrix; then their sum over i..n
  kY0, kY1, kY2,     // Y_j = S_j x* F_j - Ic_j w_j
  kZ0, kZ1, kZ2,     // Z_j = beta_j - 2 Ic_j u_j
  kP1, kP2,          // the last two entries of Ic_i S_i
  kGamma,            // beta_i^T S_i
  kTerms
};
static_assert(kTerms == derivative_terms, "Data::Dw has one column per DerivativeTerm");

/// H X = W for all the columns of W at once (W: n x m, row-major, overwritten by X) with the articulated-body
/// factors that aba left in data (data.IA, data.UD, data.cq, data.sq): aba's passes 2 and 3 without velocity terms
/// and gravity, each a loop over the columns that vectorises. For a right-hand side b: backward, u_i = b_i - S^T pA_i,
/// pa_i = pA_i + U_i u_i / D_i (whose moment is b_i), pA_{i-1} = X_i^T pa_i; forward, a' = X_i a_{i-1},
/// x_i = (u_i - U_i^T a') / D_i, a_i = a' + S x_i. 27 flops per joint and column, no division in the loops.
template <typename Scalar, int N, typename DW>
void aba_solve_in_place(const Model<Scalar, N>& model, Data<Scalar, N>& data, Eigen::MatrixBase<DW>& W) {
  const int n = model.n();
  const int m = static_cast<int>(W.cols());
  Scalar* const P0 = data.Psolve.col(0).data();  // pA of every column (backward), then a (forward)
  Scalar* const P1 = data.Psolve.col(1).data();
  Scalar* const P2 = data.Psolve.col(2).data();
  data.Psolve.topRows(m).setZero();
  for (int i = n - 1; i >= 0; --i) {  // backward: the bias forces the right-hand sides put on each subtree
    const auto IA = data.IA.template middleCols<3>(3 * i);
    const Scalar invD = Scalar(1) / IA(0, 0), U1 = IA(1, 0), U2 = IA(2, 0);
    Scalar* const w = &W(i, 0);
    if (i == 0) {
      for (int k = 0; k < m; ++k) w[k] = (w[k] - P0[k]) * invD;
      break;
    }
    const PlanarTransform<Scalar> X = joint_transform(model, data, i);
    for (int k = 0; k < m; ++k) {
      const Scalar b = w[k], uD = (b - P0[k]) * invD;  // u_i / D_i
      const Scalar pa1 = P1[k] + U1 * uD, pa2 = P2[k] + U2 * uD;
      const Scalar fy = X.s * pa1 + X.c * pa2;  // pA_{i-1} = X_i^T pa_i (PlanarTransform::apply_transpose)
      P0[k] = b + X.d * fy;
      P1[k] = X.c * pa1 - X.s * pa2;
      P2[k] = fy;
      w[k] = uD;
    }
  }
  data.Psolve.topRows(m).setZero();
  for (int i = 0; i < n; ++i) {  // forward: the accelerations, a_{-1} = 0
    const PlanarTransform<Scalar> X = joint_transform(model, data, i);
    const Scalar u1 = data.UD(0, i), u2 = data.UD(1, i);
    Scalar* const w = &W(i, 0);
    for (int k = 0; k < m; ++k) {
      const Scalar y = P2[k] + X.d * P0[k];  // a' = X_i a_{i-1} (PlanarTransform::apply)
      const Scalar a1 = X.c * P1[k] + X.s * y, a2 = X.c * y - X.s * P1[k];
      const Scalar a0 = w[k] - u1 * a1 - u2 * a2;  // a'(0) + x_i
      w[k] = a0 - P0[k];
      P0[k] = a0;
      P1[k] = a1;
      P2[k] = a2;
    }
  }
}
}  // namespace detail

/// \brief The partial derivatives of the inverse dynamics tau = rnea(q, qd, qdd): d tau / dq and d tau / dqd, O(n^2).
///
/// In the base frame, joint j turns the links j..n rigidly about its axis S_j, so a quantity fixed in them changes
/// by S_j x (motion) or S_j x* (force), and what does not turn with them is the velocity and acceleration they
/// inherit from link j-1: d v_k / dq_j = S_j x (v_k - v_{j-1}), d a_k / dq_j = S_j x (a_k - a_{j-1}) - u_j x
/// (v_k - v_{j-1}), u_j = S_j x v_{j-1}. Summing d f_k over the links beyond, with the composite inertia Ic and
/// the velocity-product matrices B_k u = I_k (u x v_k) + u x* I_k v_k + v_k x* I_k u (whose only non-zero column in
/// the plane is the first, beta_k, so B_k u_j = 0), gives, with w_j = S_j x a_{j-1} - u_j x v_{j-1},
///   i <= j: d tau_i / dq_j = S_i^T (S_j x* F_j - Ic_j w_j),   d tau_i / dqd_j = S_i^T (beta_j - 2 Ic_j u_j),
///   i > j:  d tau_i / dq_j = -(Ic_i S_i)^T w_j,             d tau_i / dqd_j = beta_i^T S_i - 2 (Ic_i S_i)^T u_j,
/// with F_j the force across joint j and Ic_j, beta_j summed over the links j..n (the terms S_j x S_i of the axes
/// cancel against S_j x* F_i for i > j). One forward and one backward O(n) pass give the per-joint vectors
/// (data.Dw), then every entry is a dot product of two of them, a loop over i that vectorises; friction adds B to
/// d tau / dqd.
///
/// \param model the arm (n joints)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param qdd   joint accelerations [rad/s^2] (dim n)
/// \return data.dtau_dq [N m/rad] (dim n x n); also data.dtau_dqd [N m s/rad] (dim n x n) and data.tau = rnea.
/// \note d tau / dqdd = crba(q). Cost (OpCounter, rnea included): 7.5 n^2 + 181.5 n - 4 flops and one sin and cos
///       per joint, plus n for a diagonal B.
///       J. Carpentier and N. Mansard, "Analytical derivatives of rigid body dynamics algorithms", RSS 2018
///       (the same structure, in planar vectors); Featherstone, RBDA, ch. 2.15 and 5.3.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dqdd>
const typename Data<Scalar, N>::Matrix& rnea_derivatives(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                         const Eigen::MatrixBase<Dq>& q,
                                                         const Eigen::MatrixBase<Dqd>& qd,
                                                         const Eigen::MatrixBase<Dqdd>& qdd) {
  using namespace detail;
  rnea(model, data, q, qd, qdd);
  require_full(data, "rnea_derivatives");
  const int n = model.n();
  auto& D = data.Dw;
  Scalar px(0), py(0);                                     // joint i
  Scalar C(1), S(0);                                       // cos, sin of the absolute angle of link i
  Vector3<Scalar> v = Vector3<Scalar>::Zero();             // v_{i-1}, the base's
  Vector3<Scalar> a(Scalar(0), Scalar(0), model.g0());     // a_{i-1}: gravity as an upward base acceleration
  for (int i = 0; i < n; ++i) {  // forward, base to tip
    D(i, kPx) = px;
    D(i, kPy) = py;
    // u_i = S_i x v_{i-1}, w_i = S_i x a_{i-1} - u_i x v_{i-1}, with m x m' = [0, m2 m'0 - m0 m'2, m0 m'1 - m1 m'0]
    const Scalar u1 = -px * v(0) - v(2), u2 = v(1) - py * v(0);
    D(i, kU1) = u1;
    D(i, kU2) = u2;
    D(i, kW1) = -px * a(0) - a(2) - u2 * v(0);
    D(i, kW2) = a(1) - py * a(0) + u1 * v(0);
    v(0) += qd(i);  // v_i = v_{i-1} + S_i qd_i
    v(1) += py * qd(i);
    v(2) -= px * qd(i);
    a(0) += qdd(i);  // a_i = a_{i-1} + S_i qdd_i + qd_i v_i x S_i
    a(1) += py * qdd(i) + qd(i) * (v(2) + v(0) * px);
    a(2) += qd(i) * (v(0) * py - v(1)) - px * qdd(i);
    // phi_i = phi_{i-1} + q_i by rotating with the cos q_i, sin q_i of rnea: a few ulp whatever the size of the
    // angles, which the sin and cos of a sum of large q_i are not
    const Scalar Ci = C * data.cq(i) - S * data.sq(i);
    S = S * data.cq(i) + C * data.sq(i);
    C = Ci;
    // the inertia of link i about the base origin, [Jo -hy hx; -hy M 0; hx 0 M], with its centre of mass c
    const Scalar m = model.m()(i), lc = model.Lc()(i);
    const Scalar cx = px + lc * C, cy = py + lc * S;
    Scalar M = m, hx = m * cx, hy = m * cy, Jo = model.I()(i) + m * (cx * cx + cy * cy);
    px += model.L()(i) * C;
    py += model.L()(i) * S;
    if (i == n - 1) {  // the load, a point mass at the tip
      const Scalar ml = model.m_load();
      M += ml;
      hx += ml * px;
      hy += ml * py;
      Jo += ml * (px * px + py * py);
    }
    const Vector3<Scalar> h(Jo * v(0) - hy * v(1) + hx * v(2), M * v(1) - hy * v(0), M * v(2) + hx * v(0));  // I v
    D(i, kM) = M;
    D(i, kHx) = hx;
    D(i, kHy) = hy;
    D(i, kF0) = Jo * a(0) - hy * a(1) + hx * a(2) + v(1) * h(2) - v(2) * h(1);  // I a + v x* I v
    D(i, kF1) = M * a(1) - hy * a(0) - v(0) * h(2);
    D(i, kF2) = M * a(2) + hx * a(0) + v(0) * h(1);
    D(i, kB0) = Scalar(2) * (hx * v(1) + hy * v(2));  // beta = 2 [hx v1 + hy v2, -(I v)_2, (I v)_1]
    D(i, kB1) = Scalar(-2) * h(2);
    D(i, kB2) = Scalar(2) * h(1);
  }
  for (int j = n - 1; j >= 0; --j) {  // backward: sums over the links j..n, then Y_j, Z_j, Ic_j S_j, beta_j^T S_j
    if (j + 1 < n)
      for (int t : {kM, kHx, kHy, kF0, kF1, kF2, kB0, kB1, kB2}) D(j, t) += D(j + 1, t);
    const Scalar px_ = D(j, kPx), py_ = D(j, kPy), M = D(j, kM), hx = D(j, kHx), hy = D(j, kHy);
    const Scalar w1 = D(j, kW1), w2 = D(j, kW2), u1 = D(j, kU1), u2 = D(j, kU2);
    D(j, kY0) = py_ * D(j, kF2) + px_ * D(j, kF1) + hy * w1 - hx * w2;  // S_j x* F_j - Ic_j w_j
    D(j, kY1) = -D(j, kF2) - M * w1;
    D(j, kY2) = D(j, kF1) - M * w2;
    D(j, kZ0) = D(j, kB0) + Scalar(2) * (hy * u1 - hx * u2);  // beta_j - 2 Ic_j u_j
    D(j, kZ1) = D(j, kB1) - Scalar(2) * M * u1;
    D(j, kZ2) = D(j, kB2) - Scalar(2) * M * u2;
    D(j, kP1) = M * py_ - hy;  // Ic_j S_j = [., M py - hy, hx - M px]
    D(j, kP2) = hx - M * px_;
    D(j, kGamma) = D(j, kB0) + py_ * D(j, kB1) - px_ * D(j, kB2);
  }
  const Scalar* const Px = D.col(kPx).data();
  const Scalar* const Py = D.col(kPy).data();
  const Scalar* const P1 = D.col(kP1).data();
  const Scalar* const P2 = D.col(kP2).data();
  const Scalar* const G = D.col(kGamma).data();
  for (int j = 0; j < n; ++j) {  // the entries, column by column
    Scalar* const dq = &data.dtau_dq(0, j);
    Scalar* const dqd = &data.dtau_dqd(0, j);
    const Scalar Y0 = D(j, kY0), Y1 = D(j, kY1), Y2 = D(j, kY2), Z0 = D(j, kZ0), Z1 = D(j, kZ1), Z2 = D(j, kZ2);
    for (int i = 0; i <= j; ++i) {  // S_i^T Y_j, S_i^T Z_j
      dq[i] = Y0 + Py[i] * Y1 - Px[i] * Y2;
      dqd[i] = Z0 + Py[i] * Z1 - Px[i] * Z2;
    }
    const Scalar w1 = D(j, kW1), w2 = D(j, kW2), u1 = Scalar(2) * D(j, kU1), u2 = Scalar(2) * D(j, kU2);
    for (int i = j + 1; i < n; ++i) {  // -(Ic_i S_i)^T w_j, beta_i^T S_i - 2 (Ic_i S_i)^T u_j
      dq[i] = -(P1[i] * w1 + P2[i] * w2);
      dqd[i] = G[i] - (P1[i] * u1 + P2[i] * u2);
    }
  }
  switch (model.friction()) {
    case Friction::none:
      break;
    case Friction::diagonal:
      for (int i = 0; i < n; ++i) data.dtau_dqd(i, i) += model.B()(i, i);
      break;
    case Friction::full:
      data.dtau_dqd += model.B();
  }
  return data.dtau_dq;
}

/// \brief The partial derivatives of the forward dynamics qdd = aba(q, qd, tau): d qdd / dq, d qdd / dqd and
/// d qdd / dtau = H^-1, O(n^2).
///
/// Differentiating H(q) qdd + n(q, qd) = tau at the solution qdd gives H d qdd = d tau - (d rnea) (Carpentier and
/// Mansard), so d qdd / dq = -H^-1 d tau / dq and d qdd / dqd = -H^-1 d tau / dqd with the rnea derivatives taken
/// at qdd, and d qdd / dtau = H^-1. H^-1 is never multiplied: the 3n right-hand sides [-dtau/dq, -dtau/dqd, I] are
/// solved at once with the articulated-body factors of the aba call (detail::aba_solve_in_place), O(n) each.
/// Cost (OpCounter): aba, rnea_derivatives and 27 flops per joint and right-hand side, 88.5 n^2 + 247.5 n - 41 flops
/// in all without friction, two sin and cos and two divisions per joint; and the transposed copies in and out.
///
/// \param model the arm (n joints); every joint must carry some inertia (H positive definite)
/// \param data  workspace built for model
/// \param q     joint angles [rad] (dim n)
/// \param qd    joint velocities [rad/s] (dim n)
/// \param tau   joint torques [N m] (dim n)
/// \return data.dqdd_dq [1/s^2] (dim n x n); also data.dqdd_dqd [1/s] (dim n x n), data.Minv = d qdd / dtau
///         [1/(kg m^2)] (dim n x n), data.qdd (and everything aba leaves) and the rnea derivatives.
/// \throws std::invalid_argument when a joint carries no inertia (aba).
/// \note Linearisation: d qdd = dqdd_dq dq + dqdd_dqd dqd + Minv dtau. Carpentier and Mansard, RSS 2018.
template <typename Scalar, int N, typename Dq, typename Dqd, typename Dtau>
const typename Data<Scalar, N>::Matrix& aba_derivatives(const Model<Scalar, N>& model, Data<Scalar, N>& data,
                                                        const Eigen::MatrixBase<Dq>& q,
                                                        const Eigen::MatrixBase<Dqd>& qd,
                                                        const Eigen::MatrixBase<Dtau>& tau) {
  detail::require_full(data, "aba_derivatives");
  aba(model, data, q, qd, tau);
  rnea_derivatives(model, data, q, qd, data.qdd);
  const int n = model.n();
  auto& W = data.Wsolve;
  W.leftCols(n) = -data.dtau_dq;
  W.middleCols(n, n) = -data.dtau_dqd;
  W.rightCols(n).setIdentity();
  detail::aba_solve_in_place(model, data, W);
  data.dqdd_dq = W.leftCols(n);
  data.dqdd_dqd = W.middleCols(n, n);
  data.Minv = W.rightCols(n);
  return data.dqdd_dq;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
