/// @file control/clik.hpp
/// Closed-loop inverse kinematics: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z, the kinematic controller.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of ClikControl. The null-space damping is not among them: at the velocity level there is no qd to damp.
template <typename Scalar, int N = Eigen::Dynamic>
struct ClikParams : NullSpace<Scalar, N>, SingularTolerance {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "clik", "ClikControl",
      "Closed-loop inverse kinematics for kinematic simulation: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z, "
      "z = criterion_gain grad criterion; dls_damping > 0 uses J^T (J J^T + dls_damping^2 I)^-1 instead of J^+",
      catalog::follows_task | catalog::velocity_level};
  Scalar K = Scalar(10);           ///< [1/s]
  Scalar dls_damping = Scalar(0);  ///< [m/rad]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    using NS = NullSpace<Scalar, N>;
    const auto ns = NS::fields();
    return std::tuple_cat(
        std::make_tuple(NRPLANAR_FIELD(K, "1/s", "gain of the task error, e_d = -K e", catalog::nonnegative())),
        std::make_tuple(std::get<1>(ns), std::get<2>(ns)),  // the criterion and its gain; no damping of qd
        std::make_tuple(NRPLANAR_FIELD(dls_damping, "m/rad",
                                       "constant damping factor of the damped least-squares inverse (0: J^+)",
                                       catalog::nonnegative())),
        SingularTolerance::fields());
  }
};

/// \brief The velocity-level controller of a kinematic simulation (the joint velocities are the input).
///
/// With qd as commanded, e = x_r - x obeys e_d = -K e, so a trajectory started on the path stays on it and an
/// initial error decays as exp(-K t). z = criterion_gain grad w(q) is the null-space velocity. dls_damping > 0
/// switches to the damped least-squares inverse J^T (J J^T + dls_damping^2 I)^{-1} (constant damping).
template <typename Scalar, int N = Eigen::Dynamic>
class ClikControl {
 public:
  using Params = ClikParams<Scalar, N>;
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;
  static constexpr bool kinematic = Params::kind.flags & catalog::velocity_level;  ///< its output is qd

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit ClikControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_), p_((catalog::check(params, model.n()), params)),
        Jp_(MatrixN2::Zero(model.n(), 2)), zero_(Vector::Zero(model.n())), z_(Vector::Zero(model.n())),
        grad_(Vector::Zero(model.n())) {}

  /// Writes the joint velocity qd [rad/s] (dim n) for the joint angles q [rad] at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const TaskReference<Scalar>& ref, Vector& qd) {
    fast_kinematics(model_, data_, q, zero_);
    detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    if (p_.dls_damping != Scalar(0)) {
      A(0, 0) += p_.dls_damping * p_.dls_damping;
      A(1, 1) += p_.dls_damping * p_.dls_damping;
      Jp_.noalias() = data_.J.transpose() * detail::inverse2(A);
    } else {
      Jp_.noalias() = data_.J.transpose() * detail::checked_inverse2(A, p_.singular_tolerance, Params::kind.title);
    }
    qd.noalias() = Jp_ * (ref.xd + p_.K * (ref.x - data_.x));
    if (p_.active()) {
      p_.evaluate(q, zero_, z_, grad_);
      detail::add_null_space(qd, Jp_, data_.J, z_);
    }
  }

  const Params& params() const { return p_; }
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  MatrixN2 Jp_;
  Vector zero_, z_, grad_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
