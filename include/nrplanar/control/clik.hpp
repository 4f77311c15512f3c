/// @file control/clik.hpp
/// Closed-loop inverse kinematics: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z, the kinematic controller.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"
#include "task_space.hpp"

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
/// Any point and orientation task (TaskReference, m = 2 or 3 rows) works the same way, e = (x_r - x, phi_r - phi).
template <typename Scalar, int N = Eigen::Dynamic>
class ClikControl {
 public:
  /// Its parameters: gain K, null-space term, damped least-squares factor, singular tolerance.
  using Params = ClikParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  static constexpr bool kinematic = Params::kind.flags & catalog::velocity_level;  ///< its output is qd

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit ClikControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)), point_(model_),
        Jp_(model.n()), zero_(Vector::Zero(model.n())), z_(Vector::Zero(model.n())), grad_(Vector::Zero(model.n())) {}

  /// Writes the joint velocity qd [rad/s] (dim n) for the joint angles q [rad] at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const TaskReference<Scalar>& ref, Vector& qd) {
    fast_kinematics(model_, data_, q, zero_);
    detail::with_task_velocity(model_, data_, zero_, ref, p_.K, point_,
                               [&](const auto& J, const auto& v) { resolve(J, v, q, qd); });
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): the tip kinematics at its q (data().x, J).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  // qd = J^+ v + (I - J^+ J) z for a task of M rows (J^# with dls_damping > 0).
  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& v, const Vector& q, Vector& qd) {
    auto& Jp = Jp_.template get<M>();
    detail::MatrixM<Scalar, M> A = J * J.transpose();
    if (p_.dls_damping != Scalar(0)) {
      for (int i = 0; i < M; ++i) A(i, i) += p_.dls_damping * p_.dls_damping;
      Jp.noalias() = J.transpose() * detail::inverse_sym(A);
    } else {
      Jp.noalias() = J.transpose() * detail::checked_inverse(A, p_.singular_tolerance, Params::kind.title);
    }
    qd.noalias() = Jp * v;
    if (p_.active()) {
      p_.evaluate(q, zero_, z_, grad_);
      detail::add_null_space(qd, Jp, J, z_);
    }
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  PointKinematics<Scalar, N> point_;
  detail::TaskColumns<Scalar, N> Jp_;
  Vector zero_, z_, grad_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
