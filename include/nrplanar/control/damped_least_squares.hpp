/// @file control/damped_least_squares.hpp
/// Control (16) with the damped least-squares inverse J^# = J^T (J J^T + lambda^2 I)^{-1}, usable through singularities.
#pragma once

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {

/// \brief Eq. (16) with J^+ replaced by the damped least-squares inverse (Nakamura and Hanafusa; Wampler).
///
/// Variable damping (Maciejewski and Klein): lambda^2 = lambda_max^2 (1 - (sigma_min/epsilon)^2) when
/// sigma_min < epsilon, else 0, so away from singularities this is exactly the pseudoinverse control (16) and the
/// damping grows smoothly as J loses rank; J J^T + lambda^2 I stays regular at a singularity. The price is a task
/// error near the singularity, in the direction of the lost singular vector.
template <typename Scalar, int N = Eigen::Dynamic>
class DampedLeastSquaresControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  /// \param epsilon singular value below which damping starts [m/rad] > 0
  /// \param lambda_max damping at the singularity [m/rad] > 0
  DampedLeastSquaresControl(const Model<Scalar, N>& model, const TaskGains<Scalar>& gains = {},
                            const Scalar& epsilon = Scalar(0.05), const Scalar& lambda_max = Scalar(0.1),
                            const NullSpaceTerm<Scalar, N>& null_space = {})
      : model_(model), data_(model_), gains_(gains), eps_(epsilon), lmax_(lambda_max), null_(null_space),
        Jp_(MatrixN2::Zero(model.n(), 2)), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())),
        grad_(Vector::Zero(model.n())) {
    if (!(value_of(epsilon) > 0)) detail::fail("epsilon", "must be > 0, got " + std::to_string(value_of(epsilon)));
    if (!(value_of(lambda_max) > 0))
      detail::fail("lambda_max", "must be > 0, got " + std::to_string(value_of(lambda_max)));
  }

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    using std::sqrt;
    detail::controller_terms(model_, data_, q, qd);
    detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    Scalar lmin, lmax;
    detail::eig2(A, lmin, lmax);
    const Scalar smin = sqrt(value_of(lmin) > 0 ? lmin : Scalar(0));
    lambda2_ = value_of(smin) < value_of(eps_) ? lmax_ * lmax_ * (Scalar(1) - (smin / eps_) * (smin / eps_)) : Scalar(0);
    A(0, 0) += lambda2_;
    A(1, 1) += lambda2_;
    Jp_.noalias() = data_.J.transpose() * detail::inverse2(A);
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

  const Scalar& lambda2() const { return lambda2_; }  ///< damping lambda^2 of the last call
  const Vector& qdd() const { return qdd_; }
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  TaskGains<Scalar> gains_;
  Scalar eps_, lmax_, lambda2_{0};
  NullSpaceTerm<Scalar, N> null_;
  MatrixN2 Jp_;
  Vector qdd_, xi_, grad_;
};

}  // namespace nrplanar
