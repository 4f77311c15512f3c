"""nrplanar: kinematics, dynamics and closed-loop simulation of n-R planar manipulators.

>>> import nrplanar
>>> arm = nrplanar.Model.uniform(3)
>>> x, J, Jd = nrplanar.kinmodel(arm, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
>>> x
array([3., 0.])
"""

from ._nrplanar import (Controller, Criterion, Model, ParameterError, SimulationError, SimulationResult,
                        SolverOptions, Task)
from ._nrplanar import (aba, aba_derivatives, center_of_mass, coriolis_matrix, crba, dynmodel, energy,
                        forward_dynamics, gravity, jacobian_com, joint_positions, kinematics, kinetic_energy,
                        kinmodel, nonlinear_effects, potential_energy, rnea, rnea_derivatives)
from . import kinds
from .kinds import *  # noqa: F401,F403  the controllers, tasks and criteria of the catalog
from .arms import example_arm
from .result import Result
from .simulation import simulate, simulate_kinematic
from .study import simulate_many

__all__ = ["Model", "kinmodel", "dynmodel", "joint_positions",
           "rnea", "nonlinear_effects", "gravity", "crba", "aba", "forward_dynamics", "coriolis_matrix", "kinematics",
           "kinetic_energy", "potential_energy", "energy", "center_of_mass", "jacobian_com", "rnea_derivatives",
           "aba_derivatives",
           "simulate", "simulate_kinematic", "simulate_many", "Result", "example_arm", "SolverOptions",
           "SimulationResult", "SimulationError", "ParameterError", "Controller", "Task", "Criterion",
           *kinds.__all__]
__version__ = "0.1.0"
