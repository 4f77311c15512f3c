/// @file control/computed_torque.hpp
/// Joint-space computed torque: tau = H (qdd_r + Kv (qd_r - qd) + Kp (q_r - q)) + h + B qd + g.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of ComputedTorqueControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct ComputedTorqueParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "computed_torque", "ComputedTorqueControl",
      "Joint-space computed torque to a set point: tau = H (Kv (0 - qd) + Kp (q_ref - q)) + h + B qd + g, so that "
      "every joint error obeys e_dd + Kv e_d + Kp e = 0."};
  Eigen::Matrix<Scalar, N, 1> q_ref = catalog::unset<Eigen::Matrix<Scalar, N, 1>>();  ///< [rad]
  Scalar Kp = Scalar(100);            ///< [1/s^2]
  Scalar Kv = Scalar(20);             ///< [1/s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(q_ref, "rad", "joint set point", catalog::any(), catalog::required),
        NRPLANAR_FIELD(Kp, "1/s^2", "joint stiffness of the error dynamics", catalog::nonnegative()),
        NRPLANAR_FIELD(Kv, "1/s", "joint damping of the error dynamics (2 sqrt(Kp) is critical)",
                       catalog::nonnegative()));
  }
};

/// With the exact model the joint error obeys e_dd + Kv e_d + Kp e = 0 for every joint.
/// The joint reference is set with set_reference (a fixed point, or updated every tick by the caller).
template <typename Scalar, int N = Eigen::Dynamic>
class ComputedTorqueControl {
 public:
  /// Its parameters: the joint set point and the joint gains.
  using Params = ComputedTorqueParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  ComputedTorqueControl(const Model<Scalar, N>& model, const Params& params)
      : model_(model), data_(model_, Storage::linear),
        p_((catalog::check(params, model.n()), params)), q_ref_(params.q_ref),
        qd_ref_(Vector::Zero(model.n())), qdd_ref_(Vector::Zero(model.n())), a_(Vector::Zero(model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s]; the task reference is not used.
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& /*ref*/,
               Vector& tau) {
    fast_kinematics(model_, data_, q, qd);  // x, J, Jd: all the law needs besides H qdd
    a_ = qdd_ref_ + p_.Kv * (qd_ref_ - qd) + p_.Kp * (q_ref_ - q);
    tau = rnea(model_, data_, q, qd, a_);  // H qdd + h + B qd + g in O(n), without forming H
  }

  /// Joint reference [rad], [rad/s], [rad/s^2] (dim n each).
  void set_reference(const Vector& q_ref, const Vector& qd_ref, const Vector& qdd_ref) {
    q_ref_ = q_ref;
    qd_ref_ = qd_ref;
    qdd_ref_ = qdd_ref;
  }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): the kinematics and rnea's quantities at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  Vector q_ref_, qd_ref_, qdd_ref_;
  Vector a_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
