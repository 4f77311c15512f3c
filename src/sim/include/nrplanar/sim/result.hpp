/// @file sim/result.hpp
/// What a simulation returns: the trajectory at the output times, the events on the way, the solver's counters;
/// and the errors that carry the result up to a failure.
#pragma once

#include <nrplanar/abi.hpp>

#include <exception>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

#include "options.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// Something that happened at one instant of a run, located by CVODE's root finding (to its tolerance).
struct Event {
  /// What happened; the meaning of index, other and value depends on it.
  enum class Kind {
    saturation_on,   ///< joint `index`'s commanded torque reached its limit
    saturation_off,  ///< ... and fell back below it
    stop_contact,    ///< joint `index` reached its stop (spring stops)
    stop_release,    ///< ... and left it
    impact,          ///< joint `index` hit its stop (impact stops); `value` = the kinetic energy lost [J]
    rest,            ///< joint `index` came to rest on its stop (its rebound was too slow to model as impacts)
    velocity_limit,  ///< joint `index`'s velocity exceeded its limit (reported, not enforced)
    velocity_ok,     ///< ... and came back within it
    collision,       ///< link `index` touched obstacle `other`
    contact_onset,   ///< link `index` (its contact element) began to touch obstacle `other`; `value` = d delta/dt [m/s]
    contact_release, ///< ... and let go
    stick,           ///< that contact began to stick (the bristle's anchor holds); `value` = F_n [N]
    slip,            ///< ... began to slide at |F_t| = mu F_n; `value` = F_n [N]
  };
  double time = 0;   ///< [s]
  Kind kind = Kind::collision;  ///< what happened
  int index = -1;    ///< joint or link (0-based)
  int other = -1;    ///< obstacle, for collisions and contacts
  double value = 0;  ///< see Kind
};

/// The names of the event kinds, in the order of Event::Kind (for reports and Python).
inline const char* event_name(Event::Kind k) {
  static const char* names[] = {"saturation_on", "saturation_off", "stop_contact", "stop_release", "impact",
                                "rest",          "velocity_limit", "velocity_ok",  "collision",
                                "contact_onset", "contact_release", "stick",       "slip"};
  return names[static_cast<int>(k)];
}

/// The trajectory at the output times; row k of every matrix belongs to t(k).
struct Result {
  Eigen::VectorXd t;      ///< output times [s] (dim T)
  Eigen::MatrixXd q;      ///< joint angles [rad] (T x n)
  Eigen::MatrixXd qd;     ///< joint velocities [rad/s] (T x n)
  Eigen::MatrixXd qdd;    ///< joint accelerations [rad/s^2] (T x n); zero columns in a kinematic simulation
  Eigen::MatrixXd tau;    ///< commanded joint torques [N m] (T x n), after the tick if sampled; zero columns if kinematic
  Eigen::MatrixXd tau_applied;  ///< the commanded torques after saturation [N m] (T x n); zero columns without
                                ///< torque limits (the stops' torques are the environment's, not the actuators')
  Eigen::MatrixXd x;      ///< tip position [m] (T x 2)
  Eigen::MatrixXd xd;     ///< tip velocity [m/s] (T x 2)
  Eigen::MatrixXd x_ref;  ///< reference position [m] (T x 2); NaN without a task
  Eigen::MatrixXd xd_ref; ///< reference velocity [m/s] (T x 2); NaN without a task
  Eigen::MatrixXd error;  ///< task error x_ref - x [m] (T x 2); NaN without a task
  Eigen::VectorXd clearance;  ///< smallest distance between the arm and the obstacles [m] (T); empty without obstacles
  // With a contact model (Plant::contact; every one empty without), P = its pairs, element x obstacle
  // (world/contact.hpp):
  Eigen::MatrixXd contact_force;   ///< total force the environment applies to the arm [N] (T x 2)
  Eigen::MatrixXd contact_point;   ///< pair i's contact point in columns 2i, 2i+1 [m] (T x 2P); NaN while apart
  Eigen::MatrixXd contact_pair_force;  ///< pair i's force on the arm, F_n n - f t, in columns 2i, 2i+1 [N] (T x 2P)
  Eigen::MatrixXd contact_state;   ///< pair i's state: 0 apart, 1 stick, 2 slip (T x P)
  /// Integrals from t0 [J] (T x 4): the work on the arm of the normal forces and of the friction forces, the
  /// energy the contact dissipated, and the energy it stores now (V_n + V_t). Passivity, and a check of the run:
  /// work_normal + work_friction = -(stored(t) - stored(t0)) - dissipated.
  Eigen::MatrixXd contact_energy;
  /// The force at the tip the controller was given (ref.measured_force) [N] (T x 2): the contact's tip force, or
  /// with Plant::force_sensor its low-passed reading (with the noise of the last tick, when sampled).
  Eigen::MatrixXd measured_force;
  /// Forward sensitivities (sim/sensitivity.hpp), T x (2n p): column 2n j + i of row k is d y_i / d p_j at t(k),
  /// y = [q, qd], p the run's flat parameter list; zero columns without sensitivities.
  Eigen::MatrixXd sensitivity;
  /// The commanded torques' sensitivities beside them, T x (n p): column n j + i of row k is d tau_i / d p_j at
  /// t(k) (the torque of Result::tau, through the controller, the task and the state's sensitivities); zero columns
  /// without sensitivities or with Options::record_torques = false.
  Eigen::MatrixXd tau_sensitivity;
  /// The task error's sensitivities, T x (2 p): column 2 j + i of row k is d error_i / d p_j at t(k), that is
  /// d x_ref / dp_j - J(q) dq / dp_j; zero columns without sensitivities or without a task.
  Eigen::MatrixXd error_sensitivity;
  /// The parameters of `sensitivity` in order: name and number of entries (p is the sum of the sizes).
  std::vector<std::pair<std::string, long>> sensitivity_parameters;
  /// The controller's signals (Signals, its signals() table) at every sample, one column each (T x k); zero
  /// columns for a controller without a table, a Python controller, or record_torques = false.
  Eigen::MatrixXd signals;
  std::vector<std::string> signal_names;  ///< the columns of `signals`
  std::vector<Event> events;  ///< in time order
  Stats stats;  ///< the solver's counters for the whole run
  /// The number of output samples T (rows of every matrix).
  long size() const { return static_cast<long>(t.size()); }
};

/// A simulation that could not reach t_end: the time it reached, CVODE's flag and message (flag 0 when the
/// failure came from the controller, the task, the observer or an interrupt outside CVODE), the cause (the
/// controller's own exception, if it threw) and the result up to that time.
class SimulationError : public std::runtime_error {
 public:
  /// \param what the message; time [s], flag and solver_message as their accessors; partial the result so far;
  /// cause the controller's exception or null; interrupted whether Options::interrupt stopped the run
  SimulationError(const std::string& what, double time, int flag, std::string solver_message, Result partial,
                  std::exception_ptr cause, bool interrupted = false)
      : std::runtime_error(what), time_(time), flag_(flag), solver_message_(std::move(solver_message)),
        partial_(std::move(partial)), cause_(std::move(cause)), interrupted_(interrupted) {}
  double time() const { return time_; }           ///< time the solution reached [s]
  int flag() const { return flag_; }              ///< CVODE's return code (CV_*), 0 if not CVODE's
  const std::string& solver_message() const { return solver_message_; }  ///< CVODE's message, if any
  /// The result up to time(): every output sample before it and a last row at time() (or at the stop).
  const Result& partial_result() const { return partial_; }
  std::exception_ptr cause() const { return cause_; }  ///< the exception the controller or task threw, or null
  bool interrupted() const { return interrupted_; }    ///< stopped by Options::interrupt

 private:
  double time_;
  int flag_;
  std::string solver_message_;
  Result partial_;
  std::exception_ptr cause_;
  bool interrupted_;
};

/// The arm touched an obstacle (a root of the clearance): where and when, with the result up to the contact.
class CollisionError : public SimulationError {
 public:
  /// \param what the message, time [s], partial the result up to the contact, link and obstacle (0-based), point
  /// the contact point [m]
  CollisionError(const std::string& what, double time, Result partial, int link, int obstacle,
                 Eigen::Vector2d point)
      : SimulationError(what, time, 0, "", std::move(partial), nullptr), link_(link), obstacle_(obstacle),
        point_(std::move(point)) {}
  int link() const { return link_; }          ///< the link that touched (0-based)
  int obstacle() const { return obstacle_; }  ///< the obstacle it touched (its index in the world)
  const Eigen::Vector2d& point() const { return point_; }  ///< where, on the link [m]

 private:
  int link_, obstacle_;
  Eigen::Vector2d point_;
};

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
