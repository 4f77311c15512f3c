/// @file sim/plant.hpp
/// What the simulated arm meets besides its controller: actuator and joint limits (a catalog kind, the [limits]
/// section of a run file), obstacles, a compliant contact with them (world/contact.hpp) and the force sensor that
/// measures it (world/force_sensor.hpp). All optional: without them a run is the plain one, bit for bit.
#pragma once

#include <nrplanar/abi.hpp>

#include <algorithm>
#include <cmath>
#include <optional>
#include <string>

#include <Eigen/Dense>

#include <nrplanar/catalog.hpp>
#include <nrplanar/world/contact_law.hpp>
#include <nrplanar/world/force_sensor.hpp>
#include <nrplanar/world/obstacles.hpp>

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// How a joint meets its stop: a stiff unilateral spring-damper, or an impact with a coefficient of restitution.
enum class Stop { spring, impact };

/// Per-joint limits of the plant. Every vector is optional (empty: no such limit) or has one entry per joint.
struct Limits {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "limits", "Limits",
      "Actuator and joint limits of the simulated arm: the applied torque is saturated at tau_max, joints meet "
      "stops at q_min and q_max (spring-dampers or impacts), joint velocities beyond qd_max are reported."};
  Eigen::VectorXd tau_max;  ///< [N m]
  /// The lower joint stops [rad] (dim n; empty: no stops); q_max the upper ones.
  Eigen::VectorXd q_min, q_max;  ///< [rad]
  Eigen::VectorXd qd_max;   ///< [rad/s]
  /// How the joints meet their stops: spring-dampers or impacts.
  Stop stop = Stop::spring;
  double stop_stiffness = 1e4;  ///< [N m/rad]
  double stop_damping = 50.0;   ///< [N m s/rad]
  /// The coefficient of restitution of the impact stops, in [0, 1] (dimensionless).
  double restitution = 0.5;
  double rest_velocity = 1e-3;  ///< [rad/s]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.

  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(tau_max, "N m", "torque limits |tau_i| <= tau_max_i: the applied torque is saturated",
                       catalog::positive()),
        NRPLANAR_FIELD(q_min, "rad", "lower joint stops"),
        NRPLANAR_FIELD(q_max, "rad", "upper joint stops, each above its q_min"),
        NRPLANAR_FIELD(qd_max, "rad/s", "joint velocity limits: crossings are reported as events, not enforced",
                       catalog::positive()),
        NRPLANAR_FIELD(stop, "", "how a joint meets its stop: spring (a stiff spring-damper) or impact",
                       catalog::any(), catalog::none, "spring|impact"),
        NRPLANAR_FIELD(stop_stiffness, "N m/rad", "stiffness of the spring stops", catalog::positive()),
        NRPLANAR_FIELD(stop_damping, "N m s/rad", "damping of the spring stops (it never pulls)",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(restitution, "", "coefficient of restitution of the impact stops",
                       catalog::between(0.0, 1.0)),
        NRPLANAR_FIELD(rest_velocity, "rad/s",
                       "impact stops: a joint that rebounds slower than this rests on its stop until it is pulled "
                       "away",
                       catalog::positive()));
  }

  /// q_min and q_max come together, each q_max above its q_min.
  void check(long /*n*/) const {
    if ((q_min.size() == 0) != (q_max.size() == 0))
      throw ParameterError(q_min.size() ? "q_max" : "q_min",
                           std::string(q_min.size() ? "q_max" : "q_min") + ": needed with " +
                               (q_min.size() ? "q_min" : "q_max") + " (the stops come in pairs)");
    for (Eigen::Index i = 0; i < q_min.size(); ++i)
      if (!(q_max(i) > q_min(i)))
        throw ParameterError("q_max", "q_max[" + std::to_string(i) + "]: must exceed q_min[" + std::to_string(i) +
                                          "] = " + nrplanar::detail::num(q_min(i)) + ", got " + nrplanar::detail::num(q_max(i)),
                             i);
  }

  /// True when the applied torque is saturated (tau_max given).
  bool saturates() const { return tau_max.size() > 0; }
  /// True when the joints have stops (q_min and q_max given).
  bool stops() const { return q_min.size() > 0; }
  /// True when any limit is given: torque, stops or velocity.
  bool any() const { return saturates() || stops() || qd_max.size() > 0; }
};

/// How the links meet the obstacles (a catalog kind: Collision in Python, simulate's link_radius keyword, the
/// [collision] section of a run file).
struct Collision {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "collision", "Collision",
      "How the links meet the obstacles: every link is a capsule of radius link_radius about its centre line, for "
      "the clearance the Result records and the collisions that end a run."};
  double link_radius = 0.0;  ///< [m]

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(NRPLANAR_FIELD(link_radius, "m",
                                          "every link is a capsule of this radius about its centre line",
                                          catalog::nonnegative()));
  }
};

/// Everything the arm meets: its limits, and obstacles. Without `contact` an obstacle ends the run when a link (a
/// capsule of radius collision.link_radius) touches it; with `contact` the obstacles are surfaces the arm presses
/// and slides on (the tip ball, or every link with ContactParams::links), and nothing ends the run but a wall given
/// way.
struct Plant {
  /// The arm's torque, joint and velocity limits.
  Limits limits;
  /// The obstacles [m]: they end the run at a collision, or are touched with `contact`.
  World<double> world;
  /// How the links meet the obstacles: their capsule radius.
  Collision collision;
  std::optional<ContactParams<double>> contact;  ///< compliant contact with the obstacles; none: collisions
  /// The tip force as the controller measures it (a low-pass and noise, world/force_sensor.hpp); none: the true
  /// contact force at the tip. Needs `contact`.
  std::optional<ForceSensorParams<double>> force_sensor;

  /// True when the arm meets nothing: no limits, no obstacles, no contact.
  bool empty() const { return !limits.any() && world.size() == 0 && !contact; }
};

namespace detail {
/// The torque a spring stop applies to joint i at (q_i, qd_i): k delta + b delta_dot for the penetration delta >= 0
/// past the stop, never pulling (the damping part is clipped where it would), 0 off the stop.
inline double stop_torque(const Limits& l, int i, double q, double qd) {
  if (q < l.q_min(i)) return std::max(0.0, l.stop_stiffness * (l.q_min(i) - q) - l.stop_damping * qd);
  if (q > l.q_max(i)) return std::min(0.0, -l.stop_stiffness * (q - l.q_max(i)) - l.stop_damping * qd);
  return 0.0;
}
}  // namespace detail

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
