/// @file control/task_inertia.hpp
/// The task-space inertia Lambda = (J H^-1 J^T)^-1 and the dynamically consistent null-space torque N^T H xi of
/// Khatib (1987), for the force controllers: a workspace sized once, allocation-free after.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// Lambda and N^T tau0 = tau0 - J^T Lambda J H^-1 tau0 at one configuration (H and J from data).
template <typename Scalar, int N>
class TaskInertia {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  explicit TaskInertia(int n)
      : llt_(Matrix::Identity(n, n)), HinvJt_(MatrixN2::Zero(n, 2)), xi_(Vector::Zero(n)), grad_(Vector::Zero(n)),
        tau0_(Vector::Zero(n)) {}

  /// Factorises data.H and forms Lambda [kg] (data.H from crba, data.J from the kinematics); SingularityError
  /// named `who` where J loses rank (sigma_min / sigma_max <= tol).
  template <typename D>
  const Matrix2<Scalar>& factor(const D& data, double tol, const char* who) {
    llt_.compute(data.H);
    HinvJt_ = data.J.transpose();
    llt_.solveInPlace(HinvJt_);
    Lambda_ = checked_inverse<Scalar, 2>(Matrix2<Scalar>(data.J * HinvJt_), tol, who);
    return Lambda_;
  }

  /// tau += N^T H xi with xi the null-space term of `ns` at (q, qd), after factor(): it moves the self-motion
  /// alone, and at rest it leaves the tip force the controller commands unchanged (Jbar^T N^T = 0).
  template <typename D>
  void add_null_space(const NullSpace<Scalar, N>& ns, const D& data, const Vector& q, const Vector& qd,
                      Vector& tau) {
    if (!ns.active()) return;
    ns.evaluate(q, qd, xi_, grad_);
    tau0_.noalias() = data.H * xi_;
    const Eigen::Matrix<Scalar, 2, 1> f0 = Lambda_ * (HinvJt_.transpose() * tau0_);
    tau += tau0_;
    tau.noalias() -= data.J.transpose() * f0;
  }

  const Matrix2<Scalar>& Lambda() const { return Lambda_; }  ///< of the last factor() [kg]

 private:
  Eigen::LLT<Matrix> llt_;  // factorised from I at construction: one sized only has no valid info() to copy
  MatrixN2 HinvJt_;
  Matrix2<Scalar> Lambda_ = Matrix2<Scalar>::Zero();
  Vector xi_, grad_, tau0_;
};

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
