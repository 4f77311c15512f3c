// The differentiable form of a built-in controller or task (sim/blueprint.hpp): the same catalog class on double
// and on Dual, rebuilt from the object's kind and canonical parameters.
#pragma once

#include <nrplanar/sim/blueprint.hpp>

#include "objects.hpp"

namespace nrplanar::python {

/// The blueprint of a built-in dynamic controller; TypeError for a Python callable or a kinematic controller
/// (derivatives need the C++ controller, and a torque).
sim::ControllerBlueprint controller_blueprint_of(const py::object& controller);
/// The blueprint of a built-in task (an empty one for None); TypeError for a Python callable.
sim::TaskBlueprint task_blueprint_of(const py::object& task);

}  // namespace nrplanar::python
