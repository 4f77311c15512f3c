/// @file sim/simulator.hpp
/// Closed-loop simulation of an n-R planar arm with SUNDIALS CVODE: dynamic (state q, qd; input tau from a
/// controller) and kinematic (state q; input qd from a closed-loop inverse-kinematics controller).
#pragma once

#include <exception>
#include <functional>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Dense>

#include <nrplanar/catalog.hpp>
#include <nrplanar/dynmodel.hpp>
#include <nrplanar/task/reference.hpp>

namespace nrplanar::sim {

using Eigen::MatrixXd;
using Eigen::VectorXd;
using Reference = TaskReference<double>;

/// x_r(t), xd_r(t), xdd_r(t): any task of include/nrplanar/task/, or a user function.
using TaskFunction = std::function<void(double t, Reference& ref)>;
/// tau(t, q, qd, ref) [N m]: the dynamic controller. Writes into tau (preallocated, dim n); may throw.
using ControllerFunction =
    std::function<void(double t, const VectorXd& q, const VectorXd& qd, const Reference& ref, VectorXd& tau)>;
/// qd(t, q, ref) [rad/s]: the kinematic controller of simulate_kinematic. Writes into qd (dim n); may throw.
using VelocityFunction = std::function<void(double t, const VectorXd& q, const Reference& ref, VectorXd& qd)>;

/// CVODE's linear multistep families: Adams-Moulton (orders 1-12) for non-stiff, BDF (1-5) for stiff problems.
enum class Method { adams, bdf };

struct Result;

/// Called on the simulating thread after every output sample with the result so far (rows 0 .. rows-1 filled,
/// stats up to date); returning false stops the run there with a SimulationError (flag 0) that carries the partial
/// result. For live displays, progress bars and Stop buttons; it may block (a Pause button) or throw.
using Observer = std::function<bool(const Result& partial, long rows)>;

/// Solver and output settings (a catalog kind: SolverOptions in Python, the [solver] section of a run file); every
/// field but t_end has a usable default. simulate() checks them and throws ParameterError naming the field.
struct Options {
  static constexpr catalog::Kind kind{"solver", "SolverOptions",
                                      "CVODE's method and tolerances, the output times and the control period."};
  Method method = Method::adams;
  double t0 = 0.0;          ///< start time [s]
  double t_end = std::numeric_limits<double>::quiet_NaN();  ///< end time [s], > t0; must be set
  double rtol = 1e-8;       ///< relative tolerance, > 0
  double atol = 1e-10;      ///< absolute tolerance on every state component, > 0
  double max_step = 0.0;    ///< largest internal step [s]; 0: no limit
  double dt = 0.01;         ///< output interval [s] when output_times is empty: t0, t0 + dt, ..., t_end
  std::vector<double> output_times;  ///< explicit output times, increasing, within [t0, t_end]
  long max_steps = 100000;  ///< largest number of internal steps between two outputs or ticks
  /// 0: the controller is evaluated wherever CVODE needs the right-hand side (continuous control). > 0: a digital
  /// controller at this period [s] with zero-order hold: the integration stops at every tick t0 + k period, the
  /// controller runs once on the state there, and CVODE is re-initialised with the new, constant input.
  double control_period = 0.0;
  Observer observer;  ///< optional, see Observer (not a catalog field: a callable)

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(method, "", "CVODE's linear multistep family: adams (non-stiff) or bdf (stiff)",
                       catalog::any(), catalog::none, "adams|bdf"),
        NRPLANAR_FIELD(t0, "s", "start time"),
        NRPLANAR_FIELD(t_end, "s", "end time, after t0 (Python and run files: the task's end when left out)",
                       catalog::any(), catalog::required),
        NRPLANAR_FIELD(rtol, "", "CVODE's relative tolerance", catalog::between(0.0, 1.0, true, true)),
        NRPLANAR_FIELD(atol, "", "CVODE's absolute tolerance on every state component [rad, rad/s]",
                       catalog::positive()),
        NRPLANAR_FIELD(max_step, "s", "largest internal step (0: no limit)", catalog::nonnegative()),
        NRPLANAR_FIELD(dt, "s", "output interval when output_times is empty", catalog::positive()),
        NRPLANAR_FIELD(output_times, "s", "explicit output times, increasing, within [t0, t_end] (empty: every dt)"),
        NRPLANAR_FIELD(max_steps, "", "largest number of internal steps between two outputs or ticks",
                       catalog::at_least(1)),
        NRPLANAR_FIELD(control_period, "s",
                       "period of a sampled controller with zero-order hold (0: continuous control)",
                       catalog::nonnegative()));
  }
  /// The rules between fields: t_end after t0, output times increasing and inside [t0, t_end].
  void check(long /*n*/) const {
    if (!(t_end > t0))
      throw ParameterError("t_end", "t_end: must be after t0 = " + detail::num(t0) + ", got " + detail::num(t_end));
    for (std::size_t i = 0; i < output_times.size(); ++i) {
      const double t = output_times[i];
      if (!(t >= t0 && t <= t_end))
        throw ParameterError("output_times", "output_times[" + std::to_string(i) + "] = " + detail::num(t) +
                                                 " lies outside [t0, t_end] = [" + detail::num(t0) + ", " +
                                                 detail::num(t_end) + "]",
                             static_cast<long>(i));
      if (i > 0 && !(t > output_times[i - 1]))
        throw ParameterError("output_times", "output_times[" + std::to_string(i) + "] = " + detail::num(t) +
                                                 " does not follow " + detail::num(output_times[i - 1]) +
                                                 ": the times must be strictly increasing",
                             static_cast<long>(i));
    }
  }
};

/// CVODE's counters, summed over all re-initialisations.
struct Stats {
  long steps = 0;                    ///< internal steps
  long rhs_evals = 0;                ///< right-hand-side evaluations (each runs the controller once, if continuous)
  long error_test_failures = 0;      ///< steps rejected by the local error test
  long nonlinear_iterations = 0;     ///< Newton iterations
  long nonlinear_conv_failures = 0;  ///< Newton convergence failures
  long jacobian_evals = 0;           ///< finite-difference Jacobians of the dense linear solver
  long controller_calls = 0;         ///< controller evaluations (right-hand sides, ticks and outputs)
  long reinits = 0;                  ///< re-initialisations at controller ticks
};

/// The trajectory at the output times; row k of every matrix belongs to t(k).
struct Result {
  VectorXd t;      ///< output times [s] (dim T)
  MatrixXd q;      ///< joint angles [rad] (T x n)
  MatrixXd qd;     ///< joint velocities [rad/s] (T x n)
  MatrixXd qdd;    ///< joint accelerations [rad/s^2] (T x n); zero columns in a kinematic simulation
  MatrixXd tau;    ///< joint torques [N m] (T x n), the input at t (after the tick, if sampled); zero columns if kinematic
  MatrixXd x;      ///< tip position [m] (T x 2)
  MatrixXd xd;     ///< tip velocity [m/s] (T x 2)
  MatrixXd x_ref;  ///< reference position [m] (T x 2); NaN without a task
  MatrixXd xd_ref; ///< reference velocity [m/s] (T x 2); NaN without a task
  MatrixXd error;  ///< task error x_ref - x [m] (T x 2); NaN without a task
  Stats stats;
  long size() const { return static_cast<long>(t.size()); }
};

/// A simulation that could not reach t_end: the time it reached, CVODE's flag and message (flag 0 when the
/// failure came from the controller or task outside CVODE), the cause (the controller's own exception, if it threw)
/// and the result up to that time.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(const std::string& what, double time, int flag, std::string solver_message, Result partial,
                  std::exception_ptr cause)
      : std::runtime_error(what), time_(time), flag_(flag), solver_message_(std::move(solver_message)),
        partial_(std::move(partial)), cause_(std::move(cause)) {}
  double time() const { return time_; }           ///< time the solution reached [s]
  int flag() const { return flag_; }              ///< CVODE's return code (CV_*), 0 if not CVODE's
  const std::string& solver_message() const { return solver_message_; }  ///< CVODE's message, if any
  const Result& partial_result() const { return partial_; }
  std::exception_ptr cause() const { return cause_; }  ///< the exception the controller or task threw, or null

 private:
  double time_;
  int flag_;
  std::string solver_message_;
  Result partial_;
  std::exception_ptr cause_;
};

/// \brief The forward dynamics of the simulator: qdd = H^{-1} (tau - h - B qd - g) for one (q, qd, tau), by the
/// O(n) articulated-body algorithm (nrplanar::aba). Owns its workspace; allocation-free after construction.
class ForwardDynamics {
 public:
  explicit ForwardDynamics(const Modeld& model);
  /// \param q [rad], qd [rad/s], tau [N m] (dim n each); writes qdd [rad/s^2] (dim n)
  void operator()(const VectorXd& q, const VectorXd& qd, const VectorXd& tau, VectorXd& qdd);
  const Data<double>& data() const { return data_; }

 private:
  Modeld model_;
  Data<double> data_;
};

/// \brief Dynamic closed-loop simulation: qdd = forward dynamics(q, qd, tau), tau from `controller`.
/// \param task may be empty: the controller then gets a zero reference and the result's references are NaN.
/// \param q0 [rad], qd0 [rad/s] initial state (dim n)
/// \throws std::invalid_argument for bad options or sizes (naming them); SimulationError when the solver, the
///         controller or the task fails, with the partial result.
Result simulate(const Modeld& model, const ControllerFunction& controller, const TaskFunction& task,
                const VectorXd& q0, const VectorXd& qd0, const Options& options = {});

/// \brief Kinematic closed-loop simulation: the state is q, qd = `controller`(t, q, ref) (e.g. ClikControl).
/// The result's qd is the commanded velocity; qdd and tau have zero columns.
Result simulate_kinematic(const Modeld& model, const VelocityFunction& controller, const TaskFunction& task,
                          const VectorXd& q0, const Options& options = {});

}  // namespace nrplanar::sim
