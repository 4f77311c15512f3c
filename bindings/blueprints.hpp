// The differentiable form of a built-in controller or task (sim/blueprint.hpp): the same catalog class on double
// and on Dual, rebuilt from the object's kind and canonical parameters; and the differentiated run made from them.
// All of the module's Dual code is compiled in blueprints.cpp, the one file built with Eigen's kernels forced inline
// (bindings/CMakeLists.txt).
#pragma once

#include <nrplanar/sim/blueprint.hpp>
#include <nrplanar/sim/adjoint.hpp>
#include <nrplanar/sim/sensitivity.hpp>

#include "objects.hpp"

namespace nrplanar::python {

/// The blueprint of a built-in dynamic controller; TypeError for a Python callable or a kinematic controller
/// (derivatives need the C++ controller, and a torque).
sim::ControllerBlueprint controller_blueprint_of(const py::object& controller);
/// The blueprint of a built-in task (an empty one for None); TypeError for a Python callable.
sim::TaskBlueprint task_blueprint_of(const py::object& task);
/// sim::simulate_differentiated from the blueprints above (touches no Python object: callable without the GIL).
sim::Result run_differentiated(const Modeld& model, const sim::ControllerBlueprint& controller,
                               const sim::TaskBlueprint& task, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                               const sim::Differentiation& d, const sim::Options& options, const sim::Plant& plant);
/// sim::adjoint_gradient from the blueprints above (touches no Python object unless the cost's integrand does).
sim::AdjointGradient run_adjoint(const Modeld& model, const sim::ControllerBlueprint& controller,
                                 const sim::TaskBlueprint& task, const Eigen::VectorXd& q0, const Eigen::VectorXd& qd0,
                                 const std::vector<std::string>& wrt, const sim::Cost& cost,
                                 const sim::Options& options, const sim::Plant& plant);

}  // namespace nrplanar::python
