"""nrplanar: kinematics, dynamics and closed-loop simulation of n-R planar manipulators.

>>> import nrplanar
>>> arm = nrplanar.Model.uniform(3)
>>> x, J, Jd = nrplanar.kinmodel(arm, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
>>> x
array([3., 0.])
"""

from ._nrplanar import Model, dynmodel, joint_positions, kinmodel

__all__ = ["Model", "kinmodel", "dynmodel", "joint_positions"]
__version__ = "0.1.0"
