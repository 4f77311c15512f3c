/// @file control/pd_gravity.hpp
/// Joint PD control with gravity compensation: tau = Kp (q_r - q) - Kd qd + g(q).
#pragma once

#include "common.hpp"

namespace nrplanar {

/// Regulates the joints to a fixed q_r; with Kp, Kd > 0 the equilibrium q_r is asymptotically stable for any
/// arm (Takegaki and Arimoto), because g(q) is compensated exactly. Needs no task; `ref` is ignored.
template <typename Scalar, int N = Eigen::Dynamic>
class PdGravityControl {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// \param q_ref set point [rad] (dim n); \param kp [N m/rad] > 0; \param kd [N m s/rad] > 0 (same for all joints)
  PdGravityControl(const Model<Scalar, N>& model, const Vector& q_ref, const Scalar& kp, const Scalar& kd)
      : model_(model), data_(model_), q_ref_(q_ref), kp_(Vector::Constant(model.n(), kp)),
        kd_(Vector::Constant(model.n(), kd)) {
    detail::check_size("q_ref", q_ref.size(), model.n());
  }

  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& /*ref*/,
               Vector& tau) {
    gravity(model_, data_, q);
    tau = kp_.cwiseProduct(q_ref_ - q) - kd_.cwiseProduct(qd) + data_.g;
  }

  void set_reference(const Vector& q_ref) { q_ref_ = q_ref; }
  Vector& kp() { return kp_; }  ///< per-joint gains (dim n)
  Vector& kd() { return kd_; }
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Vector q_ref_, kp_, kd_;
};

}  // namespace nrplanar
