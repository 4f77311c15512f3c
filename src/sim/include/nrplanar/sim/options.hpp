/// @file sim/options.hpp
/// The simulator's settings (a catalog kind: SolverOptions in Python, the [solver] section of a run file), its
/// counters, and the callables a run may be given (observer, interrupt).
#pragma once

#include <nrplanar/abi.hpp>

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <tuple>
#include <vector>

#include <Eigen/Dense>

#include <nrplanar/catalog.hpp>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// CVODE's linear multistep families: Adams-Moulton (orders 1-12) for non-stiff, BDF (1-5) for stiff problems.
enum class Method { adams, bdf };
/// How each implicit step is solved: fixed-point iteration (no Jacobian: the cheap choice for non-stiff runs),
/// Newton's method with a dense Jacobian (stiff runs), or auto: fixed point for Adams, Newton for BDF.
enum class Iteration { automatic, newton, fixed_point };

struct Result;

/// Called on the simulating thread after every output sample with the result so far (rows 0 .. rows-1 filled,
/// stats up to date); returning false stops the run there with a SimulationError (flag 0) that carries the partial
/// result. For live displays, progress bars and Stop buttons; it may block (a Pause button) or throw.
using Observer = std::function<bool(const Result& partial, long rows)>;

/// What a controller reports after each call (its signals() table, catalog.hpp) for a dynamic run to record at
/// every output sample (Result::signals): the names, and read(out) writing the values of the controller's last
/// call into out[0 .. names.size() - 1]. signals_of builds it for a controller instance; empty: none.
struct Signals {
  std::vector<std::string> names;     ///< the table's names, in its order
  std::function<void(double*)> read;  ///< writes the values of the last call
};

/// The Signals of the controller `c` that a run calls (kept alive by the reader): its signals() table, or none.
template <typename C>
Signals signals_of(const std::shared_ptr<const C>& c) {
  Signals s;
  if constexpr (catalog::has_signals<C>::value) {
    std::apply([&](const auto&... e) { (s.names.emplace_back(e.name), ...); }, C::signals());
    s.read = [c](double* out) {
      int i = 0;
      std::apply([&](const auto&... e) { ((out[i++] = e.get(*c)), ...); }, C::signals());
    };
  }
  return s;
}

/// A controller's internal states (catalog::has_states: AdmittanceControl's compliant frame) for a dynamic run to
/// integrate with the arm, after the state (q, qd) and the plant's own states: `set` loads them before each call,
/// `rates` writes their derivatives of the call just made. states_of builds it for a controller instance; empty
/// (size 0): a controller without states. With a sampled controller (Options::control_period) the rates of a tick
/// are held until the next one, so the states advance by explicit Euler steps of the control period, as in a
/// discrete controller.
struct ControllerStates {
  Eigen::VectorXd initial;                   ///< z(t0): zero
  std::function<void(const double*)> set;   ///< loads z before a call
  std::function<void(double*)> rates;       ///< writes dz/dt of the last call
  long size() const { return initial.size(); }  ///< the number of states
};

/// The ControllerStates of the controller `c` that a run calls (kept alive by the accessors), or none.
template <typename C>
ControllerStates states_of(const std::shared_ptr<C>& c) {
  ControllerStates s;
  if constexpr (catalog::has_states<C>::value) {
    s.initial = Eigen::VectorXd::Zero(C::states);
    s.set = [c](const double* z) { c->set_states(z); };
    s.rates = [c](double* zdot) { c->state_rates(zdot); };
  }
  return s;
}

/// Asked every `interrupt_interval` seconds of wall time, also in the middle of long stretches without output
/// samples; returning true stops the run with a SimulationError whose interrupted() is true (Python: Ctrl-C).
using Interrupt = std::function<bool()>;

/// Solver and output settings; every field but t_end has a usable default. simulate() checks them and throws
/// ParameterError naming the field.
struct Options {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{"solver", "SolverOptions",
                                      "CVODE's method and tolerances, the output times and the control period."};
  Method method = Method::adams;                ///< the linear multistep family
  Iteration iteration = Iteration::automatic;   ///< how the implicit steps are solved
  double t0 = 0.0;          ///< start time [s]
  double t_end = std::numeric_limits<double>::quiet_NaN();  ///< end time [s], > t0; must be set
  double rtol = 1e-8;       ///< relative tolerance
  double atol = 1e-10;      ///< absolute tolerance on every state component
  double max_step = 0.0;    ///< largest internal step [s]; 0: no limit
  double dt = 0.01;         ///< output interval [s] when output_times is empty: t0, t0 + dt, ..., t_end
  std::vector<double> output_times;  ///< explicit output times, increasing, within [t0, t_end]
  long max_steps = 100000;  ///< largest number of internal steps between two outputs, ticks or events
  /// Most fixed-point iterations per step before CVODE counts a convergence failure and shrinks the step. CVODE's
  /// default, 3, fails on the rounding noise of an arm near rest (the iteration's rate estimate is noise there) and
  /// makes the steps, and their number, depend on that noise; 5 takes fewer steps and is more accurate.
  long fixed_point_iterations = 5;
  /// Dynamic runs: record tau, tau_applied and qdd at every output sample, which runs the controller and the forward
  /// dynamics once more per sample. false leaves those columns empty (0 columns) and records the state, the tip,
  /// the reference and the contact alone: a densely sampled run then costs about half as much.
  bool record_torques = true;
  /// 0: the controller is evaluated wherever CVODE needs the right-hand side (continuous control). > 0: a digital
  /// controller at this period [s] with zero-order hold: the integration stops at every tick t0 + k period, the
  /// controller runs once on the state there, and CVODE is re-initialised with the new, constant input.
  double control_period = 0.0;
  Observer observer;             ///< optional, see Observer (not a catalog field: a callable)
  Interrupt interrupt;           ///< optional, see Interrupt (not a catalog field)
  double interrupt_interval = 0.01;  ///< [s] of wall time between two calls of `interrupt`

  /// The most output samples and controller ticks a run may have: what a machine holds, with room to spare.
  static constexpr double kMaxSamples = 1e8;

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(method, "", "CVODE's linear multistep family: adams (non-stiff) or bdf (stiff)",
                       catalog::any(), catalog::none, "adams|bdf"),
        NRPLANAR_FIELD(iteration, "",
                       "the implicit steps' solver: fixed_point (no Jacobian), newton (dense Jacobian), or auto "
                       "(fixed point for adams, Newton for bdf)",
                       catalog::any(), catalog::none, "auto|newton|fixed_point"),
        NRPLANAR_FIELD(t0, "s", "start time"),
        NRPLANAR_FIELD(t_end, "s", "end time, after t0 (Python and run files: the task's end when left out)",
                       catalog::any(), catalog::required),
        NRPLANAR_FIELD(rtol, "", "CVODE's relative tolerance", catalog::between(0.0, 1.0, true, true)),
        NRPLANAR_FIELD(atol, "",
                       "CVODE's absolute tolerance on every state component [rad, rad/s] (at least 1e-30: below, "
                       "the error weights leave double's range)",
                       catalog::at_least(1e-30)),
        NRPLANAR_FIELD(max_step, "s", "largest internal step (0: no limit)", catalog::nonnegative()),
        NRPLANAR_FIELD(dt, "s", "output interval when output_times is empty", catalog::positive()),
        NRPLANAR_FIELD(output_times, "s", "explicit output times, increasing, within [t0, t_end] (empty: every dt)"),
        NRPLANAR_FIELD(max_steps, "", "largest number of internal steps between two outputs, ticks or events",
                       catalog::at_least(1)),
        NRPLANAR_FIELD(fixed_point_iterations, "",
                       "most fixed-point iterations per step before the step is shrunk (CVODE's default is 3)",
                       catalog::at_least(1)),
        NRPLANAR_FIELD(record_torques, "",
                       "record tau, tau_applied and qdd at every output sample (dynamic runs; false: the state, tip, "
                       "reference and contact alone, about half the cost of a densely sampled run)"),
        NRPLANAR_FIELD(control_period, "s",
                       "period of a sampled controller with zero-order hold (0: continuous control)",
                       catalog::nonnegative()));
  }

  /// The rules between fields: t_end after t0; output times increasing, inside [t0, t_end] and resolvable on the
  /// time axis; dt and control_period resolvable there too, and not asking for more than kMaxSamples.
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
      if (i > 0 && !(t - output_times[i - 1] >= resolution()))
        throw ParameterError("output_times", "output_times[" + std::to_string(i) + "] = " + detail::num(t) +
                                                 (t > output_times[i - 1] ? " lies too close to " : " does not follow ") +
                                                 detail::num(output_times[i - 1]) +
                                                 ": the times must increase by more than the time axis resolves "
                                                 "there (" + detail::num(resolution()) + " s)",
                             static_cast<long>(i));
    }
    if (output_times.empty()) check_interval("dt", dt);
    if (control_period > 0) check_interval("control_period", control_period);
  }

  /// True when the implicit steps are solved by Newton's method: `iteration` newton, or automatic with BDF.
  bool newton() const {
    return iteration == Iteration::newton || (iteration == Iteration::automatic && method == Method::bdf);
  }

  /// The smallest interval between two times this run can tell apart: 64 spacings of the doubles at its largest
  /// |t|, so that every output interval holds at least 64 representable times.
  double resolution() const {
    const double top = std::max(std::abs(t0), std::abs(t_end));
    return 64.0 * (std::nextafter(top, std::numeric_limits<double>::infinity()) - top);
  }

 private:
  void check_interval(const char* name, double interval) const {
    if (!(interval >= resolution()))
      throw ParameterError(name, std::string(name) + ": " + detail::num(interval) +
                                     " s cannot be resolved at t = " + detail::num(std::max(std::abs(t0), std::abs(t_end))) +
                                     " s, where doubles lie " + detail::num(resolution() / 64) +
                                     " s apart; give times relative to a nearer origin (a smaller t0)");
    if ((t_end - t0) / interval > kMaxSamples)
      throw ParameterError(name, std::string(name) + ": " + detail::num(interval) + " s over " +
                                     detail::num(t_end - t0) + " s asks for " + detail::num((t_end - t0) / interval) +
                                     " samples, more than " + detail::num(kMaxSamples));
  }
};

/// CVODE's counters, summed over all re-initialisations.
struct Stats {
  long steps = 0;                    ///< internal steps
  long rhs_evals = 0;                ///< right-hand-side evaluations (each runs the controller once, if continuous)
  long error_test_failures = 0;      ///< steps rejected by the local error test
  long nonlinear_iterations = 0;     ///< Newton or fixed-point iterations
  long nonlinear_conv_failures = 0;  ///< their convergence failures
  long sensitivity_rhs_evals = 0;    ///< sensitivity right-hand sides (each one AutoDiff pass per 8 parameters)
  long jacobian_evals = 0;           ///< Jacobians of the dense linear solver (difference quotients or exact)
  long controller_calls = 0;         ///< controller evaluations (right-hand sides, ticks, outputs, root functions)
  long reinits = 0;                  ///< re-initialisations at controller ticks and events
  long root_evals = 0;               ///< evaluations of the event functions
};

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
