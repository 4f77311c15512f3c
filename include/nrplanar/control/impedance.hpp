/// @file control/impedance.hpp
/// Task-space impedance control: the tip behaves as a spring and a damper about the reference (Hogan 1985).
#pragma once

#include <nrplanar/abi.hpp>

#include "task_inertia.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of ImpedanceControl.
template <typename Scalar, int N = Eigen::Dynamic>
struct ImpedanceParams : NullSpace<Scalar, N>, SingularTolerance {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "impedance", "ImpedanceControl",
      "Task-space impedance control (Hogan): tau = J^T (K (x_r - x) + D (xd_r - xd)) + g(q) + N^T H xi, the tip a "
      "spring K and damper D about the reference; pressed on a surface at rest it holds the environment's force "
      "at F = -K (x_r - x) exactly, whatever the self-motion term",
      catalog::follows_task};
  Scalar stiffness = Scalar(1000);  ///< K [N/m]
  Scalar damping = Scalar(60);      ///< D [N s/m]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(NRPLANAR_FIELD(stiffness, "N/m", "target stiffness K of the tip, the same along x and y",
                                       catalog::nonnegative()),
                        NRPLANAR_FIELD(damping, "N s/m", "target damping D of the tip", catalog::nonnegative())),
        NullSpace<Scalar, N>::fields(), SingularTolerance::fields());
  }
};

/// \brief tau = J^T (K (x_r - x) + D (xd_r - xd)) + g(q) + N^T H xi (Hogan 1985), N^T the dynamically consistent
/// null-space projector (Khatib 1987).
///
/// Without inertia shaping: the arm's own inertia stays, so no model but g(q) is needed in the task; the
/// null-space term (self-motion damping, a criterion's gradient) needs H and Lambda. At rest with the environment
/// pushing the tip with F, J^T (F + K e) + N^T H xi = 0, and Jbar^T N^T = 0 gives F = -K e: the contact force is
/// set by the reference's offset into the surface.
template <typename Scalar, int N = Eigen::Dynamic>
class ImpedanceControl {
 public:
  /// Its parameters: tip stiffness and damping, null-space term, singular tolerance.
  using Params = ImpedanceParams<Scalar, N>;
  /// A joint-space vector (dim n).
  using Vector = Eigen::Matrix<Scalar, N, 1>;

  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit ImpedanceControl(const Model<Scalar, N>& model, const Params& params = {})
      : model_(model), data_(model_, Storage::linear), p_((catalog::check(params, model.n()), params)),
        inertia_(model.n()) {}

  /// Writes tau [N m] (dim n) for the state q [rad], qd [rad/s] and the task reference at time t [s].
  void compute(const Scalar& /*t*/, const Vector& q, const Vector& qd, const TaskReference<Scalar>& ref, Vector& tau) {
    fast_kinematics(model_, data_, q, qd);
    const Eigen::Matrix<Scalar, 2, 1> F = p_.stiffness * (ref.x - data_.x) + p_.damping * (ref.xd - data_.J * qd);
    if (p_.active())  // Lambda, for the null-space term only
      inertia_.template factor<2>(model_, data_, q, data_.J, p_.singular_tolerance, Params::kind.title);
    inertia_.torque(p_, model_, data_, q, qd, inertia_.zero(), data_.J, F, tau);  // g + J^T F + N^T H xi, O(n)
  }

  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }
  /// The workspace of the last compute(): tip kinematics at its q, qd (a linear Data).
  const Data<Scalar, N>& data() const { return data_; }

 private:
  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  Params p_;
  detail::TaskInertia<Scalar, N> inertia_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
