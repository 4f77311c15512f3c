/// @file control/pseudoinverse.hpp
/// The paper's task-space control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g,
/// optionally with a null-space term.
#pragma once

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {

/// \brief Resolved-acceleration control with the Moore-Penrose pseudoinverse J^+ = J^T (J J^T)^{-1} (eq. 16).
///
/// The commanded joint acceleration is qdd = J^+ a + (I - J^+ J) xi with a the bracket of (16) and xi the optional
/// NullSpaceTerm; tau = H qdd + h + B qd + g. With the exact model J qdd = a, so the task error obeys
/// e_dd + Kv e_d + Kp e = 0 whatever xi is. Without a null-space term nothing controls the self-motion.
/// Throws SingularityError when sigma_min(J)/sigma_max(J) <= singular_tolerance.
template <typename Scalar, int N = Eigen::Dynamic>
class PseudoinverseControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  PseudoinverseControl(const Model<Scalar, N>& model, const TaskGains<Scalar>& gains = {},
                       const NullSpaceTerm<Scalar, N>& null_space = {}, double singular_tolerance = 1e-6)
      : model_(model), data_(model_), gains_(gains), null_(null_space), tol_(singular_tolerance),
        Jp_(MatrixN2::Zero(model.n(), 2)), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())),
        grad_(Vector::Zero(model.n())) {}

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    detail::controller_terms(model_, data_, q, qd);
    const detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    Jp_.noalias() = data_.J.transpose() * detail::checked_inverse2(A, tol_, "pseudoinverse control (16)");
    const Eigen::Matrix<Scalar, 2, 1> a = detail::task_acceleration(data_, qd, ref, gains_);
    qdd_.noalias() = Jp_ * a;
    if (null_.active()) {
      null_.evaluate(q, qd, xi_, grad_);
      qdd_ += xi_;
      const Eigen::Matrix<Scalar, 2, 1> Jxi = data_.J * xi_;
      qdd_.noalias() -= Jp_ * Jxi;
    }
    tau.noalias() = data_.H * qdd_;
    tau += data_.nle;
  }

  const Vector& qdd() const { return qdd_; }  ///< the commanded joint acceleration of the last call
  const Data<Scalar, N>& data() const { return data_; }
  TaskGains<Scalar>& gains() { return gains_; }
  NullSpaceTerm<Scalar, N>& null_space() { return null_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  TaskGains<Scalar> gains_;
  NullSpaceTerm<Scalar, N> null_;
  double tol_;
  MatrixN2 Jp_;
  Vector qdd_, xi_, grad_;
};

}  // namespace nrplanar
