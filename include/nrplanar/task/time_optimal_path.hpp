/// @file task/time_optimal_path.hpp
/// The fastest motion along a tip path through points under per-joint velocity, acceleration and torque limits, as
/// a task: the joint path from closed-loop inverse kinematics (minimum norm, or the redundancy-aware one), timed by
/// time_optimal, served as the reference of a TimedPath.
#pragma once

#include <nrplanar/abi.hpp>

#include <string>
#include <type_traits>
#include <vector>

#include "../catalog.hpp"
#include "../timing/redundant_path.hpp"
#include "../timing/timed_path.hpp"
#include "reference.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Parameters of TimeOptimalPathTask.
template <typename Scalar>
struct TimeOptimalPathParams {
  /// The path's points, one per column [m] (dim 2 x m).
  using Points = Eigen::Matrix<Scalar, 2, Eigen::Dynamic>;
  /// A joint vector (dim n), or empty.
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "time_optimal_path", "TimeOptimalPathTask",
      "The fastest rest-to-rest motion of the tip along the natural cubic spline through the points (the geometry "
      "of SplinePathTask) under |qd_i| <= qd_max_i, |qdd_i| <= qdd_max_i, |tau_i| <= tau_max_i: the minimum-norm "
      "closed-loop inverse kinematics joint path (or the redundancy-aware one) timed by reachability analysis "
      "(TOPP-RA); it needs the arm, which a simulation supplies."};
  Points points;                     ///< [m] (2 x m)
  std::vector<double> qd_max{1.0};   ///< [rad/s]: [] none, one number for every joint, or n
  std::vector<double> qdd_max;       ///< [rad/s^2]: as qd_max
  std::vector<double> tau_max;       ///< [N m]: as qd_max
  int grid = 500;                    ///< grid intervals of the time-optimal parameterisation
  bool redundant = false;            ///< true: the joint path the redundancy makes fastest
  Vector q0;                         ///< [rad] (dim n, or empty: the run's initial configuration)
  Scalar t0 = Scalar(0);             ///< [s]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(points, "m", "the path's points, at least two, consecutive ones distinct", catalog::any(),
                       catalog::required),
        NRPLANAR_FIELD(qd_max, "rad/s", "joint velocity limits: [] none, one for every joint, or one per joint",
                       catalog::positive()),
        NRPLANAR_FIELD(qdd_max, "rad/s^2", "joint acceleration limits, as qd_max", catalog::positive()),
        NRPLANAR_FIELD(tau_max, "N m", "joint torque limits (the full model, friction included), as qd_max",
                       catalog::positive()),
        NRPLANAR_FIELD(grid, "", "grid intervals of the time-optimal parameterisation", catalog::at_least(2)),
        NRPLANAR_FIELD(redundant, "", "time the joint path the redundancy makes fastest (a self-motion optimised "
                                      "for the duration) instead of the minimum-norm one"),
        NRPLANAR_FIELD(q0, "rad", "configuration the joint path starts from, moved onto the first point; absent: "
                                  "the run's initial configuration"),
        NRPLANAR_FIELD(t0, "s", "start time of the motion"));
  }

  /// Each limit has 0, 1 or n entries and one is given; consecutive points distinct. \throws ParameterError.
  void check(long n) const {
    const auto size_ok = [&](const std::vector<double>& v, const char* name) {
      if (v.size() > 1 && n >= 0 && long(v.size()) != n)
        detail::fail(name, "expected [] (no limit), one number for every joint or " + std::to_string(n) +
                               " (one per joint), got " + std::to_string(v.size()) + " numbers");
    };
    size_ok(qd_max, "qd_max");
    size_ok(qdd_max, "qdd_max");
    size_ok(tau_max, "tau_max");
    if (qd_max.empty() && qdd_max.empty() && tau_max.empty())
      detail::fail("qd_max",
                   "give at least one of qd_max, qdd_max, tau_max (without limits there is no fastest motion)");
    for (long k = 1; k < points.cols(); ++k)
      if (!(value_of((points.col(k) - points.col(k - 1)).norm()) > 0))
        throw ParameterError("points", "points[" + std::to_string(k) + "]: coincides with point " +
                                           std::to_string(k - 1), k);
    if (points.cols() == 1) detail::fail("points", "a path needs at least 2 points, got 1");
  }

  /// The limits for an arm of n joints, a single number repeated for every joint (PathLimits, dim n or empty).
  PathLimits<Scalar> limits(long n) const {
    const auto per_joint = [n](const std::vector<double>& v) {
      Vector out(v.empty() ? 0 : n);
      for (long j = 0; j < out.size(); ++j) out(j) = Scalar(v.size() == 1 ? v[0] : v[std::size_t(j)]);
      return out;
    };
    return {per_joint(qd_max), per_joint(qdd_max), per_joint(tau_max)};
  }
};

/// \brief The time-optimal motion along a tip path as a task: x_r(t), xd_r(t), xdd_r(t) of the tip, and the joint
/// reference q_r(t) it comes from.
///
/// Construction (O(grid n) plus the closed-loop inverse kinematics of NullSpacePath, once): the tip path x(s) is
/// spline_through(points), s its chord length [m]; the joint path q(s) is NullSpacePath's minimum-norm one from q0
/// (or the run's initial configuration), or with `redundant` the one of redundancy_aware_timing; time_optimal times
/// it from rest to rest and TimedPath serves the result, waiting at the start before t0 and at the end after
/// duration(). A call costs what TimedPath's does: O(log grid + log k + n), no allocation.
/// The points are data (taken in double); derivatives with respect to them are not carried.
template <typename Scalar>
class TimeOptimalPathTask {
 public:
  /// Its parameters: the points, the limits, the grid, the joint path's choice and start, the start time.
  using Params = TimeOptimalPathParams<Scalar>;
  using Vector = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a joint vector (dim n)
  /// Built from the arm as well as from its parameters: the bindings build it when a run supplies the arm.
  static constexpr bool needs_model = true;

  /// \param model   the arm (n >= 3 joints: the joint path is chosen in the self-motion of a redundant arm)
  /// \param params  the path, the limits and the grid
  /// \param q_start the configuration to start from when params.q0 is empty [rad] (dim n)
  /// \throws ParameterError naming the field that fails its check, s where the arm cannot follow the tip path
  ///         (field "tip"), or InfeasiblePathError naming the limit, the joint, s and the grid index where the
  ///         limits fail.
  TimeOptimalPathTask(const Model<Scalar>& model, const Params& params, const Vector& q_start = Vector())
      : p_((catalog::check(params, model.n()), params)), solution_(solve(model, p_, q_start)),
        timed_(model, solution_.path, solution_.result, p_.t0) {}

  /// The tip reference at time t [s] (TimedPath::operator()).
  void operator()(const Scalar& t, TaskReference<Scalar>& ref) const { timed_(t, ref); }

  Scalar duration() const { return timed_.duration(); }  ///< end time of the motion, t0 + the traversal time [s]
  const Params& params() const { return p_; }  ///< the parameters it was built with, as checked
  const JointPath<Scalar>& path() const { return solution_.path; }              ///< the joint path q(s) timed
  const TimeOptimalResult<Scalar>& result() const { return solution_.result; }  ///< its time-optimal motion
  const TimedPath<Scalar>& timed() const { return timed_; }  ///< the motion at any time, joint reference included

 private:
  struct Solution {
    JointPath<Scalar> path;
    TimeOptimalResult<Scalar> result;
  };

  static Solution solve(const Model<Scalar>& model, const Params& p, const Vector& q_start) {
    const long n = model.n();
    const Vector start = p.q0.size() ? p.q0 : q_start;
    if (start.size() != n)
      detail::fail("q0", "the joint path starts from q0 or the run's initial configuration: expected " +
                             std::to_string(n) + " entries, got " + std::to_string(start.size()));
    Eigen::Matrix<double, 2, Eigen::Dynamic> points(2, p.points.cols());
    for (long k = 0; k < points.cols(); ++k) points.col(k) << value_of(p.points(0, k)), value_of(p.points(1, k));
    const JointPath<double, 2> tip = spline_through(points);
    const PathLimits<Scalar> limits = p.limits(n);
    TimeOptimalOptions options;
    options.grid = p.grid;
    if (p.redundant) {
      if constexpr (std::is_same_v<Scalar, double>) {
        RedundantTiming<Eigen::Dynamic> r = redundancy_aware_timing(model, tip, start, limits, options);
        return {std::move(r.path), std::move(r.result)};
      } else {
        detail::fail("redundant", "the redundancy-aware joint path is computed in double only");
      }
    }
    const NullSpacePath<Scalar> paths(model, tip, start);
    JointPath<Scalar> path = paths.joint_path(Vector::Zero(paths.parameters()));
    TimeOptimalResult<Scalar> result = time_optimal(model, path, limits, options);
    return {std::move(path), std::move(result)};
  }

  Params p_;
  Solution solution_;
  TimedPath<Scalar> timed_;
};

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
