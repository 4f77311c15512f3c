"""nrplanar: kinematics, dynamics and closed-loop simulation of n-R planar manipulators.

>>> import nrplanar
>>> arm = nrplanar.Model.uniform(3)
>>> x, J, Jd = nrplanar.kinmodel(arm, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
>>> x
array([3., 0.])
"""

from ._nrplanar import (Collision, CollisionError, Contact, Controller, Criterion, ForceSensor, Limits, Model,
                        Obstacle, ParameterError, SimulationError, SimulationResult, SolverOptions, Task, __version__)
from ._nrplanar import (aba, aba_derivatives, center_of_mass, clearance, coriolis_matrix, crba, dynmodel, energy,
                        forward_dynamics, gravity, jacobian_com, joint_positions, joint_torques, kinematics,
                        kinetic_energy, kinmodel, nonlinear_effects, potential_energy, rnea, rnea_derivatives)
from ._nrplanar import (ExcitationError, Identification, base_map, base_parameters, identify, parameter_names,
                        regressor, standard_parameters)
from . import kinds, viewer
from .kinds import *  # noqa: F401,F403  the controllers, tasks, criteria and obstacles of the catalog
from .arms import example_arm
from ._nrplanar import (InfeasiblePathError, JointPath, RedundantTiming, TimedPath, TimeOptimalResult, time_optimal,
                        time_optimal_redundant)
from .excitation import FourierTrajectory, excitation_trajectory, stacked_condition
from .gradient import Gradient, Tuning, gradient, tune
from .result import Result
from .simulation import simulate, simulate_kinematic
from .study import simulate_many
from .viewer import gallery, report, show


def _refuse_bare_new(cls):
    """cls.__new__(cls) alone would make an object whose C++ value is never constructed (pybind11 allocates it on
    first use, unconstructed): refuse it. cls(...) and unpickling pass their arguments, and go through."""
    native_new = cls.__new__

    def __new__(klass, *args, **kwargs):
        if not args and not kwargs:
            raise TypeError(f"{klass.__name__}() needs its parameters, as in {klass.__name__}(L, Lc, m, I) or "
                            f"{klass.__name__}.uniform(n); {klass.__name__}.__new__ alone makes no model")
        return native_new(klass)

    cls.__new__ = __new__


_refuse_bare_new(Model)

__all__ = ["Model", "kinmodel", "dynmodel", "joint_positions",
           "rnea", "nonlinear_effects", "gravity", "crba", "aba", "forward_dynamics", "coriolis_matrix", "kinematics",
           "kinetic_energy", "potential_energy", "energy", "center_of_mass", "jacobian_com", "rnea_derivatives",
           "aba_derivatives", "clearance", "joint_torques",
           "regressor", "base_parameters", "standard_parameters", "parameter_names", "base_map", "identify",
           "Identification", "ExcitationError", "FourierTrajectory", "excitation_trajectory", "stacked_condition",
           "simulate", "simulate_kinematic", "simulate_many", "Result", "gradient", "tune", "Gradient", "Tuning", "example_arm", "SolverOptions", "Limits",
           "Collision", "Contact", "ForceSensor", "SimulationResult", "SimulationError", "CollisionError", "ParameterError", "Controller", "Task",
           "Criterion", "Obstacle",
           "viewer", "show", "gallery", "report",
           "time_optimal", "time_optimal_redundant", "JointPath", "TimeOptimalResult", "RedundantTiming", "TimedPath",
           "InfeasiblePathError",
           *kinds.__all__]
