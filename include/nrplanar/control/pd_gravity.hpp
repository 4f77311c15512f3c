/// @file control/pd_gravity.hpp
/// Joint PD control with gravity compensation: tau = Kp (q_r - q) - Kd qd + g(q).
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of PdGravityControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct PdGravityParams {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "pd_gravity", "PdGravityControl",
      "Joint PD control with gravity compensation: tau = Kp (q_ref - q) - Kd qd + g(q); the set point is "
      "asymptotically stable for any Kp, Kd > 0 (Takegaki and Arimoto)."};
  Eigen::Matrix<Scalar, N, 1> q_ref = catalog::unset<Eigen::Matrix<Scalar, N, 1>>();  ///< [rad]
  Scalar Kp = Scalar(100);            ///< [N m/rad]
  Scalar Kd = Scalar(20);             ///< [N m s/rad]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(q_ref, "rad", "joint set point", catalog::any(), catalog::required),
                           NRPLANAR_FIELD(Kp, "N m/rad", "joint stiffness, the same for every joint",
                                          catalog::nonnegative()),
                           NRPLANAR_FIELD(Kd, "N m s/rad", "joint damping, the same for every joint",
                                          catalog::nonnegative()));
  }
};

/// Regulates the joints to a fixed q_r; with Kp, Kd > 0 the equilibrium q_r is asymptotically stable for any
/// arm (Takegaki and Arimoto), because g(q) is compensated exactly. Needs no task; `ref` is ignored.
template <typename Scalar, int N = Eigen::Dynamic>
class PdGravityControl {
 public:
  /// Its parameters: the joint set point and the joint gains.
  using Params = PdGravityParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  PdGravityControl(const Model<Scalar, N>& model, const Params& params)
      : model_(model), data_(model_), p_((catalog::check(params, model.n()), params)), q_ref_(params.q_ref),
        kp_(Vector::Constant(model.n(), params.Kp)), kd_(Vector::Constant(model.n(), params.Kd)) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s]; the task reference is not used.
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& /*ref*/,
               Vector& tau) {
    gravity(model_, data_, q);
    tau = kp_.cwiseProduct(q_ref_ - q) - kd_.cwiseProduct(qd) + data_.g;
  }

  /// Replaces the joint set point q_r [rad] (dim n) for the following calls; the gains stay.
  void set_reference(const Vector& q_ref) { q_ref_ = q_ref; }
  Vector& kp() { return kp_; }  ///< per-joint stiffness [N m/rad] (dim n), from Kp at construction
  Vector& kd() { return kd_; }  ///< per-joint damping [N m s/rad] (dim n), from Kd at construction
  /// The parameters it was built with, as the constructor checked them (set_reference, kp(), kd() do not
  /// change them).
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): data().g, the gravity torques at its q.
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  Vector q_ref_, kp_, kd_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
