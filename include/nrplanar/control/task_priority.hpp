/// @file control/task_priority.hpp
/// Task-priority control at the acceleration level: a stack of tasks, each resolved in the null space of those above
/// it (Siciliano and Slotine 1991), with the inertia-weighted, dynamically consistent variant (Khatib 1987); the
/// obstacle-avoidance task of Maciejewski and Klein (1985) on the arm's closest point.
#pragma once

#include <nrplanar/abi.hpp>

#include <tuple>

#include "../world/clearance.hpp"
#include "../task/parameter.hpp"
#include "common.hpp"
#include "null_space.hpp"
#include "task_space.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of TaskPriorityControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct TaskPriorityParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "task_priority", "TaskPriorityControl",
      "A stack of tasks at the acceleration level, each resolved in the null space of those above it (Siciliano and "
      "Slotine; dynamically consistent: Khatib): the run's task, then the clearance task below the activation "
      "distance (Maciejewski and Klein: d_dd = clearance_Kp (activation - d) - clearance_Kv d_d), then the "
      "secondary task, then xi = posture_Kp (posture - q) - null_damping qd + criterion_gain grad w",
      catalog::follows_task};
  /// How each level is inverted and the null spaces are weighted.
  enum class Projection { orthogonal, dynamically_consistent };

  /// How the levels are inverted and weighted: orthogonal (P_0 = I) or dynamically_consistent (P_0 = H^-1).
  Projection projection = Projection::orthogonal;
  TaskParameter<Scalar> secondary;            ///< empty: none
  Scalar secondary_Kp = Scalar(100);          ///< [1/s^2]
  Scalar secondary_Kv = Scalar(20);           ///< [1/s]
  World<Scalar> obstacles;                    ///< [m]
  Scalar link_radius = Scalar(0);             ///< [m]
  Scalar activation = Scalar(0);              ///< [m]; 0: no clearance task
  Scalar clearance_Kp = Scalar(100);          ///< [1/s^2]
  Scalar clearance_Kv = Scalar(20);           ///< [1/s]
  Vector posture = catalog::unset<Vector>();  ///< [rad]; not given: no posture task
  Scalar posture_Kp = Scalar(0);              ///< [1/s^2]
  Scalar damping = Scalar(0.01);              ///< [m/rad]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        TaskGains<Scalar>::fields(),
        std::make_tuple(
            NRPLANAR_FIELD(projection, "",
                           "orthogonal: Moore-Penrose inverses and null spaces (Siciliano and Slotine); "
                           "dynamically_consistent: inertia-weighted ones, so that no lower level's torque "
                           "accelerates a higher task (Khatib)",
                           catalog::any(), catalog::none, "orthogonal|dynamically_consistent"),
            NRPLANAR_FIELD(secondary, "", "the secondary task, a task on any point of the arm (none: no such level)"),
            NRPLANAR_FIELD(secondary_Kp, "1/s^2", "stiffness of the secondary task's error dynamics",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(secondary_Kv, "1/s", "damping of the secondary task's error dynamics",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(obstacles, "m", "the obstacles of the clearance task (a run file: the run's obstacles)",
                           catalog::any(), catalog::from_world),
            NRPLANAR_FIELD(link_radius, "m", "every link is a capsule of this radius", catalog::nonnegative()),
            NRPLANAR_FIELD(activation, "m",
                           "clearance below which the clearance task pushes the closest point away (0: no task)",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(clearance_Kp, "1/s^2", "stiffness of the clearance task, d_dd = Kp (activation - d) - ...",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(clearance_Kv, "1/s", "damping of the clearance task, ... - Kv d_d",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(posture, "rad", "joint posture the last level pulls towards (none: no posture term)"),
            NRPLANAR_FIELD(posture_Kp, "1/s^2", "stiffness of the posture term", catalog::nonnegative()),
            NRPLANAR_FIELD(damping, "m/rad",
                           "damping of the lower levels: lambda^2 = damping^2 - sigma_min^2 where sigma_min of the "
                           "level's projected Jacobian falls below damping (exact above it)",
                           catalog::positive())),
        NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
};

/// \brief Task-priority control: the levels are resolved in turn, each in the null space of all above it, at the
/// acceleration level of control (16), and tau = H qdd + h + B qd + g.
///
/// With P_0 = I (orthogonal) or H^{-1} (dynamically consistent), every level k of Jacobian J_k and commanded
/// acceleration a_k (the bracket of (16) for its point) updates
///   G_k = P_{k-1} J_k^T (J_k P_{k-1} J_k^T + lambda_k^2 I)^{-1},  qdd += G_k (a_k - J_k qdd),
///   P_k = P_{k-1} - G_k J_k P_{k-1},
/// the recursive null-space projection (Siciliano and Slotine 1991) written with P_k = N_k P_0: orthogonally,
/// G_k = (J_k N_{k-1})^+ and N_k the projector onto the null space of J_1..J_k; with P_0 = H^{-1}, G_k is the
/// inertia-weighted inverse of J_k N_{k-1} and N_k the dynamically consistent projector (N_k H^{-1} symmetric, so
/// J_i H^{-1} N_k^T = 0 for i <= k: no torque of a lower level accelerates a higher task). The last level is the
/// joint-space term xi (posture, damping, criterion): qdd += N xi. Every G_k lies in the range of P_{k-1}, so a
/// level never disturbs those above it: with the exact model the run's task keeps e_dd + Kv e_d + Kp e = 0 whatever
/// follows; a lower level is met exactly where the levels above leave it room (lambda_k = 0). A last step of
/// iterative refinement on the run's task keeps that true in floating point too, whatever the damping.
///
/// The levels: (1) the run's task (any point, m = 2 or 3; SingularityError when it loses rank); (2) the clearance
/// task when the clearance d < activation: the distance of the closest pair (world/clearance.hpp), one row
/// J_c = grad d^T = n^T J_p for the closest point p held fixed on its link and the normal n fixed (Maciejewski and
/// Klein 1985), a_c = clearance_Kp (activation - d) - clearance_Kv d_d - n^T Jd_p qd; (3) the secondary task (any
/// task of task.hpp on any point, with secondary_Kp, secondary_Kv); (4) xi. Levels 2 and 3 are damped near their
/// algorithmic singularities: lambda^2 = damping^2 - sigma_min^2 for sigma_min < damping. The clearance task
/// switches on and off at d = activation, so the torque jumps there (a hard priority has no smooth activation).
template <typename Scalar, int N = Eigen::Dynamic>
class TaskPriorityControl {
 public:
  /// Its parameters: the task stack's gains and levels, null-space term, singular tolerance.
  using Params = TaskPriorityParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A joint-space matrix (dim n x n).
  using Matrix = Eigen::Matrix<Scalar, N, N>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit TaskPriorityControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_), p_((catalog::check(params, model.n()), params)), point_(model_),
        closest_(model_), clearance_(model_), llt_(Matrix::Identity(model.n(), model.n())),
        P_(Matrix::Identity(model.n(), model.n())), qdd_(Vector::Zero(model.n())), xi_(Vector::Zero(model.n())),
        grad_(Vector::Zero(model.n())), work_(Level<1>(model.n()), Level<2>(model.n()), Level<3>(model.n())),
        G1_(Eigen::Matrix<Scalar, N, 3>::Zero(model.n(), 3)), J1_(Eigen::Matrix<Scalar, 3, N>::Zero(3, model.n())) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& t, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    const bool inertia = p_.projection == Params::Projection::dynamically_consistent;
    if (inertia) detail::controller_terms(model_, data_, q, qd);
    else fast_kinematics(model_, data_, q, qd);  // no H: the torque comes from rnea below, in O(n)
    if (inertia) {  // P_0 = H^{-1}
      llt_.compute(data_.H);
      P_.setIdentity();
      llt_.solveInPlace(P_);
    } else {
      P_.setIdentity();
    }
    qdd_.setZero();
    levels_ = 0;
    detail::with_task(model_, data_, qd, ref, p_, point_, [&](const auto& J, const auto& a) { level(J, a, true); });
    clearance_task(qd);
    if (p_.secondary) {
      p_.secondary(t, secondary_);
      point_kinematics(model_, data_, qd, secondary_, point_);
      TaskGains<Scalar> g;
      g.Kp = p_.secondary_Kp;
      g.Kv = p_.secondary_Kv;
      if (point_.m == 2)
        level(point_.J.template topRows<2>(), detail::point_acceleration<2>(point_, secondary_, g), false);
      else
        level(point_.J, detail::point_acceleration<3>(point_, secondary_, g), false);
    }
    null_space_term(q, qd, inertia);
    refine();
    if (inertia) {
      tau.noalias() = data_.H * qdd_;
      tau += data_.nle;
    } else {
      tau = rnea(model_, data_, q, qd, qdd_);
    }
  }

  /// The null-space projector N after every task level of the last call (n x n): P (orthogonal) or P H.
  Matrix null_projector() const {
    if (p_.projection == Params::Projection::dynamically_consistent) return P_ * data_.H;
    return P_;
  }
  /// The task levels of the last call (1 to 3: the run's task, the clearance task when active, the secondary).
  int levels() const { return levels_; }
  /// The clearance of the last call (distance [m] +inf without obstacles; set only when activation > 0).
  const Clearance<Scalar, N>& clearance() const { return clearance_; }
  const Vector& qdd() const { return qdd_; }  ///< the commanded joint acceleration of the last call [rad/s^2]
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics at its q, qd, and data().H and data().nle with the
  /// dynamically consistent projection.
  const Data<Scalar, N>& data() const { return data_; }

 private:
  /// The workspaces of a level of M rows: J P (M x n) and G (n x M), sized once.
  template <int M>
  struct Level {
    explicit Level(int n) : JP(Eigen::Matrix<Scalar, M, N>::Zero(M, n)), G(Eigen::Matrix<Scalar, N, M>::Zero(n, M)) {}
    Eigen::Matrix<Scalar, M, N> JP;
    Eigen::Matrix<Scalar, N, M> G;
  };

  // One level: G = P J^T (J P J^T + lambda^2 I)^-1, qdd += G (a - J qdd), P -= G J P.
  template <typename DJ, int M>
  void level(const Eigen::MatrixBase<DJ>& J, const Eigen::Matrix<Scalar, M, 1>& a, bool primary) {
    using std::sqrt;
    Level<M>& w = std::get<M - 1>(work_);
    w.JP.noalias() = J * P_;
    detail::MatrixM<Scalar, M> A = w.JP * J.transpose();
    detail::MatrixM<Scalar, M> Ainv;
    if (primary) {
      Ainv = detail::checked_inverse(A, p_.singular_tolerance, Params::kind.title);
    } else {
      Scalar lmin, lmax;
      detail::sym_extremes(A, lmin, lmax);
      const Scalar d2 = p_.damping * p_.damping;
      if (value_of(lmin) < value_of(d2)) {
        const Scalar lambda2 = d2 - (value_of(lmin) > 0 ? lmin : Scalar(0));
        for (int i = 0; i < M; ++i) A(i, i) += lambda2;
      }
      Ainv = detail::inverse_sym(A);
    }
    w.G.noalias() = w.JP.transpose() * Ainv;  // P symmetric: P J^T = (J P)^T
    const Eigen::Matrix<Scalar, M, 1> r = a - J * qdd_;
    qdd_.noalias() += w.G * r;
    P_.noalias() -= w.G * w.JP;
    ++levels_;
    if (primary) {  // kept for refine()
      m1_ = M;
      G1_.template leftCols<M>() = w.G;  // fixed-size blocks: M is the level's row count at compile time
      J1_.template topRows<M>() = J;
      a1_.template head<M>() = a;
    }
  }

  // One step of iterative refinement on the run's task, qdd += G_1 (a_1 - J_1 qdd): zero in exact arithmetic; in
  // floating point it removes what a nearly singular lower level (lambda_k^2 near rounding times (J_k P)^2, the
  // damping far below the level's singular values) lets leak into the task through the rounding of P.
  void refine() {
    Eigen::Matrix<Scalar, 3, 1> r = a1_;
    r.head(m1_).noalias() -= J1_.topRows(m1_) * qdd_;
    qdd_.noalias() += G1_.leftCols(m1_) * r.head(m1_);
  }

  // Maciejewski and Klein's avoidance along the normal of the closest pair, while it is closer than activation.
  void clearance_task(const Vector& qd) {
    if (!(value_of(p_.activation) > 0) || p_.obstacles.size() == 0) return;
    nrplanar::clearance(model_, data_, p_.obstacles, p_.link_radius, clearance_);
    const Scalar& d = clearance_.distance;
    if (!(value_of(d) < value_of(p_.activation))) return;
    point_kinematics(model_, data_, qd, clearance_.link, Scalar(clearance_.t * model_.L()(clearance_.link)), false,
                     closest_);
    const Scalar dd = clearance_.gradient.dot(qd);
    Eigen::Matrix<Scalar, 1, 1> a;
    a(0) = p_.clearance_Kp * (p_.activation - d) - p_.clearance_Kv * dd -
           clearance_.normal.dot(closest_.Jdqd.template head<2>());
    level(clearance_.gradient.transpose(), a, false);
  }

  // qdd += N xi with N = P (orthogonal) or P H (dynamically consistent).
  void null_space_term(const Vector& q, const Vector& qd, bool inertia) {
    const bool posture = !catalog::is_unset(p_.posture) && p_.posture_Kp != Scalar(0);
    if (!posture && !p_.active()) return;
    if (p_.active()) p_.evaluate(q, qd, xi_, grad_);
    else xi_.setZero();
    if (posture) xi_ += p_.posture_Kp * (p_.posture - q);
    if (inertia) {
      grad_.noalias() = data_.H * xi_;
      qdd_.noalias() += P_ * grad_;
    } else {
      qdd_.noalias() += P_ * xi_;
    }
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  PointKinematics<Scalar, N> point_, closest_;
  Clearance<Scalar, N> clearance_;
  TaskReference<Scalar> secondary_;
  Eigen::LLT<Matrix> llt_;  // factorised from I at construction: one sized only has no valid info() to copy
  Matrix P_;
  Vector qdd_, xi_, grad_;
  std::tuple<Level<1>, Level<2>, Level<3>> work_;
  Eigen::Matrix<Scalar, N, 3> G1_;  // the run's task level: its inverse G_1, rows J_1 and acceleration a_1
  Eigen::Matrix<Scalar, 3, N> J1_;
  Eigen::Matrix<Scalar, 3, 1> a1_ = Eigen::Matrix<Scalar, 3, 1>::Zero();
  int levels_ = 0, m1_ = 2;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
