/// @file control/clik.hpp
/// Closed-loop inverse kinematics: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z, the kinematic controller.
#pragma once

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {

/// \brief The velocity-level controller of a kinematic simulation (the joint velocities are the input).
///
/// With qd as commanded, e = x_r - x obeys e_d = -K e, so a trajectory started on the path stays on it and an
/// initial error decays as exp(-K t). z = gain grad w(q) is the null-space velocity (NullSpaceTerm with damping
/// ignored: there is no qd to damp at the velocity level). lambda > 0 switches to the damped least-squares inverse
/// J^T (J J^T + lambda^2 I)^{-1} (constant damping).
template <typename Scalar, int N = Eigen::Dynamic>
class ClikControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  ClikControl(const Model<Scalar, N>& model, const Scalar& K, const NullSpaceTerm<Scalar, N>& null_space = {},
              const Scalar& lambda = Scalar(0), double singular_tolerance = 1e-6)
      : model_(model), data_(model_), K_(detail::Matrix2<Scalar>::Identity() * K), null_(null_space),
        lambda_(lambda), tol_(singular_tolerance), Jp_(MatrixN2::Zero(model.n(), 2)),
        zero_(Vector::Zero(model.n())), z_(Vector::Zero(model.n())) {}

  /// Writes the joint velocity qd [rad/s] for the joint angles q at time t.
  void compute(const Scalar& /*t*/, const Vector& q, const TaskReference<Scalar>& ref, Vector& qd) {
    fast_kinematics(model_, data_, q, zero_);
    detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    if (lambda_ != Scalar(0)) {
      A(0, 0) += lambda_ * lambda_;
      A(1, 1) += lambda_ * lambda_;
      Jp_.noalias() = data_.J.transpose() * detail::inverse2(A);
    } else {
      Jp_.noalias() = data_.J.transpose() * detail::checked_inverse2(A, tol_, "closed-loop inverse kinematics");
    }
    const Eigen::Matrix<Scalar, 2, 1> v = ref.xd + K_ * (ref.x - data_.x);
    qd.noalias() = Jp_ * v;
    if (null_.gradient && null_.gain != Scalar(0)) {
      null_.gradient(q, z_);
      z_ *= null_.gain;
      qd += z_;
      const Eigen::Matrix<Scalar, 2, 1> Jz = data_.J * z_;
      qd.noalias() -= Jp_ * Jz;
    }
  }

  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  detail::Matrix2<Scalar> K_;
  NullSpaceTerm<Scalar, N> null_;
  Scalar lambda_;
  double tol_;
  MatrixN2 Jp_;
  Vector zero_, z_;
};

}  // namespace nrplanar
