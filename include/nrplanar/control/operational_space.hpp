/// @file control/operational_space.hpp
/// Operational-space control with the dynamically consistent (inertia-weighted) pseudoinverse (Khatib).
#pragma once

#include <nrplanar/abi.hpp>

#include "common.hpp"
#include "null_space.hpp"
#include "task_inertia.hpp"
#include "task_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of OperationalSpaceControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct OperationalSpaceParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "operational_space", "OperationalSpaceControl",
      "Operational-space control (Khatib): tau = J^T Lambda a + h + B qd + g + N^T H xi, Lambda = (J H^-1 J^T)^-1, "
      "a the bracket of (16): the inertia-weighted least-norm joint acceleration",
      catalog::follows_task};
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(TaskGains<Scalar>::fields(), NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
};

/// \brief tau = J^T Lambda a + h + B qd + g + N^T tau0, Lambda = (J H^{-1} J^T)^{-1}, Jbar = H^{-1} J^T Lambda,
/// N^T = I - J^T Jbar^T (Khatib 1987).
///
/// a is the bracket of eq. (16). Equivalently qdd = Jbar a + (I - Jbar J) H^{-1} tau0: eq. (16) with the
/// inertia-weighted pseudoinverse Jbar, the one that minimises the kinetic-energy norm qdd^T H qdd. The null-space
/// torque is tau0 = H xi with xi the null-space term, and N^T keeps it out of the task: J qdd = a exactly.
/// Any point and orientation task (TaskReference, m = 2 or 3 rows) works the same way, Lambda then m x m.
/// One call is O(n): H^{-1} J^T from the articulated-body factors (detail::TaskInertia), and N^T H xi + h + B qd
/// + g = rnea(q, qd, xi) - J^T Lambda J xi, so that H is never formed.
template <typename Scalar, int N = Eigen::Dynamic>
class OperationalSpaceControl {
 public:
  /// Its parameters: task gains, null-space term, singular tolerance.
  using Params = OperationalSpaceParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// Task-space inertia, m x m with m <= 3 (a fixed maximum size: no allocation).
  using MatrixLambda = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic, 0, 3, 3>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit OperationalSpaceControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)),
        point_(model_), inertia_(model.n()) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);  // x, J, Jd
    detail::with_task(model_, data_, qd, ref, p_, point_, [&](const auto& J, const auto& a) { resolve(J, a, q, qd, tau); });
  }

  /// Task-space inertia of the last call, m x m [kg] (for the position rows; kg m^2 for the orientation row).
  const MatrixLambda& Lambda() const { return Lambda_; }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  // tau = J^T Lambda a + h + B qd + g + N^T H xi for a task of M rows.
  template <typename DJ, int M>
  void resolve(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a, const Vector& q, const Vector& qd,
               Vector& tau) {
    const auto& Lambda = inertia_.template factor<M>(model_, data_, q, J, p_.singular_tolerance, Params::kind.title);
    inertia_.torque(p_, model_, data_, q, qd, qd, J, Eigen::Matrix<Scalar, M, 1>(Lambda * a), tau);
    Lambda_ = Lambda;
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  PointKinematics<Scalar, N> point_;
  detail::TaskInertia<Scalar, N> inertia_;
  MatrixLambda Lambda_ = MatrixLambda::Zero(2, 2);
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
