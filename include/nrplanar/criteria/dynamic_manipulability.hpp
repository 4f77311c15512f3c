/// @file criteria/dynamic_manipulability.hpp
/// Yoshikawa's dynamic manipulability sqrt(det(J H^-2 J^T)) and its analytic gradient.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of DynamicManipulability (none).
struct DynamicManipulabilityParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"dynamic_manipulability", "DynamicManipulability",
                                      "Yoshikawa's dynamic manipulability w_d = sqrt(det(J H^-2 J^T)): the task "
                                      "accelerations that unit joint torques reach; climb it."};
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() { return std::tuple<>(); }
};

/// \brief Yoshikawa's dynamic manipulability w_d = sqrt(det(J H^{-2} J^T)) = sqrt(det(W W^T)), W = J H^{-1}:
/// the task accelerations that unit joint torques reach (gravity and velocity terms aside).
///
/// dW_k = (dJ_k - W dH_k) H^{-1}, so dw_d/dq_k = w_d <G, dW_k> = w_d (<F, dJ_k> - <W^T F, dH_k>) with
/// G = (W W^T)^{-1} W, F = G H^{-1}; (W W^T)^{-1} = adj(W W^T)/w_d^2 keeps it finite near singularities. dH_k comes from H = sum_i m_i JL_i^T JL_i + const (eqs. 8, 10, 11):
/// <S, dH_k> = sum_i m_i <JL_i (S + S^T), dJL_i/dq_k> with S = W^T F, and dJL_i(:, j)/dq_k =
/// -(C_i - p_max(j, k)) for j, k <= i (eqs. 13-14); the tip load is one more such body. O(n^3) for the gradient.
template <typename Scalar, int N = Eigen::Dynamic>
class DynamicManipulability {
 public:
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A joint-space matrix (dim n x n).
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  /// A 2 x n matrix such as J or W = J H^-1 (dim 2 x n).
  using Matrix2N = Eigen::Matrix<Scalar, 2, N>;
  /// Its parameters: none (DynamicManipulabilityParams is empty, the kind's catalog entry only).
  using Params = DynamicManipulabilityParams;
  /// Copies `model` and sizes the workspace for it, the only allocation (the parameters hold nothing).
  explicit DynamicManipulability(const Model<Scalar, N>& model, const Params& = {})
      : model_(model), data_(model_), zero_(Vector::Zero(model.n())),
        llt_(Matrix::Identity(model.n(), model.n())),
        Hinv_(Matrix::Zero(model.n(), model.n())), S_(Matrix::Zero(model.n(), model.n())),
        W_(Matrix2N::Zero(2, model.n())), F_(Matrix2N::Zero(2, model.n())), T_(Matrix2N::Zero(2, model.n())),
        JL_(Matrix2N::Zero(2, model.n())), dH_(Vector::Zero(model.n())) {}

  /// w_d(q), proportional to the area of the ellipse of tip accelerations that unit joint torques reach.
  Scalar value(const Vector& q) {
    fast_kinematics(model_, data_, q, zero_);
    crba(model_, data_, q);
    llt_.compute(data_.H);
    Hinv_.setIdentity();
    llt_.solveInPlace(Hinv_);
    W_.noalias() = data_.J * Hinv_;
    A_ = W_ * W_.transpose();
    const detail::Matrix2<Scalar> JJt = data_.J * data_.J.transpose();
    if (detail::singular_to_rounding(JJt)) return Scalar(0);  // J H^-1 is singular: only rounding is left in A_
    return detail::sqrt_det_psd2(A_);
  }

  /// Writes dw_d/dq (dim n) and returns w_d; 0 at a singularity of J (w_d = 0, its minimum), as Manipulability;
  /// a J singular to rounding (sigma_min/sigma_max <= 1e-10) counts as singular.
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar w = value(q);
    if (!(value_of(w) > 0)) {
      grad.setZero();
      return w;
    }
    F_.noalias() = (detail::adjugate2(A_) / (w * w)) * W_;  // G = (W W^T)^{-1} W, through the adjugate
    T_.noalias() = F_ * Hinv_;                  // F = G H^{-1}
    F_ = T_;
    detail::contract_dJ(data_, F_, grad);
    S_.noalias() = W_.transpose() * F_;
    dH_.setZero();
    const int n = model_.n();
    for (int i = 0; i < n; ++i) add_body(i, Eigen::Matrix<Scalar, 2, 1>(data_.com.col(i)), model_.m()(i));
    add_body(n - 1, data_.x, model_.m_load());  // always, as dynmodel: no branch on the value of m_load
    grad -= dH_;
    grad *= w;
    return w;
  }

 private:
  // dH_(k) += <S, dH_k> = m <JL (S + S^T), dJL/dq_k> for one body on joints 0..l with centre C.
  void add_body(int l, const Eigen::Matrix<Scalar, 2, 1>& C, const Scalar& m) {
    JL_.setZero();
    for (int j = 0; j <= l; ++j) {  // eq. (10)
      JL_(0, j) = data_.joints(1, j) - C(1);
      JL_(1, j) = C(0) - data_.joints(0, j);
    }
    T_.noalias() = JL_ * S_;  // only columns 0..l of JL (S + S^T) meet a non-zero dJL
    T_.noalias() += JL_ * S_.transpose();
    for (int k = 0; k <= l; ++k) {
      Scalar acc(0);
      for (int j = 0; j <= l; ++j) {
        const int r = j > k ? j : k;
        acc -= T_(0, j) * (C(0) - data_.joints(0, r)) + T_(1, j) * (C(1) - data_.joints(1, r));
      }
      dH_(k) += m * acc;
    }
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector zero_;
  Eigen::LLT<Matrix> llt_;  // factorised from I at construction: one sized only has no valid info() to copy
  Matrix Hinv_, S_;
  Matrix2N W_, F_, T_, JL_;
  Vector dH_;
  detail::Matrix2<Scalar> A_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
