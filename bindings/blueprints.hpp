// The differentiable form of a built-in controller, task or criterion (sim/blueprint.hpp): the same catalog class on
// double and on Dual, rebuilt from the object's kind and canonical parameters; and the differentiated run made from
// them.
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
/// The blueprint of a built-in criterion (None, a name, a table {kind = ..., ...} or a built Criterion) for the
/// arm `model`, its value and its Dual form rebuilt from the canonical parameters; an empty one for None.
sim::CriterionBlueprint criterion_blueprint_of(const py::object& criterion, const py::object& model);
/// The criterion's w(q) at the samples q (T, n), dw/dq (T, n) and dw/dtheta (T, size) for each of the arm's parameters
/// theta among `wrt` (L, Lc, m, ...; the other names skipped), on Dual: (w, dw/dq, {name: dw/dtheta}).
py::tuple criterion_derivatives(const py::object& criterion, const py::object& model, const Eigen::MatrixXd& q,
                                const std::vector<std::string>& wrt);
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
