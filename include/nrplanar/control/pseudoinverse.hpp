/// @file control/pseudoinverse.hpp
/// The paper's task-space control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g,
/// optionally with a null-space term.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of PseudoinverseControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct PseudoinverseParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "pseudoinverse", "PseudoinverseControl",
      "The paper's control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g, "
      "plus (I - J^+ J) xi in the joint accelerations for the null-space term xi",
      catalog::follows_task};
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(TaskGains<Scalar>::fields(), NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
};

/// \brief Resolved-acceleration control with the Moore-Penrose pseudoinverse J^+ = J^T (J J^T)^{-1} (eq. 16).
///
/// The commanded joint acceleration is qdd = J^+ a + (I - J^+ J) xi with a the bracket of (16) and xi the optional
/// null-space term; tau = H qdd + h + B qd + g. With the exact model J qdd = a, so the task error obeys
/// e_dd + Kv e_d + Kp e = 0 whatever xi is. Without a null-space term nothing controls the self-motion.
/// Throws SingularityError when sigma_min(J)/sigma_max(J) <= singular_tolerance.
template <typename Scalar, int N = Eigen::Dynamic>
class PseudoinverseControl {
 public:
  using Params = PseudoinverseParams<Scalar, N>;
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using MatrixN2 = Eigen::Matrix<Scalar, N, 2>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit PseudoinverseControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_), p_((catalog::check(params, model.n()), params)),
        Jp_(MatrixN2::Zero(model.n(), 2)), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())),
        grad_(Vector::Zero(model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    detail::controller_terms(model_, data_, q, qd);
    const detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    Jp_.noalias() = data_.J.transpose() * detail::checked_inverse2(A, p_.singular_tolerance, Params::kind.title);
    qdd_.noalias() = Jp_ * detail::task_acceleration(data_, qd, ref, p_);
    if (p_.active()) {
      p_.evaluate(q, qd, xi_, grad_);
      detail::add_null_space(qdd_, Jp_, data_.J, xi_);
    }
    tau.noalias() = data_.H * qdd_;
    tau += data_.nle;
  }

  const Vector& qdd() const { return qdd_; }  ///< the commanded joint acceleration of the last call [rad/s^2]
  const Params& params() const { return p_; }
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  MatrixN2 Jp_;
  Vector qdd_, xi_, grad_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
