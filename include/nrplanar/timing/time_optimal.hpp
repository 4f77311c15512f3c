/// @file timing/time_optimal.hpp
/// Time-optimal path parameterisation by reachability analysis (TOPP-RA, Pham & Pham 2018): the fastest s_dot(s)
/// along a joint path q(s) under joint velocity, acceleration and torque limits, torque through the arm's model.
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <limits>
#include <string>
#include <tuple>

#include <Eigen/Dense>

#include "../rnea.hpp"
#include "joint_path.hpp"
#include "path_limits.hpp"
#include "stage_lp.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {

/// Where the constraints of stage i (s_i to s_{i+1}, constant s_ddot) are enforced.
enum class Discretization {
  collocation,    ///< at s_i only (TOPP-RA's collocation scheme)
  interpolation,  ///< at s_i and at s_{i+1} with the interval's s_ddot (first-order hold; between grid points the
                  ///< constraints then deviate by O(delta^2) instead of O(delta))
};

/// \brief Settings of time_optimal (a catalog kind).
struct TimeOptimalOptions {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"time_optimal", "TimeOptimalOptions",
                                      "Time-optimal parameterisation of a joint path by reachability analysis: "
                                      "grid, discretisation, path velocity at both ends"};
  int grid = 1000;  ///< number of grid intervals: the grid points are s_0 + i (s_end - s_0)/grid, i = 0..grid
  Discretization discretization = Discretization::interpolation;  ///< how the constraints hold between grid points
  double sd_start = 0.0;  ///< path velocity at the start [unit of s / s]
  double sd_end = 0.0;    ///< path velocity at the end [unit of s / s]
  int friction_iterations = 30;       ///< most re-linearisations of the viscous friction term (see TimeOptimal)
  double friction_tolerance = 1e-10;  ///< relative change of s_dot at which the re-linearisation stops

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(grid, "", "number of grid intervals along the path", catalog::at_least(2)),
        NRPLANAR_FIELD(discretization, "", "where each stage's constraints hold", catalog::any(), catalog::none,
                       "collocation|interpolation"),
        NRPLANAR_FIELD(sd_start, "1/s", "path velocity at the start", catalog::nonnegative()),
        NRPLANAR_FIELD(sd_end, "1/s", "path velocity at the end", catalog::nonnegative()),
        NRPLANAR_FIELD(friction_iterations, "", "most re-linearisations of the friction torque", catalog::at_least(1)),
        NRPLANAR_FIELD(friction_tolerance, "", "relative change of s_dot that ends them", catalog::positive()));
  }
};

/// \brief A request that the limits cannot meet: the path cannot be traversed, or the arm cannot be held against
/// gravity, somewhere along the path. A ParameterError (std::invalid_argument) whose field() is the limit at fault
/// ("tau_max", "qdd_max", "qd_max", or "path") and index() the joint (-1 when no single joint is to blame).
class InfeasiblePathError : public ParameterError {
 public:
  /// \param field the limit at fault, message the whole message, joint (-1: none), s and grid_index where
  InfeasiblePathError(const std::string& field, const std::string& message, long joint, double s, long grid_index)
      : ParameterError(field, message, joint), s_(s), grid_index_(grid_index) {}
  double s() const { return s_; }                   ///< the path parameter where it fails
  long grid_index() const { return grid_index_; }   ///< the grid point where it fails

 private:
  double s_;
  long grid_index_;
};

/// \brief The time-optimal motion along a path, sampled at the grid points s_i, i = 0..grid (rows of the matrices).
///
/// Between grid points s_ddot is constant (TOPP-RA's model): s_dot^2 is linear in s and t_{i+1} - t_i =
/// 2 (s_{i+1} - s_i)/(s_dot_i + s_dot_{i+1}) exactly. Row i holds the state at s_i with the s_ddot of interval i
/// (the last row: of the last interval).
template <typename Scalar, int N = Eigen::Dynamic>
struct TimeOptimalResult {
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a vector of any length
  using Samples = Eigen::Matrix<Scalar, Eigen::Dynamic, N>;  ///< one row per grid point, one column per joint
  Scalar duration = Scalar(0);  ///< traversal time t_grid [s]
  VectorX s;                    ///< grid points [unit of s] (dim grid+1)
  VectorX t;                    ///< time at each grid point [s] (dim grid+1)
  VectorX sd;                   ///< the chosen profile s_dot(s_i) [1/s] (dim grid+1)
  VectorX sdd;                  ///< s_ddot on interval i [1/s^2] (dim grid+1)
  VectorX mvc;                  ///< maximum velocity curve: the largest s_dot that some s_ddot admits at s_i under
                                ///< the limits there (+inf where none bounds it) [1/s] (dim grid+1)
  VectorX controllable_lo;      ///< the controllable sets: from s_dot in [lo, hi] at s_i the end can still be
  VectorX controllable_hi;      ///< reached within the limits [1/s] (dim grid+1 each)
  Samples q;                    ///< joint angles [rad] (dim (grid+1) x n)
  Samples qd;                   ///< joint velocities [rad/s] (dim (grid+1) x n)
  Samples qdd;                  ///< joint accelerations [rad/s^2] (dim (grid+1) x n)
  Samples tau;                  ///< joint torques [N m] (dim (grid+1) x n)
  int friction_iterations = 0;  ///< linearisations of the friction torque solved (0 without friction)
};

/// \brief TOPP-RA for one arm, one set of limits and one grid size: set up once, then solve() for any path without
/// allocating.
///
/// Along q(s): qd = q' s_dot, qdd = q' s_ddot + q'' s_dot^2 and tau = a(s) s_ddot + b(s) s_dot^2 + c(s) + f(s) s_dot
/// with a = H q', b = H q'' + C(q, q') q', c = g(q) and f = B q' (viscous friction), from three Newton-Euler passes
/// per grid point (a = rnea(q, 0, q') - g, b = rnea(q, q', q'') - g without friction, c = rnea(q, 0, 0)).
/// In (u, x) = (s_ddot, s_dot^2) every limit but friction is linear: a backward pass computes the controllable set
/// K_i of every grid point (the x from which some admissible u leads into K_{i+1}, x_{i+1} = x_i + 2 delta u), then a
/// forward pass takes the largest admissible u at each point (Pham & Pham 2018, Algorithm 1; each stage a
/// two-variable LP solved exactly by detail::StageLp).
///
/// Friction: f sqrt(x) is concave in x, so |tau| <= tau_max is not a convex set on one side. Each side is replaced
/// by a linear inner approximation, so that every profile found is feasible for the true constraint: where f sqrt(x)
/// must be bounded from above, by the tangent of sqrt at a point x^ (above sqrt everywhere, exact at x^); from
/// below, by the chords of sqrt through 0, x^ and 4 x^ and the level 2 sqrt(x^) beyond (below sqrt everywhere, exact
/// at x^). The first x^ is the profile without friction, then each solution is the next x^ (at least 1e-12 of its
/// largest value, so the tangent stays finite: at rest the bound is then off by 5e-7 f sqrt(x_max)). The previous
/// profile satisfies the new approximation (exact at x^), so the profiles never get slower; the iteration stops when
/// s_dot changes by less than friction_tolerance times its largest value.
///
/// At a start or end at rest the torque limits must hold the arm against gravity (|g(q)| <= tau_max), where it
/// waits before and after the motion.
///
/// \note Pham, H. and Pham, Q.-C., A new approach to time-optimal path parameterization based on reachability
///       analysis, IEEE Trans. Robotics 34(3), 2018. Time between grid points from constant s_ddot (their eq. 14).
template <typename Scalar, int N = Eigen::Dynamic>
class TimeOptimal {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;  ///< (dim n)
  using VectorX = Eigen::Matrix<Scalar, Eigen::Dynamic, 1>;  ///< a vector of any length
  using MatrixX = Eigen::Matrix<Scalar, Eigen::Dynamic, Eigen::Dynamic>;  ///< a matrix of any size
  using Columns = Eigen::Matrix<Scalar, N, Eigen::Dynamic>;  ///< one column per grid point (dim n x (grid+1))
  using Result = TimeOptimalResult<Scalar, N>;               ///< what a solve returns

  /// \param model   the arm (n joints)
  /// \param limits  the limits, each empty or of n entries (catalog-checked)
  /// \param options grid and discretisation (catalog-checked)
  /// \throws ParameterError naming the bad field.
  TimeOptimal(const Model<Scalar, N>& model, const PathLimits<Scalar>& limits, const TimeOptimalOptions& options = {})
      : model_(model), data_(model_), limits_(limits), opt_(options) {
    catalog::check(limits_, model.n());
    catalog::check(opt_);
    const int n = model.n();
    const long G = opt_.grid + 1;
    if (limits_.qd_max.size() == 0 && limits_.qdd_max.size() == 0 && limits_.tau_max.size() == 0)
      detail::fail("limits", "give at least one of qd_max, qdd_max, tau_max");
    const int samples = opt_.discretization == Discretization::interpolation ? 2 : 1;
    cap_int_ = samples * (limits_.qdd_max.size() + limits_.tau_max.size());
    cap_one_ = model.friction() != Friction::none ? samples * 3 * limits_.tau_max.size() : 0;
    for (Columns* m : {&Q_, &dQ_, &ddQ_, &A_, &B_, &C_, &F_}) m->resize(n, G);  // written before read
    for (MatrixX* m : {&ic_, &iw_, &iq_}) m->resize(cap_int_, G);
    for (MatrixX* m : {&up_p_, &up_q_, &lo_p_, &lo_q_}) m->resize(cap_one_, G);
    int_label_.resize(cap_int_, G);
    up_label_.resize(cap_one_, G);
    lo_label_.resize(cap_one_, G);
    for (auto* v : {&n_int_, &n_up_, &n_lo_, &n_int_c_, &n_up_c_, &n_lo_c_}) v->setZero(G);
    for (VectorX* v : {&S_, &xlo_, &xhi_, &xhi_c_, &p_scale_, &q_scale_, &kl_, &ku_, &x_, &u_, &xhat_, &x_prev_})
      v->setZero(G);
    q_.setZero(n);
    dq_.setZero(n);
    ddq_.setZero(n);
    zero_.setZero(n);
    tmp_.setZero(n);
    auto& r = result_;
    for (VectorX* v : {&r.s, &r.t, &r.sd, &r.sdd, &r.mvc, &r.controllable_lo, &r.controllable_hi}) v->resize(G);
    for (auto* m : {&r.q, &r.qd, &r.qdd, &r.tau}) m->resize(G, n);
  }

  /// \brief The time-optimal parameterisation of `path` (n coordinates, s from path.s_begin() to path.s_end()).
  /// \return the result, also kept in result(); allocation-free.
  /// \throws InfeasiblePathError naming s and the grid index where the limits fail.
  const Result& solve(const JointPath<Scalar, N>& path) {
    detail::check_size("path", path.n(), model_.n());
    const long G = opt_.grid + 1;
    delta_ = (path.s_end() - path.s_begin()) / Scalar(opt_.grid);
    for (long i = 0; i < G; ++i) coefficients(path, i);
    has_friction_ = limits_.tau_max.size() > 0 && model_.friction() != Friction::none && F_.cwiseAbs().maxCoeff() > 0;
    use_friction_ = false;
    solve_linear();
    result_.friction_iterations = 0;
    if (has_friction_) {
      use_friction_ = true;
      for (int k = 1; k <= opt_.friction_iterations; ++k) {
        x_prev_ = x_;
        const Scalar floor = Scalar(1e-12) * (x_.maxCoeff() > Scalar(0) ? x_.maxCoeff() : Scalar(1));
        for (long i = 0; i < G; ++i) xhat_(i) = x_(i) > floor ? x_(i) : floor;
        solve_linear();
        result_.friction_iterations = k;
        Scalar change(0), top(0);
        for (long i = 0; i < G; ++i) {
          using std::abs;
          const Scalar d = abs(root(x_(i)) - root(x_prev_(i)));
          if (d > change) change = d;
          if (root(x_(i)) > top) top = root(x_(i));
        }
        if (k > 1 && change <= Scalar(opt_.friction_tolerance) * top) break;
      }
    }
    fill_result();
    return result_;
  }

  const Result& result() const& { return result_; }  ///< the last solve's result
  Result result() && { return std::move(result_); }   ///< the same, moved out of a solver that is done
  const PathLimits<Scalar>& limits() const { return limits_; }  ///< the limits it was built with
  const TimeOptimalOptions& options() const { return opt_; }    ///< the options it was built with

 private:
  enum Kind { torque = 0, acceleration = 1 };  // line labels: kind * n + joint

  static Scalar inf() { return Scalar(std::numeric_limits<double>::infinity()); }
  static Scalar root(const Scalar& x) {  // sqrt with a finite derivative at 0 (AutoDiff)
    using std::sqrt;
    return x > Scalar(0) ? Scalar(sqrt(x)) : Scalar(0);
  }

  // a, b, c, f and the path at grid point i.
  void coefficients(const JointPath<Scalar, N>& path, long i) {
    S_(i) = path.s_begin() + Scalar(i) * delta_;
    if (i == opt_.grid) S_(i) = path.s_end();
    path.eval(S_(i), q_, dq_, ddq_);
    Q_.col(i) = q_;
    dQ_.col(i) = dq_;
    ddQ_.col(i) = ddq_;
    detail::update_joint_sincos(data_, q_);
    detail::rnea_passes(model_, data_, zero_, zero_, tmp_);  // c = g(q)
    C_.col(i) = tmp_;
    detail::rnea_passes(model_, data_, zero_, dq_, tmp_);  // H q' + g
    A_.col(i) = tmp_ - C_.col(i);
    detail::rnea_passes(model_, data_, dq_, ddq_, tmp_);  // H q'' + C(q, q') q' + g
    B_.col(i) = tmp_ - C_.col(i);
    tmp_.setZero();
    detail::add_friction(model_, dq_, tmp_);  // B q'
    F_.col(i) = tmp_;
  }

  // A symmetric limit |A u + B x_e + C| <= l of stage i, sampled at x_e = x + kappa u.
  void add_interval(long i, Scalar A, const Scalar& B, const Scalar& C, const Scalar& l, const Scalar& kappa,
                    int label) {
    using std::abs;
    A += kappa * B;
    if (A == Scalar(0)) {  // |B x + C| <= l: bounds on x
      add(i, Scalar(0), B, l - C, Scalar(0), label);
      add(i, Scalar(0), -B, l + C, Scalar(0), label);
      return;
    }
    const long k = n_int_(i)++;
    const Scalar r = Scalar(1) / A;
    ic_(k, i) = -C * r;
    iw_(k, i) = l * abs(r);
    iq_(k, i) = -B * r;
    int_label_(k, i) = label;
  }

  // The limits |A_j u + B_j x_e + C_j| <= l_j of all joints at once (vectorised when no A_j + kappa B_j is zero).
  template <typename DA, typename DB, typename DC>
  void add_intervals(long i, const DA& A, const DB& B, const DC& C, const VectorX& l, const Scalar& kappa,
                     int label) {
    const int n = model_.n();
    tmp_ = A + kappa * B;
    if ((tmp_.array() == Scalar(0)).any()) {
      for (int j = 0; j < n; ++j) add_interval(i, A(j), B(j), C(j), l(j), kappa, label + j);
      return;
    }
    const long k = n_int_(i);
    tmp_ = tmp_.cwiseInverse();
    ic_.col(i).segment(k, n) = -C.cwiseProduct(tmp_);
    iw_.col(i).segment(k, n) = l.cwiseProduct(tmp_.cwiseAbs());
    iq_.col(i).segment(k, n) = -B.cwiseProduct(tmp_);
    int_label_.col(i).segment(k, n) = Eigen::VectorXi::LinSpaced(n, label, label + n - 1);
    n_int_(i) += n;
  }

  // One half-plane A u + B x_e <= C of stage i, x_e = x + kappa u.
  void add(long i, Scalar A, const Scalar& B, const Scalar& C, const Scalar& kappa, int label) {
    A += kappa * B;
    if (A > Scalar(0)) {
      const long k = n_up_(i)++;
      up_p_(k, i) = C / A;
      up_q_(k, i) = -B / A;
      up_label_(k, i) = label;
      scale(i, up_p_(k, i), up_q_(k, i));
    } else if (A < Scalar(0)) {
      const long k = n_lo_(i)++;
      lo_p_(k, i) = C / A;
      lo_q_(k, i) = -B / A;
      lo_label_(k, i) = label;
      scale(i, lo_p_(k, i), lo_q_(k, i));
    } else if (B > Scalar(0)) {
      if (C / B < xhi_(i)) xhi_(i) = C / B;
    } else if (B < Scalar(0)) {
      if (C / B > xlo_(i)) xlo_(i) = C / B;
    } else if (C < Scalar(0)) {
      xlo_(i) = inf();  // 0 <= C < 0: the stage admits nothing
    }
  }

  void scale(long i, const Scalar& p, const Scalar& q) {
    using std::abs;
    if (abs(p) > p_scale_(i)) p_scale_(i) = abs(p);
    if (abs(q) > q_scale_(i)) q_scale_(i) = abs(q);
  }

  // The torque limit of joint j sampled at grid point g, friction linearised at xhat(g) when it is on.
  void add_torque(long i, long g, int j, const Scalar& kappa) {
    const Scalar tmax = limits_.tau_max(j), a = A_(j, g), b = B_(j, g), c = C_(j, g), f = F_(j, g);
    const int label = torque * model_.n() + j;
    if (!use_friction_ || f == Scalar(0)) return add_interval(i, a, b, c, tmax, kappa, label);
    using std::sqrt;
    const Scalar r = sqrt(xhat_(g));
    // sqrt(x) <= r/2 + x/(2r) (tangent at x^ = r^2); sqrt(x) >= min(x/r, 2r/3 + x/(3r), 2r) (chords, then level).
    const Scalar t0 = r / Scalar(2), t1 = Scalar(1) / (Scalar(2) * r);
    const Scalar l0[3] = {Scalar(0), Scalar(2) * r / Scalar(3), Scalar(2) * r};
    const Scalar l1[3] = {Scalar(1) / r, Scalar(1) / (Scalar(3) * r), Scalar(0)};
    if (f > Scalar(0)) {  // upper side: f sqrt(x) from above by the tangent; lower side: from below by the chords
      add(i, a, b + f * t1, tmax - c - f * t0, kappa, label);
      for (int k = 0; k < 3; ++k) add(i, -a, -(b + f * l1[k]), tmax + c + f * l0[k], kappa, label);
    } else {  // f < 0: the chords bound f sqrt(x) from above, the tangent from below
      for (int k = 0; k < 3; ++k) add(i, a, b + f * l1[k], tmax - c - f * l0[k], kappa, label);
      add(i, -a, -(b + f * t1), tmax + c + f * t0, kappa, label);
    }
  }

  // Every half-plane of stage i: its limits at s_i, and with interpolation also at s_{i+1} with x + 2 delta u.
  void build_stage(long i) {
    const int n = model_.n();
    n_int_(i) = n_up_(i) = n_lo_(i) = 0;
    xlo_(i) = p_scale_(i) = q_scale_(i) = Scalar(0);
    xhi_(i) = inf();
    for (int j = 0; j < limits_.qd_max.size(); ++j)  // |q'_j| sqrt(x) <= qd_max_j
      if (dQ_(j, i) != Scalar(0)) {
        const Scalar v = limits_.qd_max(j) / dQ_(j, i), bound = v * v;
        if (bound < xhi_(i)) xhi_(i) = bound;
      }
    const bool two = opt_.discretization == Discretization::interpolation && i < opt_.grid;
    for (int sample = 0; sample < (two ? 2 : 1); ++sample) {
      const long g = i + sample;
      const Scalar kappa = sample ? Scalar(2) * delta_ : Scalar(0);
      if (limits_.qdd_max.size() > 0)  // |q'_j u + q''_j x| <= qdd_max_j
        add_intervals(i, dQ_.col(g), ddQ_.col(g), zero_, limits_.qdd_max, kappa, acceleration * n);
      if (limits_.tau_max.size() > 0 && !use_friction_)  // |a_j u + b_j x + c_j| <= tau_max_j
        add_intervals(i, A_.col(g), B_.col(g), C_.col(g), limits_.tau_max, kappa, torque * n);
      else
        for (int j = 0; j < limits_.tau_max.size(); ++j) add_torque(i, g, j, kappa);
      if (sample == 0) {
        n_int_c_(i) = n_int_(i);
        n_up_c_(i) = n_up_(i);
        n_lo_c_(i) = n_lo_(i);
        xhi_c_(i) = xhi_(i);
      }
    }
    const long m = n_int_(i);
    if (m > 0) {
      scale(i, (ic_.col(i).head(m).cwiseAbs() + iw_.col(i).head(m)).maxCoeff(), iq_.col(i).head(m).cwiseAbs().maxCoeff());
    }
  }

  detail::StageLp<Scalar> stage(long i, bool collocation_only = false) const {
    detail::StageLp<Scalar> lp;
    lp.c = ic_.col(i).data();
    lp.w = iw_.col(i).data();
    lp.q = iq_.col(i).data();
    lp.up_p = up_p_.col(i).data();
    lp.up_q = up_q_.col(i).data();
    lp.lo_p = lo_p_.col(i).data();
    lp.lo_q = lo_q_.col(i).data();
    lp.n_int = collocation_only ? n_int_c_(i) : n_int_(i);
    lp.n_up = collocation_only ? n_up_c_(i) : n_up_(i);
    lp.n_lo = collocation_only ? n_lo_c_(i) : n_lo_(i);
    lp.x_min = xlo_(i);
    lp.x_max = collocation_only ? xhi_c_(i) : xhi_(i);
    lp.p_scale = p_scale_(i);
    lp.q_scale = q_scale_(i);
    return lp;
  }

  // The backward pass (controllable sets, and the maximum velocity curve while the stage is at hand) and the
  // forward pass (greedy profile) on the current half-planes.
  void solve_linear() {
    using Status = typename detail::StageLp<Scalar>::Status;
    using Line = typename detail::StageLp<Scalar>::Line;
    const long last = opt_.grid;
    const Scalar x_end = Scalar(opt_.sd_end * opt_.sd_end), x_start = Scalar(opt_.sd_start * opt_.sd_start);
    build_stage(last);
    if (!stage(last).admits(x_end) || (x_end == Scalar(0) && !holds(last))) fail_endpoint(last, x_end, "end");
    kl_(last) = ku_(last) = x_end;
    mvc(last);
    Line up, lo, up_min, lo_min;  // the active pair of the last stage: the guess for this one
    for (long i = last - 1; i >= 0; --i) {
      build_stage(i);
      mvc(i);
      auto lp = stage(i);
      lp.set_next(kl_(i + 1), ku_(i + 1), delta_);
      Scalar hi, lo_x;
      const Status sh = lp.max_x(hi, up, lo);
      if (sh == Status::infeasible) fail_stage(i, up, lo);
      if (lp.min_x(lo_x, up_min, lo_min) != Status::ok) fail_stage(i, up_min, lo_min);
      kl_(i) = lo_x;
      ku_(i) = sh == Status::unbounded ? inf() : hi;
    }
    if (x_start < kl_(0) * Scalar(1 - 1e-12) || x_start > ku_(0) * Scalar(1 + 1e-12) + Scalar(1e-300) ||
        (x_start == Scalar(0) && !holds(0)))
      fail_endpoint(0, x_start, "start");
    x_(0) = x_start;
    for (long i = 0; i < last; ++i) {
      auto lp = stage(i);
      lp.set_next(kl_(i + 1), ku_(i + 1), delta_);
      Scalar u, L;
      lp.bounds(x_(i), u, L);
      if (u < L) u = L;  // rounding only: x_i is in K_i
      Scalar x1 = x_(i) + Scalar(2) * delta_ * u;
      if (x1 > ku_(i + 1)) x1 = ku_(i + 1);
      if (x1 < Scalar(0)) x1 = Scalar(0);
      x_(i + 1) = x1;
      u_(i) = (x1 - x_(i)) / (Scalar(2) * delta_);
    }
    u_(last) = u_(last - 1);
  }

  // At rest at grid point i the torque limits hold the arm against gravity.
  bool holds(long i) const {
    Scalar excess;
    return gravity_joint(i, excess) < 0;
  }

  // The maximum velocity curve at grid point i: the largest x that the limits at s_i admit with some u.
  void mvc(long i) {
    using Status = typename detail::StageLp<Scalar>::Status;
    Scalar m;
    const auto status = stage(i, true).max_x(m, mvc_up_, mvc_lo_);
    result_.mvc(i) = status == Status::unbounded ? inf() : status == Status::ok ? root(m) : Scalar(0);
  }

  void fill_result() {
    const long G = opt_.grid + 1;
    auto& r = result_;
    r.s = S_;
    r.t(0) = Scalar(0);
    for (long i = 0; i < G; ++i) {
      r.sd(i) = root(x_(i));
      r.sdd(i) = u_(i);
      r.controllable_lo(i) = root(kl_(i));
      r.controllable_hi(i) = root(ku_(i));
    }
    for (long i = 0; i + 1 < G; ++i) {
      const Scalar v = r.sd(i) + r.sd(i + 1);
      if (!(v > Scalar(0)))
        fail("path", "the limits bring the arm to rest inside the path", -1, i);
      r.t(i + 1) = r.t(i) + Scalar(2) * (S_(i + 1) - S_(i)) / v;
    }
    r.duration = r.t(G - 1);
    for (long i = 0; i < G; ++i) {
      r.q.row(i) = Q_.col(i).transpose();
      r.qd.row(i) = (dQ_.col(i) * r.sd(i)).transpose();
      r.qdd.row(i) = (dQ_.col(i) * u_(i) + ddQ_.col(i) * x_(i)).transpose();
      r.tau.row(i) = (A_.col(i) * u_(i) + B_.col(i) * x_(i) + C_.col(i) + F_.col(i) * r.sd(i)).transpose();
    }
  }

  // ---- messages -------------------------------------------------------------------------------------------------

  std::string where(long i) const {
    return "s = " + detail::num(value_of(S_(i))) + " (grid index " + std::to_string(i) + " of " +
           std::to_string(opt_.grid) + ")";
  }

  std::string label_text(int label) const {
    if (label < 0) return "the next grid point's admissible range";
    static const char* kinds[] = {"torque limit", "acceleration limit"};
    return std::string("the ") + kinds[label / model_.n()] + " of joint " + std::to_string(label % model_.n());
  }

  [[noreturn]] void fail(const std::string& field, const std::string& what, long joint, long i) const {
    throw InfeasiblePathError(field, "time_optimal: " + what + " at " + where(i), joint, value_of(S_(i)), i);
  }

  // The joint whose torque limit cannot hold the arm against gravity at grid point i, or -1.
  long gravity_joint(long i, Scalar& excess) const {
    long worst = -1;
    excess = Scalar(0);
    for (int j = 0; j < limits_.tau_max.size(); ++j) {
      using std::abs;
      const Scalar e = abs(C_(j, i)) - limits_.tau_max(j);
      if (e > excess) { excess = e; worst = j; }
    }
    return worst;
  }

  [[noreturn]] void fail_gravity(long i, long j, const std::string& lead) const {
    using std::abs;
    fail("tau_max", lead + ": joint " + std::to_string(j) + " cannot hold the arm against gravity (|g_" +
                        std::to_string(j) + "| = " + detail::num(value_of(abs(C_(j, i)))) + " N m > tau_max[" +
                        std::to_string(j) + "] = " + detail::num(value_of(limits_.tau_max(j))) + " N m)",
         j, i);
  }

  [[noreturn]] void fail_endpoint(long i, const Scalar& x, const char* which) const {
    const std::string lead = std::string("the motion cannot ") + which + " with s_dot = " +
                             detail::num(std::sqrt(value_of(x)));
    Scalar excess;
    const long j = gravity_joint(i, excess);
    if (j >= 0 && value_of(x) == 0) fail_gravity(i, j, lead);
    if (i == 0)
      fail("path", lead + " (the admissible s_dot there are [" + detail::num(value_of(root(kl_(0)))) + ", " +
                       detail::num(value_of(root(ku_(0)))) + "])",
           -1, i);
    fail("path", lead + " (no admissible s_ddot)", -1, i);
  }

  int label_of(long i, const typename detail::StageLp<Scalar>::Line& l, bool upper) const {
    using Source = typename detail::StageLp<Scalar>::Source;
    if (l.source == Source::interval) return int_label_(l.index, i);
    if (l.source == Source::single) return upper ? up_label_(l.index, i) : lo_label_(l.index, i);
    return -1;
  }

  [[noreturn]] void fail_stage(long i, const typename detail::StageLp<Scalar>::Line& up,
                               const typename detail::StageLp<Scalar>::Line& lo) const {
    using Status = typename detail::StageLp<Scalar>::Status;
    Scalar m;
    typename detail::StageLp<Scalar>::Line aU, aL;
    if (stage(i).max_x(m, aU, aL) == Status::infeasible) {  // infeasible even without the future
      Scalar excess;
      const long j = gravity_joint(i, excess);
      if (j >= 0) fail_gravity(i, j, "no path velocity satisfies the limits");
      const int a = label_of(i, aU, true), b = label_of(i, aL, false);
      const int blame = a >= 0 ? a : b;
      static const char* fields[] = {"tau_max", "qdd_max"};
      fail(blame >= 0 ? fields[blame / model_.n()] : "path",
           "no path velocity satisfies the limits (" + label_text(a) + " against " + label_text(b) + ")",
           blame >= 0 ? blame % model_.n() : -1, i);
    }
    fail("path", "the limits cannot carry the arm along the path: no admissible path velocity leads on to s_dot in [" +
                     detail::num(value_of(root(kl_(i + 1)))) + ", " + detail::num(value_of(root(ku_(i + 1)))) +
                     "] at the next grid point (" + label_text(label_of(i, up, true)) + " against " +
                     label_text(label_of(i, lo, false)) + ")",
         -1, i);
  }

  Model<Scalar, N> model_;
  Data<Scalar, N> data_;
  PathLimits<Scalar> limits_;
  TimeOptimalOptions opt_;
  long cap_int_ = 0, cap_one_ = 0;
  Scalar delta_ = Scalar(0);
  bool has_friction_ = false, use_friction_ = false;
  Columns Q_, dQ_, ddQ_, A_, B_, C_, F_;               // per grid point (dim n x (grid+1))
  MatrixX ic_, iw_, iq_;                               // the stages' intervals of u, one column per stage
  MatrixX up_p_, up_q_, lo_p_, lo_q_;                  // the stages' single lines (friction)
  Eigen::MatrixXi int_label_, up_label_, lo_label_;    // kind * n + joint of every interval and line
  Eigen::Matrix<long, Eigen::Dynamic, 1> n_int_, n_up_, n_lo_, n_int_c_, n_up_c_, n_lo_c_;
  VectorX S_, xlo_, xhi_, xhi_c_, p_scale_, q_scale_, kl_, ku_, x_, u_, xhat_, x_prev_;
  Vector q_, dq_, ddq_, zero_, tmp_;
  typename detail::StageLp<Scalar>::Line mvc_up_, mvc_lo_;  // the active pair of the last MVC point
  Result result_;
};

/// \brief The time-optimal motion along `path` under `limits` (a TimeOptimal set up for one call).
/// \throws ParameterError for bad limits or options, InfeasiblePathError where the limits fail along the path.
template <typename Scalar, int N>
TimeOptimalResult<Scalar, N> time_optimal(const Model<Scalar, N>& model, const JointPath<Scalar, N>& path,
                                          const PathLimits<Scalar>& limits, const TimeOptimalOptions& options = {}) {
  TimeOptimal<Scalar, N> solver(model, limits, options);
  solver.solve(path);
  return std::move(solver).result();
}

}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
