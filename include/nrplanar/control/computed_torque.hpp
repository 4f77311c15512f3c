/// @file control/computed_torque.hpp
/// Joint-space computed torque: tau = H (qdd_r + Kv (qd_r - qd) + Kp (q_r - q)) + h + B qd + g.
#pragma once

#include "common.hpp"

namespace nrplanar {

/// With the exact model the joint error obeys e_dd + Kv e_d + Kp e = 0 for every joint.
/// The joint reference is set with set_reference (a fixed point, or updated every tick by the caller).
template <typename Scalar, int N = Eigen::Dynamic>
class ComputedTorqueControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  ComputedTorqueControl(const Model<Scalar, N>& model, const Vector& q_ref, const Scalar& kp, const Scalar& kv)
      : model_(model), data_(model_), q_ref_(q_ref), qd_ref_(Vector::Zero(model.n())),
        qdd_ref_(Vector::Zero(model.n())), kp_(kp), kv_(kv), a_(Vector::Zero(model.n())) {
    detail::check_size("q_ref", q_ref.size(), model.n());
  }

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& /*ref*/,
               Vector& tau) {
    detail::controller_terms(model_, data_, q, qd);
    a_ = qdd_ref_ + kv_ * (qd_ref_ - qd) + kp_ * (q_ref_ - q);
    tau.noalias() = data_.H * a_;
    tau += data_.nle;
  }

  /// Joint reference [rad], [rad/s], [rad/s^2] (dim n each).
  void set_reference(const Vector& q_ref, const Vector& qd_ref, const Vector& qdd_ref) {
    q_ref_ = q_ref;
    qd_ref_ = qd_ref;
    qdd_ref_ = qdd_ref;
  }
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector q_ref_, qd_ref_, qdd_ref_;
  Scalar kp_, kv_;
  Vector a_;
};

}  // namespace nrplanar
