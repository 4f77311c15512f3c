/// @file task/line.hpp
/// A straight line from x0 to x1 with quintic timing: rest to rest, zero acceleration at both ends.
#pragma once

#include <nrplanar/abi.hpp>

#include "../catalog.hpp"
#include "target.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of LineTask.
template <typename Scalar>
struct LineParams : TaskTarget<Scalar> {
  /// A planar point or vector in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "line", "LineTask",
      "A straight line from x0 to x1 in T seconds from t0, quintic timing: rest to rest with zero acceleration at "
      "both ends."};
  Vector2 x0 = catalog::unset<Vector2>();  ///< [m]
  Vector2 x1 = catalog::unset<Vector2>();  ///< [m]
  Scalar T = Scalar(1);          ///< [s]
  Scalar t0 = Scalar(0);         ///< [s]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(
        std::make_tuple(NRPLANAR_FIELD(x0, "m",
                                       "start point (a run file may leave it out: the task's point at the initial "
                                       "configuration)",
                                       catalog::any(), catalog::required | catalog::from_tip),
                        NRPLANAR_FIELD(x1, "m", "end point", catalog::any(), catalog::required),
                        NRPLANAR_FIELD(T, "s", "duration of the motion", catalog::positive()),
                        NRPLANAR_FIELD(t0, "s", "start time of the motion (the point rests at x0 before)")),
        TaskTarget<Scalar>::fields());
  }
};

/// x_r(t) = x0 + s((t - t0)/T) (x1 - x0) with the quintic blend s; x0 before t0, x1 after t0 + T.
template <typename Scalar>
class LineTask {
 public:
  /// Its parameters: end points, duration and start time, and the target point.
  using Params = LineParams<Scalar>;
  /// A planar point or vector in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit LineTask(const Params& params) : p_((catalog::check(params), params)) {}

  /// Writes the reference at time t [s] into ref: x, xd, xdd of the point, and the orientation part if any.
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    Scalar s, sd, sdd;
    const bool moving = detail::quintic_move(t, p_.t0, p_.T, s, sd, sdd);
    const Vector2 d = p_.x1 - p_.x0;
    ref.x = p_.x0 + s * d;
    if (moving) {
      ref.xd = (sd / p_.T) * d;
      ref.xdd = (sdd / (p_.T * p_.T)) * d;
    } else {
      ref.xd.setZero();
      ref.xdd.setZero();
    }
    p_.target(t, ref);
  }
  /// End time of the motion [s].
  Scalar duration() const { return p_.t0 + p_.T; }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }

 private:
  Params p_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
