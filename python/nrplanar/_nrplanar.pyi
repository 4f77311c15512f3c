"""
nrplanar: kinematics, dynamics and simulation of n-R planar manipulators
"""
from __future__ import annotations
from nrplanar import SimulationError
import numpy
import numpy.typing
import typing
__all__: list[str] = ['CircleTask', 'ClikControl', 'ComputedTorqueControl', 'ConditionNumber', 'Controller', 'Criterion', 'DampedLeastSquaresControl', 'DynamicManipulability', 'InfeasiblePathError', 'JointLimitDistance', 'JointPath', 'LineTask', 'Manipulability', 'MinimumTorqueControl', 'Model', 'OperationalSpaceControl', 'PdGravityControl', 'PointTask', 'PseudoinverseControl', 'RedundantTiming', 'SimulationError', 'SimulationResult', 'SplinePathTask', 'Task', 'TimeOptimalResult', 'aba', 'aba_derivatives', 'center_of_mass', 'coriolis_matrix', 'crba', 'dynmodel', 'energy', 'forward_dynamics', 'gravity', 'jacobian_com', 'joint_positions', 'kinematics', 'kinetic_energy', 'kinmodel', 'nonlinear_effects', 'potential_energy', 'rnea', 'rnea_derivatives', 'simulate', 'simulate_kinematic', 'time_optimal', 'time_optimal_redundant']
class Model:
    """
    Parameters of an n-R planar arm moving in the vertical x-y plane (gravity along -y).
    
    Parameters
    ----------
    L : array (n,)      link lengths [m], > 0
    Lc : array (n,)     distance from joint i to the centre of mass of link i [m]
    m : array (n,)      link masses [kg], >= 0
    I : array (n,)      moments of inertia about the centres of mass [kg m^2], >= 0
    B : None, float, array (n,) or (n, n)
                        viscous friction [N m s/rad], symmetric positive semidefinite (None: no friction)
    m_load : float      point mass at the tip [kg], >= 0
    g0 : float          gravity along -y [m/s^2]; 0 gives a horizontal plane
    
    Invalid values raise ValueError naming the parameter and the index.
    """
    @staticmethod
    def uniform(n: typing.SupportsInt | typing.SupportsIndex, length: typing.SupportsFloat | typing.SupportsIndex = 1.0, mass: typing.SupportsFloat | typing.SupportsIndex = 1.0, friction: typing.SupportsFloat | typing.SupportsIndex = 0.0, m_load: typing.SupportsFloat | typing.SupportsIndex = 0.0, g0: typing.SupportsFloat | typing.SupportsIndex = 9.81) -> Model:
        """
        n identical slender rods: length [m], mass [kg], centre of mass at mid-length, I = mass length^2 / 12,
        friction b [N m s/rad] at every joint (B = b I).
        """
    def __getstate__(self) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"], float, float]:
        ...
    def __init__(self, L: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Lc: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], m: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], I: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], B: typing.Any = None, m_load: typing.SupportsFloat | typing.SupportsIndex = 0.0, g0: typing.SupportsFloat | typing.SupportsIndex = 9.81) -> None:
        ...
    def __repr__(self) -> str:
        ...
    def __setstate__(self, arg0: tuple) -> None:
        ...
    @property
    def B(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        viscous friction matrix [N m s/rad] (n, n)
        """
    @property
    def I(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        moments of inertia about the centres of mass [kg m^2] (n,)
        """
    @property
    def L(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        link lengths [m] (n,)
        """
    @property
    def Lc(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        centre-of-mass distances [m] (n,)
        """
    @property
    def g0(self) -> float:
        """
        gravity along -y [m/s^2]
        """
    @property
    def m(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        link masses [kg] (n,)
        """
    @property
    def m_load(self) -> float:
        """
        tip load [kg]
        """
    @property
    def n(self) -> int:
        """
        number of joints
        """
class SimulationResult:
    """
    A simulation's trajectory at the output times; row k belongs to t[k].
    """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        task error x_ref - x [m] (T, 2), NaN without a task
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint angles [rad] (T, n)
        """
    @property
    def qd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint velocities [rad/s] (T, n)
        """
    @property
    def qdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint accelerations [rad/s^2] (T, n); (T, 0) for a kinematic run
        """
    @property
    def stats(self) -> dict:
        """
        the solver's counters (dict)
        """
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        output times [s] (T,)
        """
    @property
    def tau(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint torques [N m] (T, n); (T, 0) for a kinematic run
        """
    @property
    def x(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        tip position [m] (T, 2)
        """
    @property
    def x_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        reference position [m] (T, 2), NaN without a task
        """
    @property
    def xd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        tip velocity [m/s] (T, 2)
        """
    @property
    def xd_ref(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        reference velocity [m/s] (T, 2), NaN without a task
        """
class Criterion:
    """
    A performance criterion w(q) with its analytic gradient.
    """
    def __repr__(self) -> str:
        ...
    def gradient(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        """
        returns (w, dw/dq)
        """
    def value(self, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> float:
        ...
class Task:
    """
    A built-in task: call it with t for (x_r, xd_r, xdd_r).
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def duration(self) -> float:
        """
        end time of the motion [s] (0 for a point or a circle)
        """
class Controller:
    """
    A built-in controller; it runs in C++, without Python in the loop.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Any = None, task: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The controller's output for one state: tau [N m] (dynamic) or qd [rad/s] (kinematic; qd unused),
        with the reference of `task` at t (None: zero reference). A fresh copy of the controller is used.
        """
    def __repr__(self) -> str:
        ...
    @property
    def kinematic(self) -> bool:
        """
        True for ClikControl (its output is qd, for simulate_kinematic)
        """
class InfeasiblePathError(ValueError):
    pass
class JointPath:
    """
    A path q(s) through waypoints Q (k, n) at increasing s (k,): a cubic spline per joint, not-a-knot ends as scipy.interpolate.CubicSpline's default (or natural).
    """
    def __call__(self, s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], derivative: typing.SupportsInt | typing.SupportsIndex = 0) -> numpy.typing.NDArray[numpy.float64]:
        """
        q(s), q'(s) or q''(s) (derivative 0, 1, 2): shape (n,) for a number, (m, n) for m values of s.
        """
    def __init__(self, s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, end: str = 'not-a-knot') -> None:
        ...
    @property
    def knots(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        s of the waypoints
        """
    @property
    def n(self) -> int:
        """
        number of joints
        """
class TimeOptimalResult:
    """
    The time-optimal motion along a path, sampled at the grid points (row i at s[i]); s_ddot is constant between grid points.
    """
    def __repr__(self) -> str:
        ...
    @property
    def controllable(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        the controllable sets: from s_dot in [lo, hi] at s[i] the end is reachable (grid+1, 2)
        """
    @property
    def duration(self) -> float:
        """
        traversal time [s]
        """
    @property
    def friction_iterations(self) -> int:
        """
        linearisations of the viscous friction torque solved (0 without friction)
        """
    @property
    def mvc(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        maximum velocity curve: the largest s_dot some s_ddot admits at s[i] (inf: unbounded)
        """
    @property
    def q(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint angles [rad] (grid+1, n)
        """
    @property
    def qd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint velocities [rad/s] (grid+1, n)
        """
    @property
    def qdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint accelerations [rad/s^2] (grid+1, n)
        """
    @property
    def s(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        grid points (grid+1,)
        """
    @property
    def sd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        the profile s_dot(s) [1/s] (grid+1,)
        """
    @property
    def sdd(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        s_ddot of the interval that starts at s[i] (the last: of the last interval) (grid+1,)
        """
    @property
    def t(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        time at each grid point [s] (grid+1,)
        """
    @property
    def tau(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        joint torques [N m] (grid+1, n)
        """
class RedundantTiming:
    """
    The fastest joint path along a tip path that a smooth self-motion gives, and the minimum-norm joint path, each timed optimally.
    """
    def __repr__(self) -> str:
        ...
    @property
    def duration(self) -> float:
        """
        duration of the optimised path [s] (<= duration_min_norm)
        """
    @property
    def duration_min_norm(self) -> float:
        """
        duration of the minimum-norm path [s]
        """
    @property
    def evaluations(self) -> int:
        """
        durations evaluated
        """
    @property
    def iterations(self) -> int:
        """
        quasi-Newton iterations
        """
    @property
    def parameters(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        self-motion parameters p[k n + j] (n basis,)
        """
    @property
    def path(self) -> JointPath:
        """
        the optimised joint path (JointPath)
        """
    @property
    def path_min_norm(self) -> JointPath:
        """
        the minimum-norm joint path (JointPath)
        """
    @property
    def result(self) -> TimeOptimalResult:
        """
        time-optimal motion along the optimised path
        """
    @property
    def result_min_norm(self) -> TimeOptimalResult:
        """
        time-optimal motion along the minimum-norm path
        """
    @property
    def saving(self) -> float:
        """
        1 - duration / duration_min_norm
        """
    @property
    def tip_error(self) -> float:
        """
        largest tip distance from the tip path along either path [m]
        """
def CircleTask(centre: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], radius: typing.SupportsFloat | typing.SupportsIndex, omega: typing.SupportsFloat | typing.SupportsIndex, theta0: typing.SupportsFloat | typing.SupportsIndex = 0.0, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Task:
    """
    Circle of the given centre [m] and radius [m] at angular velocity omega [rad/s].
    """
def ClikControl(model: Model, K: typing.SupportsFloat | typing.SupportsIndex = 10.0, criterion: typing.Any = None, criterion_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Controller:
    """
    Closed-loop inverse kinematics for simulate_kinematic: qd = J^+ (xd_r + K (x_r - x)) + (I - J^+ J) z,
    z = criterion_gain grad criterion; damping > 0 uses the damped least-squares inverse.
    """
def ComputedTorqueControl(model: Model, q_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kv: typing.SupportsFloat | typing.SupportsIndex = 20.0) -> Controller:
    """
    tau = H (Kv (0 - qd) + Kp (q_ref - q)) + h + B qd + g: joint-space computed torque to a set point.
    """
def ConditionNumber(model: Model) -> Criterion:
    """
    Condition number sigma_max(J)/sigma_min(J) >= 1.
    """
def DampedLeastSquaresControl(model: Model, Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kv: typing.SupportsFloat | typing.SupportsIndex = 20.0, epsilon: typing.SupportsFloat | typing.SupportsIndex = 0.05, lambda_max: typing.SupportsFloat | typing.SupportsIndex = 0.1, null_damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, criterion: typing.Any = None, criterion_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Controller:
    """
    Control (16) with the damped least-squares inverse (variable damping below sigma_min = epsilon).
    """
def DynamicManipulability(model: Model) -> Criterion:
    """
    Yoshikawa's dynamic manipulability sqrt(det(J H^-2 J^T)).
    """
def JointLimitDistance(q_min: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q_max: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Criterion:
    """
    Liegeois' distance from the joint limits, 1/(2n) sum ((q - mid)/(max - min))^2 (descend it: negative gain).
    """
def LineTask(x0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], x1: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], T: typing.SupportsFloat | typing.SupportsIndex, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Task:
    """
    Straight line x0 -> x1 [m] in T [s] from t0 [s], quintic timing (rest to rest).
    """
def Manipulability(model: Model) -> Criterion:
    """
    Yoshikawa's manipulability sqrt(det(J J^T)).
    """
def MinimumTorqueControl(model: Model, Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kv: typing.SupportsFloat | typing.SupportsIndex = 20.0, damping: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Controller:
    """
    The least-norm torque that realises the task acceleration of (16); damping acts in the null space.
    """
def OperationalSpaceControl(model: Model, Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kv: typing.SupportsFloat | typing.SupportsIndex = 20.0, null_damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, criterion: typing.Any = None, criterion_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Controller:
    """
    Operational-space control with the dynamically consistent (inertia-weighted) pseudoinverse.
    """
def PdGravityControl(model: Model, q_ref: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kd: typing.SupportsFloat | typing.SupportsIndex = 20.0) -> Controller:
    """
    tau = Kp (q_ref - q) - Kd qd + g(q).
    """
def PointTask(x: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> Task:
    """
    A fixed point x [m].
    """
def PseudoinverseControl(model: Model, Kp: typing.SupportsFloat | typing.SupportsIndex = 100.0, Kv: typing.SupportsFloat | typing.SupportsIndex = 20.0, null_damping: typing.SupportsFloat | typing.SupportsIndex = 0.0, criterion: typing.Any = None, criterion_gain: typing.SupportsFloat | typing.SupportsIndex = 0.0, singular_tolerance: typing.SupportsFloat | typing.SupportsIndex = 1e-06) -> Controller:
    """
    The paper's control (16): tau = H J^+ (xdd_r + Kv (xd_r - xd) + Kp (x_r - x) - Jd qd) + h + B qd + g,
    plus (I - J^+ J)(-null_damping qd + criterion_gain grad criterion) in the joint accelerations.
    """
def SplinePathTask(points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], v: typing.SupportsFloat | typing.SupportsIndex, t_ramp: typing.SupportsFloat | typing.SupportsIndex, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> Task:
    """
    Natural cubic spline through the points (m, 2) [m], travelled at constant path velocity v [m/s] with smooth start and stop of t_ramp [s] each.
    """
def aba(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd = H^-1 (tau - h - B qd - g) [rad/s^2] (n,) by the articulated-body algorithm, O(n).
    
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def aba_derivatives(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Derivatives of the forward dynamics qdd = aba(q, qd, tau): returns (dqdd_dq, dqdd_dqd, dqdd_dtau).
    
    dqdd_dq (n, n) [1/s^2]; dqdd_dqd (n, n) [1/s]; dqdd_dtau = H^-1 (n, n) [1/(kg m^2)]; entry [i, j] is
    d qdd_i / d x_j. From the rnea derivatives: d qdd = -H^-1 d tau. Raises ValueError when H is not positive definite.
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def center_of_mass(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Centre of mass of all links and the tip load [m] (2,). q (n,) joint angles [rad].
    Raises ValueError for a massless arm.
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def coriolis_matrix(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Coriolis matrix C [kg m^2/s] (n, n) with C qd = h and Hdot - 2C skew-symmetric (Hdot = C + C^T), O(n^2).
    
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def crba(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Joint-space inertia matrix H [kg m^2] (n, n), symmetric, by the composite-rigid-body algorithm, O(n^2).
    
    q (n,) joint angles [rad].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def dynmodel(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    The complete model of the paper's eqs. (2)-(15): returns (x, J, Jd, H, h, g) of
    tau = H qdd + h + B qd + g (eq. 7).
    
    H (n, n) inertia [kg m^2]; h (n,) Coriolis and centrifugal torques [N m]; g (n,) gravity torques [N m].
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
    Batch: q and/or qd of shape (k, n) give every output with a leading axis of k, computed in C++ without the GIL.
    """
def energy(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    Total mechanical energy kinetic + potential [J] (float). q (n,) [rad]; qd (n,) [rad/s].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def forward_dynamics(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], tau: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Forward dynamics qdd [rad/s^2] (n,) like aba, by a Cholesky factorisation of H (O(n^3)).
    
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; tau (n,) joint torques [N m].
    Raises ValueError when H is not positive definite.
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def gravity(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Gravity torques g = dV/dq [N m] (n,), O(n). q (n,) joint angles [rad].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def jacobian_com(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Jacobian of the centre of mass d com / dq [m/rad] (2, n); g = g0 M Jcom[1] with the total mass M.
    q (n,) joint angles [rad]. Raises ValueError for a massless arm.
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def joint_positions(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Base, joints 2..n and tip in the base frame [m]: shape (2, n+1), or (k, 2, n+1) for q of shape (k, n).
    """
def kinematics(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Direct kinematics in O(n): returns (x, J, Jd, Jdqd, joints, com).
    
    x (2,) tip position [m]; J (2, n) Jacobian [m/rad]; Jd (2, n) its time derivative [m/(rad s)];
    Jdqd (2,) = Jd qd, the tip acceleration at qdd = 0 [m/s^2]; joints (2, n+1) base, joints 2..n and tip [m];
    com (2, n) centres of mass of the links [m]. The same x, J, Jd as kinmodel.
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def kinetic_energy(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    Kinetic energy 1/2 qd^T H qd [J] (float), O(n). q (n,) [rad]; qd (n,) [rad/s].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def kinmodel(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Direct kinematics of the paper's eqs. (2)-(6): returns (x, J, Jd).
    
    x (2,) tip position [m]; J (2, n) Jacobian [m/rad]; Jd (2, n) its time derivative [m/(rad s)].
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
    Batch: q and/or qd of shape (k, n) give x (k, 2), J (k, 2, n), Jd (k, 2, n), computed in C++ without the GIL.
    """
def nonlinear_effects(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    h + B qd + g [N m] (n,): the torques of rnea at qdd = 0, O(n).
    
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def potential_energy(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    Potential energy g0 (sum m_i y_ci + m_load y_tip) [J] (float), zero at the base height. q (n,) [rad].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def rnea(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Inverse dynamics tau = H qdd + h + B qd + g (paper eq. 7) by the recursive Newton-Euler algorithm, O(n).
    
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].
    Returns tau (n,) joint torques [N m], tip load, friction and gravity included.
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def rnea_derivatives(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> tuple[numpy.typing.NDArray[numpy.float64], numpy.typing.NDArray[numpy.float64]]:
    """
    Derivatives of rnea, analytic and O(n^2): returns (dtau_dq, dtau_dqd).
    
    dtau_dq (n, n) [N m/rad]; dtau_dqd (n, n) [N m s/rad]; entry [i, j] is d tau_i / d q_j. d tau / d qdd = crba.
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def simulate(model: Model, controller: typing.Any, task: typing.Any, t_end: typing.SupportsFloat | typing.SupportsIndex, q0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], **kwargs) -> SimulationResult:
    """
    Dynamic closed-loop simulation with CVODE: returns a Result.
    
    model, controller (a built-in controller, or a callable (t, q, qd) -> tau), task (None, a built-in task, or a
    callable t -> (x, xd, xdd)), t_end [s], q0 [rad] (n,), qd0 [rad/s] (n,).
    Options: method ('adams' or 'bdf'), t0, rtol, atol, max_step, dt (output interval), output_times, max_steps,
    control_period (> 0: sampled controller with zero-order hold), observer (a callable (t, q, x, steps) called after
    every output sample; returning False stops the run with SimulationError and the partial result).
    A Python controller's exception propagates as itself with .partial_result; a solver failure raises
    nrplanar.SimulationError with .partial_result, .time, .flag, .solver_message.
    """
def simulate_kinematic(model: Model, controller: typing.Any, task: typing.Any, t_end: typing.SupportsFloat | typing.SupportsIndex, q0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], **kwargs) -> SimulationResult:
    """
    Kinematic closed-loop simulation (state q, input qd): returns a Result.
    
    controller: ClikControl or a callable (t, q) -> qd; other arguments and options as for simulate.
    """
def time_optimal(model: Model, s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, qd_max: typing.Any = None, qdd_max: typing.Any = None, tau_max: typing.Any = None, grid: typing.SupportsInt | typing.SupportsIndex = 1000, discretization: str = 'interpolation', sd_start: typing.SupportsFloat | typing.SupportsIndex = 0.0, sd_end: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> TimeOptimalResult:
    """
    The fastest motion along the joint path through the waypoints Q (k, n) at s (k,), increasing, under
    per-joint limits |qd| <= qd_max [rad/s], |qdd| <= qdd_max [rad/s^2], |tau| <= tau_max [N m] (None: no limit; tau
    through the model, friction included), from rest to rest (sd_start, sd_end), by reachability analysis (TOPP-RA).
    
    The path is the not-a-knot cubic spline through the waypoints (scipy.interpolate.CubicSpline's default); the grid
    has `grid` intervals, uniform in s. discretization: "interpolation" (limits at both ends of every interval) or
    "collocation" (at its start). Raises InfeasiblePathError (a ValueError with .s, .grid_index, .field, .joint) where
    the limits fail along the path.
    """
def time_optimal_redundant(model: Model, points: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], q0: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, qd_max: typing.Any = None, qdd_max: typing.Any = None, tau_max: typing.Any = None, grid: typing.SupportsInt | typing.SupportsIndex = 1000, discretization: str = 'interpolation', basis: typing.SupportsInt | typing.SupportsIndex = 6, waypoints: typing.SupportsInt | typing.SupportsIndex = 2001, iterations: typing.SupportsInt | typing.SupportsIndex = 40) -> RedundantTiming:
    """
    Time-optimal motion of a redundant arm along the tip path through `points` (m, 2) [m] (the natural cubic
    spline in chord length, as SplinePathTask), with the joint path chosen for speed: the minimum-norm closed-loop
    inverse kinematics solution from q0 (n,) plus a self-motion of `basis` Bernstein polynomials per joint, optimised by
    BFGS with the exact gradient of the duration (forward AutoDiff through the construction and TOPP-RA). Limits as in
    time_optimal. Returns a RedundantTiming: both paths, their durations and motions; never slower than minimum norm.
    """
