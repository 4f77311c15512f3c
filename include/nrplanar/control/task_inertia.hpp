/// @file control/task_inertia.hpp
/// The task-space inertia Lambda = (J H^-1 J^T)^-1 and the dynamically consistent null-space torque N^T H xi of
/// Khatib (1987) in O(n): H^-1 J^T from the articulated-body factors, never H. A workspace sized once,
/// allocation-free after.
#pragma once

#include <nrplanar/abi.hpp>

#include "../aba.hpp"
#include "../derivatives.hpp"
#include "common.hpp"
#include "null_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace detail {

/// Lambda, H^-1 J^T and the torques of the operational-space laws at one configuration, for a task of up to 3 rows.
template <typename Scalar, int N>
class TaskInertia {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// H^-1 J^T, one row per joint (row-major: aba_solve_in_place's layout); the first M columns are in use.
  using Columns = Eigen::Matrix<Scalar, N, 3, Eigen::RowMajor>;

  explicit TaskInertia(int n)
      : HinvJt_(Columns::Zero(n, 3)), zero_(Vector::Zero(n)), xi_(Vector::Zero(n)), grad_(Vector::Zero(n)) {}

  /// H^-1 J^T (dim n x M) for the task Jacobian J (M x n) at q, in O(n M): aba at q (zero velocity and torque)
  /// leaves the articulated-body factors in data, and aba_solve_in_place applies H^-1 to the M columns of J^T.
  /// Overwrites aba's members of data (v, a, c, pA, IA, u, UD, qdd), not the kinematics.
  template <int M, typename DJ, typename Dq>
  auto solve(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
             const Eigen::MatrixBase<DJ>& J) {
    aba(model, data, q, zero_, zero_);
    auto W = HinvJt_.template leftCols<M>();
    W = J.transpose();
    aba_solve_in_place(model, data, W);
    return W;
  }

  /// Lambda [kg] of the task Jacobian J (M x n) at q, with H^-1 J^T (solve()) kept for the torques.
  /// SingularityError named `who` where J loses rank (sigma_min / sigma_max <= tol).
  template <int M, typename DJ, typename Dq>
  const MatrixM<Scalar, M>& factor(const Model<Scalar, N>& model, Data<Scalar, N>& data, const Eigen::MatrixBase<Dq>& q,
                                   const Eigen::MatrixBase<DJ>& J, double tol, const char* who) {
    const auto W = solve<M>(model, data, q, J);
    lambda<M>() = checked_inverse<Scalar, M>(MatrixM<Scalar, M>(J * W), tol, who);
    return lambda<M>();
  }

  /// tau = rnea(q, v, 0) + J^T F + N^T H xi, with rnea(q, v, 0) = h + B qd + g for v = qd and g for v = zero(),
  /// and xi the null-space term of `ns` at (q, qd) (after factor(); without a null-space term xi = 0 and factor()
  /// is not needed). Since N^T H xi = H xi - J^T Lambda J xi, this is J^T (F - Lambda J xi) + rnea(q, v, xi): one
  /// rnea pass, O(n), with neither H nor N formed.
  template <int M, typename DJ, typename Dv>
  void torque(const NullSpace<Scalar, N>& ns, const Model<Scalar, N>& model, Data<Scalar, N>& data, const Vector& q,
              const Vector& qd, const Eigen::MatrixBase<Dv>& v, const Eigen::MatrixBase<DJ>& J,
              Eigen::Matrix<Scalar, M, 1> F, Vector& tau) {
    if (ns.active()) {
      ns.evaluate(q, qd, xi_, grad_);
      F.noalias() -= lambda<M>() * (J * xi_);
      tau = rnea(model, data, q, v, xi_);
    } else {
      tau = rnea(model, data, q, v, zero_);
    }
    tau.noalias() += J.transpose() * F;
  }

  /// Lambda of the last factor() with M rows [kg; kg m^2 for an orientation row].
  template <int M>
  const MatrixM<Scalar, M>& Lambda() const {
    if constexpr (M == 2) return Lambda2_;
    else return Lambda3_;
  }
  /// H^-1 J^T of the last factor() (dim n x M) [1/kg, ...].
  template <int M>
  auto HinvJt() const { return HinvJt_.template leftCols<M>(); }
  /// A zero joint vector (dim n): the velocity argument of torque() for laws whose base is g alone.
  const Vector& zero() const { return zero_; }

 private:
  template <int M>
  MatrixM<Scalar, M>& lambda() {
    if constexpr (M == 2) return Lambda2_;
    else return Lambda3_;
  }

  Columns HinvJt_;
  MatrixM<Scalar, 2> Lambda2_ = MatrixM<Scalar, 2>::Zero();
  MatrixM<Scalar, 3> Lambda3_ = MatrixM<Scalar, 3>::Zero();
  Vector zero_, xi_, grad_;
};

}  // namespace detail
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
