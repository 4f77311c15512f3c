/// @file control/damped_least_squares.hpp
/// Control (16) with the damped least-squares inverse J^# = J^T (J J^T + lambda^2 I)^{-1}, usable through singularities.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"
#include "task_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of DampedLeastSquaresControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct DampedLeastSquaresParams : TaskGains<Scalar>, NullSpace<Scalar, N> {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "damped_least_squares", "DampedLeastSquaresControl",
      "Control (16) with the damped least-squares inverse J^T (J J^T + lambda^2 I)^-1, lambda^2 = lambda_max^2 "
      "(1 - (sigma_min/epsilon)^2) below sigma_min = epsilon and 0 above: exact away from singularities, finite "
      "at them",
      catalog::follows_task};
  Scalar epsilon = Scalar(0.05);     ///< [m/rad]
  Scalar lambda_max = Scalar(0.1);   ///< [m/rad]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        TaskGains<Scalar>::fields(), NullSpace<Scalar, N>::fields(),
        std::make_tuple(NRPLANAR_FIELD(epsilon, "m/rad", "smallest singular value of J below which damping starts",
                                       catalog::positive()),
                        NRPLANAR_FIELD(lambda_max, "m/rad", "damping factor at the singularity",
                                       catalog::positive())));
  }
};

/// \brief Eq. (16) with J^+ replaced by the damped least-squares inverse (Nakamura and Hanafusa; Wampler).
///
/// Variable damping (Maciejewski and Klein): lambda^2 = lambda_max^2 (1 - (sigma_min/epsilon)^2) when
/// sigma_min < epsilon, else 0, so away from singularities this is exactly the pseudoinverse control (16) and the
/// damping grows smoothly as J loses rank; J J^T + lambda^2 I stays regular at a singularity. The price is a task
/// error near the singularity, in the direction of the lost singular vector. Any point and orientation task
/// (TaskReference, m = 2 or 3 rows) is resolved the same way with the m x m matrix J J^T.
template <typename Scalar, int N = Eigen::Dynamic>
class DampedLeastSquaresControl {
 public:
  /// Its parameters: task gains, null-space term and the damping schedule (epsilon, lambda_max).
  using Params = DampedLeastSquaresParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit DampedLeastSquaresControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)), point_(model_),
        Jp_(model.n()), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())), grad_(Vector::Zero(model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);  // x, J, Jd: all the law needs besides H qdd
    detail::with_task(model_, data_, qd, ref, p_, point_, [&](const auto& J, const auto& a) { resolve(J, a, q, qd, tau); });
  }

  const Scalar& lambda2() const { return lambda2_; }  ///< damping lambda^2 of the last call [m^2/rad^2]
  const Vector& qdd() const { return qdd_; }          ///< the commanded joint acceleration [rad/s^2]
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): the kinematics and rnea's quantities at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  // qdd = J^# a + (I - J^# J) xi with J^# = J^T (J J^T + lambda^2 I)^-1 for a task of M rows.
  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a, const Vector& q, const Vector& qd,
               Vector& tau) {
    using std::sqrt;
    auto& Jp = Jp_.template get<M>();
    detail::MatrixM<Scalar, M> A = J * J.transpose();
    Scalar lmin, lmax;
    detail::sym_extremes(A, lmin, lmax);
    const Scalar smin = sqrt(value_of(lmin) > 0 ? lmin : Scalar(0));
    const Scalar& eps = p_.epsilon;
    lambda2_ = value_of(smin) < value_of(eps) ? p_.lambda_max * p_.lambda_max * (Scalar(1) - (smin / eps) * (smin / eps))
                                              : Scalar(0);
    for (int i = 0; i < M; ++i) A(i, i) += lambda2_;
    Jp.noalias() = J.transpose() * detail::inverse_sym(A);
    qdd_.noalias() = Jp * a;
    if (p_.active()) {
      p_.evaluate(q, qd, xi_, grad_);
      detail::add_null_space(qdd_, Jp, J, xi_);
    }
    tau = rnea(model_, data_, q, qd, qdd_);  // H qdd + h + B qd + g in O(n), without forming H
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  Scalar lambda2_{0};
  PointKinematics<Scalar, N> point_;
  detail::TaskColumns<Scalar, N> Jp_;
  Vector qdd_, xi_, grad_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
