/// @file timing/redundant_path.hpp
/// Redundancy-aware timing: along a tip path x(s) the joint path is the minimum-norm closed-loop inverse kinematics
/// solution plus a smooth self-motion, and the self-motion is chosen to make the time-optimal motion fastest.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include <Eigen/Dense>
#include <unsupported/Eigen/AutoDiff>

#include "../control/common.hpp"
#include "time_optimal.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// \brief A tip path through points: the natural cubic spline in the cumulative chord length (the geometry of
/// SplinePathTask, paper Fig. 3), s from 0 to the total chord length [m].
/// \param points the path points [m] (dim 2 x m, m >= 2), consecutive points distinct
template <typename Scalar>
JointPath<Scalar, 2> spline_through(const Eigen::Matrix<Scalar, 2, Eigen::Dynamic>& points) {
  const long m = points.cols();
  if (m < 2) detail::fail("points", "a path needs at least 2 points, got " + std::to_string(m));
  Eigen::Matrix<Scalar, Eigen::Dynamic, 1> u(m);
  u(0) = Scalar(0);
  for (long k = 1; k < m; ++k) {
    u(k) = u(k - 1) + (points.col(k) - points.col(k - 1)).norm();
    if (!(u(k) > u(k - 1)))
      detail::fail("points", "points " + std::to_string(k - 1) + " and " + std::to_string(k) + " coincide");
  }
  return JointPath<Scalar, 2>(u, points.transpose(), SplineEnd::natural);
}

/// \brief Settings of the self-motion parameterisation and of its optimisation (a catalog kind).
struct NullSpaceOptions {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"null_space_path", "NullSpaceOptions",
                                      "A joint path along a tip path: minimum-norm inverse kinematics plus a self-motion "
                                      "z(s) of `basis` Bernstein polynomials per joint, optimised for the traversal time"};
  int basis = 6;             ///< Bernstein polynomials of degree basis-1 per joint: n basis parameters
  int waypoints = 2001;      ///< joint waypoints along s, integrated and projected onto the tip path
  double gain = 20.0;        ///< closed-loop gain K of the integration along s [1/unit of s]
  int iterations = 40;       ///< most quasi-Newton iterations of the optimisation
  double tolerance = 1e-6;   ///< relative decrease of the duration at which the optimisation stops

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(basis, "", "Bernstein polynomials per joint of the self-motion", catalog::between(1, 32)),
        NRPLANAR_FIELD(waypoints, "", "joint waypoints along the path", catalog::at_least(4)),
        NRPLANAR_FIELD(gain, "1/m", "closed-loop gain of the inverse kinematics along s", catalog::nonnegative()),
        NRPLANAR_FIELD(iterations, "", "most optimisation iterations", catalog::at_least(0)),
        NRPLANAR_FIELD(tolerance, "", "relative decrease of the duration that ends the optimisation",
                       catalog::positive()));
  }
};

/// \brief Joint paths q(s) that trace a tip path x(s): q' = J^+ (x' + K (x - p(q))) + (I - J^+ J) z(s), with the
/// self-motion velocity z(s) = sum_k B_k(sigma) p_k, B_k the Bernstein polynomials of degree basis-1 in
/// sigma = (s - s_0)/(s_end - s_0), p_k in R^n the parameters.
///
/// The ODE is integrated by the classical Runge-Kutta method on `waypoints` equal steps from q0 (first moved onto
/// x(s_0)); each waypoint is then projected onto the tip path by Newton steps q += J^+ (x(s_k) - p(q)) (min-norm:
/// the self-motion is kept), and the joint path is the not-a-knot spline through the waypoints. z = 0 gives the
/// minimum-norm path. Any Scalar (the duration's gradient is taken with AutoDiff through this construction); the tip
/// path and s are data, in double.
/// \note Siciliano, Sciavicco, Villani, Oriolo, Robotics, ch. 3.7 (closed-loop inverse kinematics, null space).
template <typename Scalar, int N = Eigen::Dynamic>
class NullSpacePath {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a vector of any length
  using Vector2 = Eigen::Matrix<Scalar, 2, 1>;  ///< a planar point or vector

  /// \param model the arm (n joints)
  /// \param tip   the tip path x(s) [m]
  /// \param q0    a configuration near the start of the path [rad] (dim n)
  /// \throws ParameterError for bad options, or naming s where the arm cannot follow the tip path.
  NullSpacePath(const Model<Scalar, N>& model, const JointPath<double, 2>& tip, const Vector& q0,
                const NullSpaceOptions& options = {})
      : model_(model), data_(model_), tip_(tip), opt_(options), q0_(q0) {
    catalog::check(opt_);
    detail::check_size("q0", q0.size(), model.n());
    if (model.n() < 3) detail::fail("model", "a self-motion needs at least 3 joints, got " + std::to_string(model.n()));
    project(tip_.s_begin(), q0_);
  }

  int parameters() const { return model_.n() * opt_.basis; }  ///< n basis
  const Vector& start() const { return q0_; }                 ///< q(s_0), on the tip path [rad]

  /// The joint path for the parameters p (dim n basis; p(k n + j): polynomial k, joint j) [rad per unit of s].
  JointPath<Scalar, N> joint_path(const VectorX& p) const {
    detail::check_size("p", p.size(), parameters());
    const long k = opt_.waypoints;
    const int n = model_.n();
    const double s0 = tip_.s_begin(), h = (tip_.s_end() - s0) / double(k - 1);
    VectorX s(k);
    Eigen::Matrix<Scalar, Eigen::Dynamic, N> Q(k, n);
    Vector q = q0_, k1(n), k2(n), k3(n), k4(n);
    s(0) = s0;
    Q.row(0) = q.transpose();
    for (long i = 1; i < k; ++i) {
      const double a = s0 + double(i - 1) * h, si = i + 1 == k ? tip_.s_end() : s0 + double(i) * h;
      try {
        rate(a, q, p, k1);
        rate(a + h / 2, Vector(q + Scalar(h / 2) * k1), p, k2);
        rate(a + h / 2, Vector(q + Scalar(h / 2) * k2), p, k3);
        rate(a + h, Vector(q + Scalar(h) * k3), p, k4);
        q += Scalar(h / 6) * (k1 + Scalar(2) * (k2 + k3) + k4);
        project(si, q, i);
      } catch (const SingularityError&) {
        project_failed(si, i);
      }
      s(i) = Scalar(si);
      Q.row(i) = q.transpose();
    }
    return JointPath<Scalar, N>(s, Q);
  }

  /// The largest distance between the tip of `path` and the tip path, on `per_interval` points per waypoint
  /// interval [m].
  double tip_error(const JointPath<Scalar, N>& path, int per_interval = 10) const {
    const long m = (path.waypoints() - 1) * per_interval;
    double worst = 0;
    Eigen::Vector2d x, dx, ddx;
    for (long i = 0; i <= m; ++i) {
      const double s = tip_.s_begin() + (tip_.s_end() - tip_.s_begin()) * double(i) / double(m);
      tip_.eval(s, x, dx, ddx);
      fast_kinematics(model_, data_, path(Scalar(s)), Vector::Zero(model_.n()));
      worst = std::max(worst, (Eigen::Vector2d(value_of(data_.x(0)), value_of(data_.x(1))) - x).norm());
    }
    return worst;
  }

 private:
  // q' at s: J^+ (x' + K e) + (I - J^+ J) z(s).
  void rate(double s, const Vector& q, const VectorX& p, Vector& out) const {
    const int n = model_.n();
    Eigen::Vector2d x, dx, ddx;
    tip_.eval(s, x, dx, ddx);
    fast_kinematics(model_, data_, q, Vector::Zero(n));
    const Eigen::Matrix<Scalar, N, 2> Jp = pinv();
    Vector z = Vector::Zero(n);
    const double sigma = (s - tip_.s_begin()) / (tip_.s_end() - tip_.s_begin());
    const int d = opt_.basis - 1;
    double binom = 1;
    for (int k = 0; k <= d; ++k) {  // Bernstein B_{k,d}(sigma) = C(d, k) sigma^k (1 - sigma)^(d - k)
      z += Scalar(binom * std::pow(sigma, k) * std::pow(1 - sigma, d - k)) * p.segment(k * n, n);
      binom = binom * (d - k) / (k + 1);
    }
    const Vector2 v = dx.cast<Scalar>() + Scalar(opt_.gain) * (x.cast<Scalar>() - data_.x);
    out = Jp * v + z - Jp * (data_.J * z);
  }

  // J^+ = J^T (J J^T)^{-1} at the configuration of the last fast_kinematics.
  Eigen::Matrix<Scalar, N, 2> pinv() const {
    const detail::Matrix2<Scalar> A = data_.J * data_.J.transpose();
    return data_.J.transpose() * detail::checked_inverse(A, 1e-6, "redundancy-aware timing");
  }

  // Newton steps q += J^+ (x(s) - p(q)) until the tip is on the path, and one more: with AutoDiff it carries the
  // implicit derivative of the projection (the map is linear in the task-space error there).
  void project(double s, Vector& q, long waypoint = 0) const {
    Eigen::Vector2d x, dx, ddx;
    tip_.eval(s, x, dx, ddx);
    int extra = 0;
    for (int it = 0; it < 50 && extra < 1; ++it) {
      fast_kinematics(model_, data_, q, Vector::Zero(model_.n()));
      const Vector2 e = x.cast<Scalar>() - data_.x;
      if (value_of(e.norm()) < 1e-14 * (1 + x.norm())) ++extra;
      q += pinv() * e;
    }
    if (extra == 0) project_failed(s, waypoint);
  }

  [[noreturn]] void project_failed(double s, long waypoint) const {
    detail::fail("tip", "the arm cannot follow the tip path at s = " + detail::num(s) +
                            " (waypoint " + std::to_string(waypoint) + ")" +
                            ": out of reach or through a singular configuration");
  }

  Model<Scalar, N> model_;
  mutable Data<Scalar, N> data_;
  JointPath<double, 2> tip_;
  NullSpaceOptions opt_;
  Vector q0_;
};

/// \brief The outcome of redundancy_aware_timing: the optimised joint path and the minimum-norm one, timed.
template <int N = Eigen::Dynamic>
struct RedundantTiming {
  double duration_min_norm = 0;  ///< time-optimal duration of the minimum-norm joint path [s]
  double duration = 0;           ///< that of the optimised joint path [s], never more than duration_min_norm
  Eigen::VectorXd parameters;    ///< the self-motion parameters (dim n basis)
  JointPath<double, N> path;                  ///< the optimised joint path
  JointPath<double, N> path_min_norm;         ///< the minimum-norm joint path
  TimeOptimalResult<double, N> result;           ///< the optimised path's time-optimal motion
  TimeOptimalResult<double, N> result_min_norm;  ///< the minimum-norm path's time-optimal motion
  double tip_error = 0;          ///< largest tip distance from the tip path along either joint path [m]
  int iterations = 0;            ///< quasi-Newton iterations taken
  int evaluations = 0;           ///< durations evaluated (with or without gradient)
};

namespace detail {
/// The forward-mode derivative type of the duration's gradient: up to 32 parameters, on the stack.
using DurationAD = Eigen::AutoDiffScalar<Eigen::Matrix<double, 32, 1>>;

/// The time-optimal duration of the joint path of the parameters p, and (with AD) its gradient: the derivative of
/// the whole construction, CLIK integration, spline and TOPP-RA's passes, at their active constraints (the
/// envelope theorem's chain through the grid). +inf where the path cannot be built or timed.
template <typename Scalar, int N>
Scalar duration_of(const Model<Scalar, N>& model, const NullSpacePath<Scalar, N>& paths,
                   const Eigen::Matrix<Scalar, Eigen::Dynamic, 1>& p, const PathLimits<Scalar>& limits,
                   const TimeOptimalOptions& options) {
  try {
    TimeOptimal<Scalar, N> solver(model, limits, options);
    return solver.solve(paths.joint_path(p)).duration;
  } catch (const ParameterError&) {  // InfeasiblePathError, or the tip path out of the arm's reach
    return Scalar(std::numeric_limits<double>::infinity());
  }
}
}  // namespace detail

/// \brief The fastest joint path along a tip path that a smooth self-motion gives: BFGS on the parameters of
/// NullSpacePath from z = 0 (minimum norm), with the exact gradient of the time-optimal duration by forward-mode
/// AutoDiff and a backtracking (Armijo) line search that accepts only decreases, so the result is never slower
/// than the minimum-norm path.
/// \param model   the arm (n >= 3 joints)
/// \param tip     the tip path x(s) [m]
/// \param q0      a configuration near the start [rad] (dim n)
/// \param limits  the limits of the motion
/// \param timing  the time-optimal grid and discretisation
/// \param options the self-motion basis and the optimisation (n basis <= 32)
template <int N>
RedundantTiming<N> redundancy_aware_timing(const Model<double, N>& model, const JointPath<double, 2>& tip,
                                           const Eigen::Matrix<double, N, 1>& q0, const PathLimits<double>& limits,
                                           const TimeOptimalOptions& timing = {}, const NullSpaceOptions& options = {}) {
  using AD = detail::DurationAD;
  using VectorX = Eigen::VectorXd;
  const NullSpacePath<double, N> paths(model, tip, q0, options);
  const int P = paths.parameters();
  if (P > AD::DerType::RowsAtCompileTime)
    detail::fail("basis", "n basis = " + std::to_string(P) + " parameters, at most 32 are supported");
  // the same construction in AutoDiff, every derivative vector of one fixed size
  const Model<AD, N> model_ad = model.template cast<AD>();
  const NullSpacePath<AD, N> paths_ad(model_ad, tip, paths.start().template cast<AD>(), options);
  PathLimits<AD> limits_ad{limits.qd_max.template cast<AD>(), limits.qdd_max.template cast<AD>(),
                           limits.tau_max.template cast<AD>()};
  RedundantTiming<N> out{0, 0, VectorX::Zero(P), paths.joint_path(VectorX::Zero(P)), paths.joint_path(VectorX::Zero(P)),
                         {}, {}, 0, 0, 0};
  const auto value = [&](const VectorX& p) {
    ++out.evaluations;
    return detail::duration_of(model, paths, p, limits, timing);
  };
  const auto gradient = [&](const VectorX& p, VectorX& g) {
    ++out.evaluations;
    Eigen::Matrix<AD, Eigen::Dynamic, 1> pa(P);
    for (int k = 0; k < P; ++k) pa(k) = AD(p(k), AD::DerType::Unit(k));
    const AD T = detail::duration_of(model_ad, paths_ad, pa, limits_ad, timing);
    g = T.derivatives().head(P);
    return T.value();
  };
  // the minimum-norm path outside the guard of duration_of: where it cannot be built or timed, say where
  out.result_min_norm = time_optimal(model, out.path_min_norm, limits, timing);
  VectorX p = VectorX::Zero(P), g(P), g_new(P);
  double T = value(p);  // the durations compared are all from the same (double) evaluation
  out.duration_min_norm = T;
  gradient(p, g);
  Eigen::MatrixXd Hinv = Eigen::MatrixXd::Identity(P, P);
  for (int it = 0; it < options.iterations; ++it) {
    VectorX d = -Hinv * g;
    if (g.dot(d) >= 0) {  // not a descent direction: restart from steepest descent
      Hinv.setIdentity();
      d = -g;
    }
    const double cap = 1.0 / std::max(1e-300, d.cwiseAbs().maxCoeff());  // first trial: |step| <= 1 rad per unit s
    double alpha = std::min(1.0, cap), T_new = T;
    bool accepted = false;
    for (int ls = 0; ls < 30; ++ls, alpha /= 2) {
      T_new = value(p + alpha * d);
      if (T_new <= T + 1e-4 * alpha * g.dot(d)) { accepted = true; break; }
    }
    out.iterations = it + 1;
    if (!accepted) break;
    const VectorX step = alpha * d;
    p += step;
    gradient(p, g_new);
    const VectorX y = g_new - g;
    const double sy = step.dot(y);
    if (sy > 1e-12 * step.norm() * y.norm()) {  // BFGS update of the inverse Hessian
      const VectorX Hy = Hinv * y;
      Hinv += ((sy + y.dot(Hy)) / (sy * sy)) * step * step.transpose() - (Hy * step.transpose() + step * Hy.transpose()) / sy;
    }
    g = g_new;
    const bool small = T - T_new <= options.tolerance * T;
    T = T_new;
    if (small) break;
  }
  out.duration = T;
  out.parameters = p;
  out.path = paths.joint_path(p);
  out.result = time_optimal(model, out.path, limits, timing);
  out.tip_error = std::max(paths.tip_error(out.path), paths.tip_error(out.path_min_norm));
  return out;
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
