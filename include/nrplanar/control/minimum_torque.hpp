/// @file control/minimum_torque.hpp
/// The minimum joint torque resolution: the least ||tau|| that realises the task acceleration of eq. (16).
#pragma once

#include "common.hpp"

namespace nrplanar {

/// \brief tau = W^+ (a + W n) + (I - W^+ W) tau0 with W = J H^{-1}, n = h + B qd + g, W^+ = W^T (W W^T)^{-1}.
///
/// The arm's acceleration is qdd = H^{-1} (tau - n), so the task J qdd = a (a the bracket of eq. 16) is the linear
/// constraint W tau = a + W n on tau, and W^+ gives its least-norm solution (Hollerbach and Suh, 1987). Pure
/// torque minimisation is known to let the self-motion velocity grow over long motions; the optional
/// tau0 = -damping qd, projected into the null space of W, damps it without touching the task.
template <typename Scalar, int N = Eigen::Dynamic>
class MinimumTorqueControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  /// \param damping self-motion damping torque gain [N m s/rad] >= 0
  MinimumTorqueControl(const Model<Scalar, N>& model, const TaskGains<Scalar>& gains = {},
                       const Scalar& damping = Scalar(0), double singular_tolerance = 1e-6)
      : model_(model), data_(model_), gains_(gains), damping_(damping), tol_(singular_tolerance),
        llt_(Matrix::Identity(model.n(), model.n())),
        Wt_(MatrixN2::Zero(model.n(), 2)), Wp_(MatrixN2::Zero(model.n(), 2)), nl_(Vector::Zero(model.n())),
        tau0_(Vector::Zero(model.n())) {}

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    detail::controller_terms(model_, data_, q, qd);
    llt_.compute(data_.H);
    Wt_ = data_.J.transpose();
    llt_.solveInPlace(Wt_);  // W^T = H^{-1} J^T (H symmetric)
    const detail::Matrix2<Scalar> A = Wt_.transpose() * Wt_;
    Wp_.noalias() = Wt_ * detail::checked_inverse2(A, tol_, "minimum-torque control");
    nl_ = data_.nle;
    const Eigen::Matrix<Scalar, 2, 1> c =
        detail::task_acceleration(data_, qd, ref, gains_) + Wt_.transpose() * nl_;
    tau.noalias() = Wp_ * c;
    if (damping_ != Scalar(0)) {
      tau0_ = -damping_ * qd;
      const Eigen::Matrix<Scalar, 2, 1> Wtau0 = Wt_.transpose() * tau0_;
      tau += tau0_;
      tau.noalias() -= Wp_ * Wtau0;
    }
  }

  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  TaskGains<Scalar> gains_;
  Scalar damping_;
  double tol_;
  Eigen::LLT<Matrix> llt_;  // factorised from I at construction: one sized only has no valid info() to copy
  MatrixN2 Wt_, Wp_;
  Vector nl_, tau0_;
};

}  // namespace nrplanar
