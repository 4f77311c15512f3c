/// @file control/admittance.hpp
/// Task-space admittance control: the measured force moves a compliant frame x_c = x_r + e through a virtual
/// mass-spring-damper, and a stiff inner loop makes the tip follow x_c (the position-controlled counterpart of
/// impedance control; Siciliano, Sciavicco, Villani & Oriolo, Robotics, sec. 9.4).
#pragma once

#include <nrplanar/abi.hpp>

#include "task_inertia.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of AdmittanceControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct AdmittanceParams : TaskGains<Scalar>, NullSpace<Scalar, N>, SingularTolerance {
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "admittance", "AdmittanceControl",
      "Task-space admittance control: the offset e = x_c - x_r of a compliant frame obeys M edd + D ed + K e = "
      "F_m - F_d on the measured force F_m (states of the run), and the tip follows x_c with the gains of (16) in "
      "operational space, F = Lambda (xdd_c + Kv (xd_c - xd) + Kp (x_c - x) - Jd qd) - F_m, tau = J^T F + h + B qd "
      "+ g + N^T H xi. At rest F_m = F_d + K (x - x_r): with K = 0 the environment pushes back with F_d exactly",
      catalog::follows_task};
  Scalar mass = Scalar(1);              ///< M [kg]
  Scalar damping = Scalar(100);         ///< D [N s/m]
  Scalar stiffness = Scalar(1000);      ///< K [N/m]
  Vector2 force = Vector2::Zero();      ///< F_d [N]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(
            NRPLANAR_FIELD(mass, "kg", "virtual mass M of the compliant frame", catalog::positive()),
            NRPLANAR_FIELD(damping, "N s/m", "virtual damping D of the compliant frame", catalog::nonnegative()),
            NRPLANAR_FIELD(stiffness, "N/m", "virtual stiffness K pulling the frame back to the reference (0: none)",
                           catalog::nonnegative()),
            NRPLANAR_FIELD(force, "N", "force F_d the environment should apply to the tip at rest, e.g. 10 n to press "
                                       "on a surface of normal n with 10 N")),
        TaskGains<Scalar>::fields(), NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
};

/// \brief The admittance M edd + D ed + K e = F_m - F_d of the compliant frame x_c = x_r + e, and the tip made to
/// follow x_c in operational space (Khatib 1987): F = Lambda (xdd_c + Kv (xd_c - xd) + Kp (x_c - x) - Jd qd) - F_m,
/// tau = J^T F + h + B qd + g + N^T H xi.
///
/// With the measured force compensated, the closed loop is xdd = xdd_c + Kv (xd_c - xd) + Kp (x_c - x): the tip
/// converges to the compliant frame, whose response to the force is the admittance alone. The frame's offset and
/// its rate, z = (e, ed), are the controller's states: a dynamic run integrates them with the arm (set_states()
/// before each compute(), state_rates() after it), from z = 0. At rest, K e = F_m - F_d with x = x_c = x_r + e.
template <typename Scalar, int N = Eigen::Dynamic>
class AdmittanceControl {
 public:
  /// Its parameters: virtual mass, damping and stiffness, force set point, inner gains, null-space term.
  using Params = AdmittanceParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  /// A planar vector: a point, velocity or force in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// The number of its states: the offset e [m] and its rate ed [m/s] of the compliant frame.
  static constexpr int states = 4;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit AdmittanceControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)),
        inertia_(model.n()) {}

  /// Loads the states z = (e_x, e_y, ed_x, ed_y) [m, m/s] that the next compute() uses.
  void set_states(const Scalar* z) {
    e_ << z[0], z[1];
    ed_ << z[2], z[3];
  }
  /// dz/dt = (ed, edd) of the last compute() [m/s, m/s^2].
  void state_rates(Scalar* zdot) const {
    zdot[0] = ed_(0), zdot[1] = ed_(1), zdot[2] = edd_(0), zdot[3] = edd_(1);
  }

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s], the task reference (with the measured force)
  /// and the states set last; the states' rates for state_rates().
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);
    const Vector2 Fm = ref.measured_force;
    edd_ = (Fm - p_.force - p_.damping * ed_ - p_.stiffness * e_) / p_.mass;
    TaskReference<Scalar> c = ref;  // the compliant frame
    c.x += e_;
    c.xd += ed_;
    c.xdd += edd_;
    const detail::Matrix2<Scalar>& Lambda =
        inertia_.template factor<2>(model_, data_, q, data_.J, p_.singular_tolerance, Params::kind.title);
    const Vector2 F = Lambda * detail::task_acceleration(data_, qd, c, p_) - Fm;
    inertia_.torque(p_, model_, data_, q, qd, qd, data_.J, F, tau);  // h + B qd + g + J^T F + N^T H xi, O(n)
  }

  /// e_x = x_c - x_r along x of the last compute() [m] (a signal); offset_y() along y.
  Scalar offset_x() const { return e_(0); }
  /// e_y [m].
  Scalar offset_y() const { return e_(1); }
  /// What it reports after each call (catalog.hpp): the compliant frame's offset from the reference.
  static auto signals() {
    return std::make_tuple(NRPLANAR_SIGNAL(offset_x, "m", "x of the compliant frame's offset x_c - x_r"),
                           NRPLANAR_SIGNAL(offset_y, "m", "y of the compliant frame's offset x_c - x_r"));
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): kinematics at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  detail::TaskInertia<Scalar, N> inertia_;
  Vector2 e_ = Vector2::Zero(), ed_ = Vector2::Zero(), edd_ = Vector2::Zero();
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
