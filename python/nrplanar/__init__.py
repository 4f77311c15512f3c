"""nrplanar: kinematics, dynamics and closed-loop simulation of n-R planar manipulators.

>>> import nrplanar
>>> arm = nrplanar.Model.uniform(3)
>>> x, J, Jd = nrplanar.kinmodel(arm, [0.0, 0.0, 0.0], [0.0, 0.0, 0.0])
>>> x
array([3., 0.])
"""

from types import ModuleType as _ModuleType

from ._nrplanar import *  # noqa: F401,F403  the compiled module's classes and functions, by their bound names
from ._nrplanar import Model, __version__
from . import kinds, viewer
from .kinds import *  # noqa: F401,F403  the controllers, tasks, criteria and obstacles of the catalog
from .arms import example_arm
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

# every public name above (the compiled module's, the catalog's kinds, the Python layer's), and the viewer module: a
# binding or a Python function added to the package is exported without a second list of names here
__all__ = [name for name, value in globals().items() if not name.startswith("_") and not isinstance(value, _ModuleType)]
__all__.append("viewer")
