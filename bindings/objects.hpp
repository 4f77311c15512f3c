// The native objects of the catalog's kinds as Python sees them: a built criterion, controller, task or obstacle,
// each with its kind and canonical parameters, so that it prints, pickles and records itself in a Result's metadata.
#pragma once

#include <functional>
#include <string>
#include <type_traits>

#include <nrplanar/sim/simulator.hpp>

#include "kinds.hpp"

namespace nrplanar::python {

/// What every native catalog object carries: its kind and its canonical parameters (and the arm it was built for).
struct Built {
  std::string group, name, title, description;
  py::dict params;
  py::object model = py::none();
  /// (nrplanar._nrplanar._build, (group, name, model, params)): pickles at every protocol.
  py::tuple reduce() const {
    return py::make_tuple(py::object(py::module_::import("nrplanar._nrplanar").attr("_build")),
                          py::make_tuple(group, name, model, params));
  }
};

/// nrplanar.Criterion: value and gradient from Python, and fresh gradient closures for the null-space terms.
struct PyCriterion : Built {
  long n = 0;
  std::function<std::function<void(const Eigen::VectorXd&, Eigen::VectorXd&)>()> make_gradient;
  std::function<double(const Eigen::VectorXd&, Eigen::VectorXd*)> evaluate;  // value, and the gradient when asked
};

/// nrplanar.Controller: a factory of fresh C++ controllers (each simulation gets its own copy and workspace).
struct PyController : Built {
  long n = 0;
  bool kinematic = false;
  /// A fresh controller; with `signals`, also the reader of its signals() table (sim::signals_of), with `states`
  /// the accessors of its internal states (sim::states_of; none for most).
  std::function<sim::ControllerFunction(sim::Signals* signals, sim::ControllerStates* states)> make;
  std::function<sim::VelocityFunction()> make_velocity;
};

/// nrplanar.Obstacle: a checked obstacle shape (Circle, Segment, Polygon) that adds itself to a World.
struct PyObstacle : Built {
  std::function<void(World<double>&)> add;
};

/// nrplanar.Task: a const callable shared between runs (tasks keep no state).
struct PyTask : Built {
  sim::TaskFunction fn;
  double duration = 0;  ///< where the motion ends [s], 0 for tasks that never end
  /// A task whose reference needs the arm (a kind with `needs_model`) built before the arm was known: the task for a
  /// run's arm and initial configuration q0 [rad], its end time into `duration` [s]; empty when `fn` is the task.
  std::function<sim::TaskFunction(const Model<double>& model, const Eigen::VectorXd& q0, double& duration)> bind;
};

/// needs_model<T>::value: the task kind T is built from the arm as well as from its parameters (T::needs_model).
template <typename T, typename = void>
struct needs_model : std::false_type {};
template <typename T>
struct needs_model<T, std::void_t<decltype(T::needs_model)>> : std::bool_constant<T::needs_model> {};

}  // namespace nrplanar::python
