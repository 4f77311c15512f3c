/// @file criteria.hpp
/// Performance criteria for redundancy resolution, each with its analytic gradient: manipulability, condition
/// number, dynamic manipulability, distance from the joint limits.
#pragma once

#include <cmath>
#include <string>

#include "control/common.hpp"

namespace nrplanar {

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

/// A unit eigenvector of the symmetric 2 x 2 matrix A for its eigenvalue lambda.
template <typename Scalar>
Eigen::Matrix<Scalar, 2, 1> eigvec2(const Matrix2<Scalar>& A, const Scalar& lambda) {
  using std::abs;
  Eigen::Matrix<Scalar, 2, 1> a(A(0, 1), lambda - A(0, 0)), b(lambda - A(1, 1), A(1, 0));
  Eigen::Matrix<Scalar, 2, 1> v = value_of(a.squaredNorm()) >= value_of(b.squaredNorm()) ? a : b;
  if (value_of(v.squaredNorm()) == 0) v << Scalar(1), Scalar(0);  // A is a multiple of I: any vector
  return v / v.norm();
}
}  // namespace detail

/// \brief Yoshikawa's manipulability w = sqrt(det(J J^T)) and its gradient.
///
/// dw/dq_k = (w/2) tr((J J^T)^{-1} dA_k) with dA_k = dJ_k J^T + J dJ_k^T, that is w <(J J^T)^{-1} J, dJ_k>, with
/// dJ_k from eq. (6): O(n^2) for the whole gradient. The gradient is undefined at a singularity (w = 0).
template <typename Scalar, int N = Eigen::Dynamic>
class Manipulability {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  explicit Manipulability(const Model<Scalar, N>& model)
      : model_(model), data_(model_), zero_(Vector::Zero(model.n())), G_(Eigen::Matrix<Scalar, 2, N>::Zero(2, model.n())) {}

  Scalar value(const Vector& q) {
    using std::sqrt;
    fast_kinematics(model_, data_, q, zero_);
    const detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    return sqrt(A.determinant());
  }
  /// Writes dw/dq (dim n) and returns w.
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar w = value(q);
    const detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    G_.noalias() = detail::inverse2(A) * data_.J;
    detail::contract_dJ(data_, G_, grad);
    grad *= w;
    return w;
  }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector zero_;
  Eigen::Matrix<Scalar, 2, N> G_;
};

/// \brief Condition number kappa = sigma_max(J)/sigma_min(J) = sqrt(lambda_max/lambda_min) of A = J J^T, >= 1.
///
/// For distinct eigenvalues d lambda = v^T dA v = 2 (J^T v).(dJ^T v) with v the unit eigenvector, so
/// dkappa = kappa/2 (dlambda_max/lambda_max - dlambda_min/lambda_min) = kappa <v_max v_max^T J/lambda_max -
/// v_min v_min^T J/lambda_min, dJ>. Undefined where kappa = 1 (repeated eigenvalue) and at singularities.
template <typename Scalar, int N = Eigen::Dynamic>
class ConditionNumber {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  explicit ConditionNumber(const Model<Scalar, N>& model)
      : model_(model), data_(model_), zero_(Vector::Zero(model.n())), G_(Eigen::Matrix<Scalar, 2, N>::Zero(2, model.n())) {}

  Scalar value(const Vector& q) {
    using std::sqrt;
    fast_kinematics(model_, data_, q, zero_);
    A_ = data_.J * data_.J.transpose();
    detail::eig2(A_, lmin_, lmax_);
    return sqrt(lmax_ / lmin_);
  }
  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar kappa = value(q);
    const Eigen::Matrix<Scalar, 2, 1> vmax = detail::eigvec2(A_, lmax_), vmin = detail::eigvec2(A_, lmin_);
    const detail::Matrix2<Scalar> P = vmax * vmax.transpose() / lmax_ - vmin * vmin.transpose() / lmin_;
    G_.noalias() = P * data_.J;
    detail::contract_dJ(data_, G_, grad);
    grad *= kappa;
    return kappa;
  }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector zero_;
  Eigen::Matrix<Scalar, 2, N> G_;
  detail::Matrix2<Scalar> A_;
  Scalar lmin_{0}, lmax_{0};
};

/// \brief Yoshikawa's dynamic manipulability w_d = sqrt(det(J H^{-2} J^T)) = sqrt(det(W W^T)), W = J H^{-1}:
/// the task accelerations that unit joint torques reach (gravity and velocity terms aside).
///
/// dW_k = (dJ_k - W dH_k) H^{-1}, so dw_d/dq_k = w_d <G, dW_k> = w_d (<F, dJ_k> - <W^T F, dH_k>) with
/// G = (W W^T)^{-1} W, F = G H^{-1}. dH_k comes from H = sum_i m_i JL_i^T JL_i + const (eqs. 8, 10, 11):
/// <S, dH_k> = sum_i m_i <JL_i (S + S^T), dJL_i/dq_k> with S = W^T F, and dJL_i(:, j)/dq_k =
/// -(C_i - p_max(j, k)) for j, k <= i (eqs. 13-14); the tip load is one more such body. O(n^3) for the gradient.
template <typename Scalar, int N = Eigen::Dynamic>
class DynamicManipulability {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using Matrix2N = Eigen::Matrix<Scalar, 2, N>;
  explicit DynamicManipulability(const Model<Scalar, N>& model)
      : model_(model), data_(model_), zero_(Vector::Zero(model.n())),
        llt_(Matrix::Identity(model.n(), model.n())),
        Hinv_(Matrix::Zero(model.n(), model.n())), S_(Matrix::Zero(model.n(), model.n())),
        W_(Matrix2N::Zero(2, model.n())), F_(Matrix2N::Zero(2, model.n())), T_(Matrix2N::Zero(2, model.n())),
        JL_(Matrix2N::Zero(2, model.n())), dH_(Vector::Zero(model.n())) {}

  Scalar value(const Vector& q) {
    using std::sqrt;
    fast_kinematics(model_, data_, q, zero_);
    crba(model_, data_, q);
    llt_.compute(data_.H);
    Hinv_.setIdentity();
    llt_.solveInPlace(Hinv_);
    W_.noalias() = data_.J * Hinv_;
    A_ = W_ * W_.transpose();
    return sqrt(A_.determinant());
  }

  Scalar gradient(const Vector& q, Vector& grad) {
    const Scalar w = value(q);
    F_.noalias() = detail::inverse2(A_) * W_;  // G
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

/// \brief Distance from the joint limits (Liegeois 1977): w = 1/(2n) sum_i ((q_i - qbar_i)/(qmax_i - qmin_i))^2,
/// qbar the middle of the range; 0 in the middle of every range, larger towards the limits, so a null-space term
/// descends it (negative gain). dw/dq_i = (q_i - qbar_i) / (n (qmax_i - qmin_i)^2).
template <typename Scalar, int N = Eigen::Dynamic>
class JointLimitDistance {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  JointLimitDistance(const Vector& q_min, const Vector& q_max) : mid_((q_min + q_max) / Scalar(2)), range_(q_max - q_min) {
    detail::check_size("q_max", q_max.size(), q_min.size());
    for (Eigen::Index i = 0; i < q_min.size(); ++i)
      if (!(value_of(range_(i)) > 0))
        detail::fail("q_max[" + std::to_string(i) + "]", "must exceed q_min[" + std::to_string(i) + "]");
  }
  Scalar value(const Vector& q) const {
    detail::check_size("q", q.size(), mid_.size());
    return (q - mid_).cwiseQuotient(range_).squaredNorm() / Scalar(2 * mid_.size());
  }
  Scalar gradient(const Vector& q, Vector& grad) const {
    grad = (q - mid_).cwiseQuotient(range_.cwiseProduct(range_)) / Scalar(mid_.size());
    return value(q);
  }

 private:
  Vector mid_, range_;
};

/// The gradient of a criterion as the callable of a NullSpaceTerm; the criterion (with its workspace) is copied in.
template <typename Criterion>
auto gradient_of(Criterion criterion) {
  return [c = std::move(criterion)](const typename Criterion::Vector& q, typename Criterion::Vector& grad) mutable {
    c.gradient(q, grad);
  };
}

}  // namespace nrplanar
