/// @file task/point.hpp
/// A fixed point: x_r = const, xd_r = xdd_r = 0 (regulation).
#pragma once

#include <nrplanar/abi.hpp>

#include "../catalog.hpp"
#include "target.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of PointTask.
template <typename Scalar>
struct PointParams : TaskTarget<Scalar> {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"point", "PointTask",
                                      "Hold the tip (or another point of the arm) at x (regulation)."};
  Eigen::Matrix<Scalar, 2, 1> x = catalog::unset<Eigen::Matrix<Scalar, 2, 1>>();  ///< [m]
  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::tuple_cat(std::make_tuple(NRPLANAR_FIELD(x, "m", "the point", catalog::any(), catalog::required)),
                          TaskTarget<Scalar>::fields());
  }
};

/// Holds the tip (or another point of the arm, see TaskTarget) at one point of the plane.
template <typename Scalar>
class PointTask {
 public:
  /// Its parameters: the point x and the target point.
  using Params = PointParams<Scalar>;
  /// A planar point or vector in the base frame (dim 2).
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;
  /// \throws ParameterError naming the parameter that fails its catalog check.
  explicit PointTask(const Params& params) : x_((catalog::check(params), params.x)), p_(params) {}

  /// \param t time [s] (the point does not move; an orientation part may)
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const {
    ref.x = x_;
    ref.xd.setZero();
    ref.xdd.setZero();
    p_.target(t, ref);
  }
  /// The point x_r it holds [m].
  const Vector2& point() const { return x_; }
  /// The parameters it was built with, as the constructor checked them.
  const Params& params() const { return p_; }

 private:
  Vector2 x_;
  Params p_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
