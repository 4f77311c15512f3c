"""The paper's model of a 5-R arm from Python: the same state as demo_5r.cpp, printed as numpy arrays."""
import numpy as np

import nrplanar

arm = nrplanar.Model.uniform(5, length=0.4, mass=1.0, friction=0.05, m_load=0.5)
print(arm)
q = np.array([0.3, 0.4, -0.2, 0.5, 0.1])
qd = np.array([0.5, -0.3, 0.2, 0.1, -0.4])
x, J, Jd = nrplanar.kinmodel(arm, q, qd)
_, _, _, H, h, g = nrplanar.dynmodel(arm, q, qd)
np.set_printoptions(precision=6, suppress=True)
for name, value in [("x [m]", x), ("J [m/rad]", J), ("Jd [m/(rad s)]", Jd), ("H [kg m^2]", H), ("h [N m]", h),
                    ("g [N m]", g), ("tau to hold qdd = 0 [N m]", h + arm.B @ qd + g)]:
    print(f"{name}:\n{value}")
