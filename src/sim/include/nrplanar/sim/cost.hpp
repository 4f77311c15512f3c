/// @file sim/cost.hpp
/// The cost of a run that a gradient differentiates (sim/adjoint.hpp): the built-in terms' weights, one catalog
/// declaration, a built-in criterion to integrate, and a user's integrand with its partial derivatives.
#pragma once

#include <nrplanar/abi.hpp>

#include <functional>

#include <Eigen/Dense>

#include <nrplanar/catalog.hpp>

#include "blueprint.hpp"

namespace nrplanar {
inline namespace NRPLANAR_ABI {
namespace sim {

/// The partial derivatives of a user's integrand at one instant: by q, qd and the commanded tau (dim n each) and
/// by the task error e = x_ref - x (dim 2).
struct IntegrandPartials {
  Eigen::VectorXd q;    ///< dl/dq (dim n)
  Eigen::VectorXd qd;   ///< dl/dqd (dim n)
  Eigen::VectorXd tau;  ///< dl/dtau (dim n)
  Eigen::Vector2d e = Eigen::Vector2d::Zero();  ///< dl/de (dim 2)
};

/// A user's term l(t, q, qd, tau, e) of the cost's integrand: returns l and writes its partial derivatives into d
/// (each zero before the call). tau is the commanded torque [N m], e = x_ref - x the task error [m] (zero without
/// a task). Its integral is added to the built-in terms with weight 1.
using Integrand = std::function<double(double t, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                       const Eigen::VectorXd& tau, const Eigen::Vector2d& e, IntegrandPartials& d)>;

/// What a run's cost weighs: the built-in terms by weight, a built-in criterion's integral, and a user's integrand.
struct Cost {
  /// This kind's catalog entry (catalog.hpp): its names and one-line summary.
  static constexpr catalog::Kind kind{
      "cost", "Cost",
      "The cost of a run that a gradient differentiates: the weights of the tracking error's, the torques' and "
      "the actuators' mechanical energy's integrals, of a criterion's integral and of the final tracking error."};
  double tracking = 0.0;  ///< weight of int |x_ref - x|^2 dt [1/(m^2 s)]
  double effort = 0.0;    ///< weight of int |tau|^2 dt [1/(N^2 m^2 s)]
  double energy = 0.0;    ///< weight of int sum_i |tau_i qd_i| dt, the joints' mechanical work [1/J]
  double criterion = 0.0;  ///< weight of int w(q) dt, w the criterion `w` [1/(s unit of w)]; < 0 rewards w
  double terminal = 0.0;  ///< weight of |x_ref - x|^2 at t_end [1/m^2]
  CriterionBlueprint w;   ///< the criterion the `criterion` term integrates (not a catalog field: a built object)
  Integrand integrand;    ///< optional, see Integrand (not a catalog field: a callable)

  /// The field table (catalog.hpp): every field's name, unit, doc and check.
  static auto fields() {
    return std::make_tuple(
        NRPLANAR_FIELD(tracking, "1/(m^2 s)", "weight of the integral of |x_ref - x|^2 over the run [m^2 s]",
                       catalog::nonnegative()),
        NRPLANAR_FIELD(effort, "1/(N^2 m^2 s)",
                       "weight of the integral of |tau|^2 over the run (the commanded torques) [N^2 m^2 s]",
                       catalog::nonnegative()),
        // each joint's |power| on its own: a motor spends energy braking as well as driving, and one joint's
        // braking does not drive another's
        NRPLANAR_FIELD(energy, "1/J",
                       "weight of the joints' mechanical work, the integral of sum_i |tau_i qd_i| over the run [J]",
                       catalog::nonnegative()),
        // any sign: a negative weight climbs a criterion to be kept high (manipulability), a positive one descends
        // one to be kept low (the distance from the joint limits' middle)
        NRPLANAR_FIELD(criterion, "1/(s [w])",
                       "weight of the integral of the run's criterion w(q) over the run [s [w]]; negative to climb w",
                       catalog::any()),
        NRPLANAR_FIELD(terminal, "1/m^2", "weight of |x_ref - x|^2 at the run's end [m^2]", catalog::nonnegative()));
  }
};

}  // namespace sim
}  // namespace NRPLANAR_ABI
}  // namespace nrplanar
