/// @file control/minimum_torque.hpp
/// The minimum joint torque resolution: the least ||tau|| that realises the task acceleration of eq. (16).
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "task_inertia.hpp"
#include "task_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of MinimumTorqueControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct MinimumTorqueParams : TaskGains<Scalar>, SingularTolerance {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "minimum_torque", "MinimumTorqueControl",
      "The least-norm joint torque that realises the task acceleration of (16) (Hollerbach and Suh), with "
      "-torque_damping qd projected into the null space of J H^-1 to keep the self-motion bounded",
      catalog::follows_task};
  Scalar torque_damping = Scalar(0);  ///< [N m s/rad]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(TaskGains<Scalar>::fields(),
                          std::make_tuple(NRPLANAR_FIELD(torque_damping, "N m s/rad",
                                                         "self-motion damping torque -torque_damping qd, projected "
                                                         "so that it leaves the task alone",
                                                         catalog::nonnegative())),
                          SingularTolerance::fields());
  }
};

/// \brief tau = W^+ (a + W n) + (I - W^+ W) tau0 with W = J H^{-1}, n = h + B qd + g, W^+ = W^T (W W^T)^{-1}.
///
/// The arm's acceleration is qdd = H^{-1} (tau - n), so the task J qdd = a (a the bracket of eq. 16) is the linear
/// constraint W tau = a + W n on tau, and W^+ gives its least-norm solution (Hollerbach and Suh, 1987). Pure
/// torque minimisation is known to let the self-motion velocity grow over long motions; the optional
/// tau0 = -torque_damping qd, projected into the null space of W, damps it without touching the task.
/// Any point and orientation task (TaskReference, m = 2 or 3 rows) works the same way. One call is O(n): W^T =
/// H^{-1} J^T from the articulated-body factors (detail::TaskInertia), never H.
template <typename Scalar, int N = Eigen::Dynamic>
class MinimumTorqueControl {
 public:
  /// Its parameters: task gains, null-space torque damping, singular tolerance.
  using Params = MinimumTorqueParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit MinimumTorqueControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)),
        point_(model_), inertia_(model.n()), Wp_(model.n()), tau0_(Vector::Zero(model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);  // x, J, Jd
    nonlinear_effects(model_, data_, q, qd);
    detail::with_task(model_, data_, qd, ref, p_, point_,
                      [&](const auto& J, const auto& a) { resolve(J, a, q, qd, tau); });
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics and data().nle at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  // tau = W^+ (a + W n) + (I - W^+ W) tau0 for a task of M rows.
  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a, const Vector& q, const Vector& qd,
               Vector& tau) {
    const auto Wt = inertia_.template solve<M>(model_, data_, q, J);  // W^T = H^{-1} J^T (H symmetric), O(n)
    auto& Wp = Wp_.template get<M>();
    const detail::MatrixM<Scalar, M> A = Wt.transpose() * Wt;
    Wp.noalias() = Wt * detail::checked_inverse(A, p_.singular_tolerance, Params::kind.title);
    const Eigen::Matrix<Scalar, M, 1> c = a + Wt.transpose() * data_.nle;
    tau.noalias() = Wp * c;
    if (p_.torque_damping != Scalar(0)) {
      tau0_ = -p_.torque_damping * qd;
      detail::add_null_space(tau, Wp, Wt.transpose(), tau0_);
    }
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  PointKinematics<Scalar, N> point_;
  detail::TaskInertia<Scalar, N> inertia_;
  detail::TaskColumns<Scalar, N> Wp_;
  Vector tau0_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
