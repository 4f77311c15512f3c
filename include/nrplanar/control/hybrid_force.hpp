/// @file control/hybrid_force.hpp
/// Hybrid position/force control along a surface, in operational space: motion along the surface's tangent, a
/// force along its normal, the force loop closed on the measured contact force (Raibert & Craig 1981; Khatib 1987).
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>

#include "task_inertia.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of HybridForceControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct HybridForceParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "hybrid_force", "HybridForceControl",
      "Hybrid position/force control along a surface of normal n (Raibert and Craig, in operational space): the "
      "tip follows the task along the tangent with the gains of (16) and presses with the force F_d along -n, "
      "f = F_d + Kf (F_d - n . F_m) on the measured force F_m; F = Lambda (S_t a - Jd qd - Dn (n . xd) n) - f n - "
      "S_t F_m, tau = J^T F + h + B qd + g + N^T H xi. At rest, and sliding steadily, n . F_m = F_d",
      catalog::follows_task};
  Vector2 normal = Vector2(Scalar(0), Scalar(1));  ///< n, the surface's normal towards the arm (normalised)
  Scalar force = Scalar(10);                        ///< F_d [N]
  Scalar force_gain = Scalar(1);                    ///< Kf
  Scalar normal_damping = Scalar(50);               ///< Dn [1/s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(
            NRPLANAR_FIELD(normal, "", "normal n of the surface, pointing from it towards the arm (any length > 0)"),
            NRPLANAR_FIELD(force, "N", "normal force F_d to press with: the environment pushes back with F_d n",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(force_gain, "", "gain Kf of the force error F_d - n . F_m (the measured force)",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(normal_damping, "1/s", "damping Dn of the tip's motion along n",
                           catalog::nonnegative())),
        TaskGains<Scalar>::fields(), NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
  /// n must have a direction.
  void check(long /*n*/) const {
    using std::isfinite;
    const double len = value_of(Scalar(normal.norm()));
    if (!(len > 0) || !isfinite(len)) detail::fail("normal", "must be a finite nonzero vector, got length " + detail::num(len));
  }
};

/// \brief F = Lambda (S_t a - Jd qd - Dn (n . xd) n) - f n - S_t F_m, f = F_d + Kf (F_d - n . F_m),
/// tau = J^T F + h + B qd + g + N^T H xi (Khatib 1987), with S_t = I - n n^T.
///
/// a is the bracket of eq. (16) (the task's path; its normal part is dropped), F_m = ref.measured_force the
/// force the environment applies to the tip. The closed loop is xdd = S_t a - Dn (n . xd) n +
/// Lambda^-1 (F_m - f n - S_t F_m) = S_t a - Dn (n . xd) n + Lambda^-1 n (n . F_m - f): the measured tangential
/// force (friction) is compensated so that it does not leak into the normal direction through Lambda's coupling.
/// Where n . xdd = n . xd = 0 (at rest, or sliding along a flat surface), n . F_m = f, so (1 + Kf) n . F_m =
/// (1 + Kf) F_d: the normal force equals F_d exactly; Kf shapes the transient.
template <typename Scalar, int N = Eigen::Dynamic>
class HybridForceControl {
 public:
  /// Its parameters: surface normal, force set point and gain, normal damping, task gains, null-space term,
  /// singular tolerance.
  using Params = HybridForceParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit HybridForceControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)),
        n_(params.normal / params.normal.norm()), inertia_(model.n()) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s], the task reference and the measured force.
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);
    const detail::Matrix2<Scalar>& Lambda =
        inertia_.template factor<2>(model_, data_, q, data_.J, p_.singular_tolerance, Params::kind.title);
    const Vector2 Jdqd = data_.Jd * qd, xd = data_.J * qd, Fm = ref.measured_force;
    const Vector2 a = detail::task_acceleration(data_, qd, ref, p_) + Jdqd;  // the bracket of (16)
    const Scalar f = p_.force + p_.force_gain * (p_.force - n_.dot(Fm));
    const Vector2 acc = a - n_ * n_.dot(a) - Jdqd - p_.normal_damping * n_.dot(xd) * n_;
    const Vector2 F = Lambda * acc - f * n_ - (Fm - n_ * n_.dot(Fm));
    inertia_.torque(p_, model_, data_, q, qd, qd, data_.J, F, tau);  // h + B qd + g + J^T F + N^T H xi, O(n)
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  Vector2 n_;
  detail::TaskInertia<Scalar, N> inertia_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
