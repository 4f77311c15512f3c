/// @file timing/path_limits.hpp
/// The per-joint limits that bound a motion along a path: velocity, acceleration and torque (a catalog kind).
#pragma once

#include <nrplanar/abi.hpp>

#include <tuple>

#include <Eigen/Dense>

#include "../catalog.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief Symmetric per-joint limits |qd_i| <= qd_max_i, |qdd_i| <= qdd_max_i, |tau_i| <= tau_max_i; an empty vector
/// means no limit of that kind.
///
/// Torque is the full model's tau = H qdd + h + B qd + g (paper eq. 7). Checked by catalog::check(limits, n):
/// each given vector has n entries, all finite and > 0.
template <typename Scalar>
struct PathLimits {
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a vector of any length
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"path_limits", "PathLimits",
                                      "Per-joint limits of a motion along a path: |qd_i| <= qd_max_i, "
                                      "|qdd_i| <= qdd_max_i, |tau_i| <= tau_max_i; a limit left out does not apply"};
  Vector qd_max;   ///< joint velocity limits [rad/s] (dim n, or empty)
  Vector qdd_max;  ///< joint acceleration limits [rad/s^2] (dim n, or empty)
  Vector tau_max;  ///< joint torque limits [N m] (dim n, or empty)

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(qd_max, "rad/s", "joint velocity limits, one per joint", catalog::positive()),
        NRPLANAR_FIELD(qdd_max, "rad/s^2", "joint acceleration limits, one per joint", catalog::positive()),
        NRPLANAR_FIELD(tau_max, "N m", "joint torque limits, one per joint", catalog::positive()));
  }
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
