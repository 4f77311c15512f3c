"""nrplanar: kinematics, dynamics and closed-loop simulation of n-R planar manipulators.

>>> import nrplanar
>>> arm = nrplanar.Model.uniform(3)
>>> x, J, Jd = nrplanar.kinmodel(arm, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
>>> x
array([3., 0.])
"""

from ._nrplanar import Model, dynmodel, joint_positions, kinmodel
from ._nrplanar import (ClikControl, CircleTask, ComputedTorqueControl, ConditionNumber, Controller, Criterion,
                        DampedLeastSquaresControl, DynamicManipulability, JointLimitDistance, LineTask,
                        Manipulability, MinimumTorqueControl, OperationalSpaceControl, PdGravityControl, PointTask,
                        PseudoinverseControl, SimulationError, SimulationResult, SplinePathTask, Task)
from ._nrplanar import (aba, aba_derivatives, center_of_mass, coriolis_matrix, crba, energy, forward_dynamics,
                        gravity, jacobian_com, kinematics, kinetic_energy, nonlinear_effects, potential_energy, rnea,
                        rnea_derivatives)
from ._nrplanar import (InfeasiblePathError, JointPath, RedundantTiming, TimeOptimalResult, time_optimal,
                        time_optimal_redundant)

from .result import Result
from .runfile import example_arm
from .simulation import simulate, simulate_kinematic, simulate_many

__all__ = ["Model", "kinmodel", "dynmodel", "joint_positions",
           "rnea", "nonlinear_effects", "gravity", "crba", "aba", "forward_dynamics", "coriolis_matrix", "kinematics",
           "kinetic_energy", "potential_energy", "energy", "center_of_mass", "jacobian_com", "rnea_derivatives",
           "aba_derivatives",
           "simulate", "simulate_kinematic", "simulate_many", "Result", "example_arm", "SimulationResult", "SimulationError", "Controller", "Task", "Criterion",
           "PdGravityControl", "ComputedTorqueControl", "PseudoinverseControl", "DampedLeastSquaresControl",
           "OperationalSpaceControl", "MinimumTorqueControl", "ClikControl", "PointTask", "LineTask", "CircleTask",
           "SplinePathTask", "Manipulability", "ConditionNumber", "DynamicManipulability", "JointLimitDistance",
           "time_optimal", "time_optimal_redundant", "JointPath", "TimeOptimalResult", "RedundantTiming",
           "InfeasiblePathError"]
__version__ = "0.1.0"
