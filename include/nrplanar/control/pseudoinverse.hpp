/// @file control/pseudoinverse.hpp
/// The paper's task-space control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g,
/// optionally with a null-space term.
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"
#include "task_space.hpp"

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
/// One call is O(n) for a 2- or 3-row task: fast_kinematics, the m x m inverse, and rnea(q, qd, qdd) for
/// H qdd + h + B qd + g without forming H.
/// The task may name any point of the arm and the last link's orientation (TaskReference): J and a then have m = 2
/// or 3 rows, and J J^T is m x m. Throws SingularityError when sigma_min(J)/sigma_max(J) <= singular_tolerance.
template <typename Scalar, int N = Eigen::Dynamic>
class PseudoinverseControl {
 public:
  /// Its parameters: task gains, null-space term, singular tolerance.
  using Params = PseudoinverseParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit PseudoinverseControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)), point_(model_),
        Jp_(model.n()), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())), grad_(Vector::Zero(model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);  // x, J, Jd: all the law needs besides H qdd
    detail::with_task(model_, data_, qd, ref, p_, point_, [&](const auto& J, const auto& a) { resolve(J, a, q, qd, tau); });
  }

  const Vector& qdd() const { return qdd_; }  ///< the commanded joint acceleration of the last call [rad/s^2]
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): the kinematics and rnea's quantities at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  // qdd = J^+ a + (I - J^+ J) xi for a task of M rows, tau = H qdd + h + B qd + g.
  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a, const Vector& q, const Vector& qd,
               Vector& tau) {
    auto& Jp = Jp_.template get<M>();
    const detail::MatrixM<Scalar, M> A = J * J.transpose();
    Jp.noalias() = J.transpose() * detail::checked_inverse(A, p_.singular_tolerance, Params::kind.title);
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
  PointKinematics<Scalar, N> point_;
  detail::TaskColumns<Scalar, N> Jp_;
  Vector qdd_, xi_, grad_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
