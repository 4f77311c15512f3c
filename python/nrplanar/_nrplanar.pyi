"""
nrplanar: kinematics, dynamics and simulation of n-R planar manipulators
"""
from __future__ import annotations
import collections.abc
from nrplanar import ExcitationError
import numpy
import numpy.typing
import typing
__all__: list[str] = ['Collision', 'CollisionError', 'Contact', 'Controller', 'Cost', 'Criterion', 'ExcitationError', 'ForceSensor', 'Identification', 'InfeasiblePathError', 'JointPath', 'Limits', 'Model', 'Obstacle', 'ParameterError', 'RedundantTiming', 'SimulationError', 'SimulationResult', 'SolverOptions', 'Task', 'TimeOptimalResult', 'TimedPath', 'aba', 'aba_derivatives', 'adjoint_gradient', 'base_map', 'base_parameters', 'center_of_mass', 'clearance', 'coriolis_matrix', 'crba', 'criterion_derivatives', 'dynmodel', 'energy', 'forward_dynamics', 'gravity', 'identify', 'jacobian_com', 'joint_positions', 'joint_torques', 'kinematics', 'kinetic_energy', 'kinmodel', 'nonlinear_effects', 'parameter_names', 'potential_energy', 'regressor', 'rnea', 'rnea_derivatives', 'simulate', 'simulate_kinematic', 'standard_parameters', 'time_optimal', 'time_optimal_redundant']
class Model:
    """
    An n-R arm given link by link: link i has length L[i], its centre of mass at Lc[i] from joint i, mass m[i] and moment of inertia I[i] about its centre of mass; B is the viscous friction, m_load a point mass at the tip, g0 the gravity along -y.
    
    Parameters
    ----------
    L : joints [m], > 0, required
        link lengths
    Lc : joints [m], required
        distance from joint i to the centre of mass of link i (may lie behind the joint)
    m : joints [kg], >= 0, required
        link masses
    I : joints [kg m^2], >= 0, required
        moments of inertia about the centres of mass
    B : matrix [N m s/rad]
        viscous friction matrix, symmetric positive semidefinite (a number b stands for b I, n numbers for a diagonal; none: no friction)
    m_load : number [kg], >= 0
        point mass at the tip
    g0 : number [m/s^2]
        gravitational acceleration along -y (0: a horizontal plane)
    
    Invalid values raise nrplanar.ParameterError (a ValueError) naming the parameter and the index.
    """
    @staticmethod
    def __new__(klass, *args, **kwargs):
        ...
    @staticmethod
    def uniform(n: int = 3, length: float = 1.0, mass: float = 1.0, friction: float = 0.0, m_load: float = 0.0, g0: float = 9.81) -> Model:
        """
        n identical slender rods: centre of mass at mid-length, I = mass length^2 / 12, friction b at every joint (B = b I). Featherstone's planar(n) uses the same links with length 1 and mass 1.
        
        Parameters
        ----------
        n : integer, >= 1
            number of links
        length : number [m], > 0
            length of every link
        mass : number [kg], >= 0
            mass of every link
        friction : number [N m s/rad], >= 0
            viscous friction at every joint
        m_load : number [kg], >= 0
            point mass at the tip
        g0 : number [m/s^2]
            gravitational acceleration along -y (0: a horizontal plane)
        """
    def __init__(self, L: numpy.typing.ArrayLike, Lc: numpy.typing.ArrayLike, m: numpy.typing.ArrayLike, I: numpy.typing.ArrayLike, B: numpy.typing.ArrayLike = None, m_load: float = 0.0, g0: float = 9.81) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def params(self) -> dict:
        """
        the link-by-link parameters as a dict of plain values (Model(**params) rebuilds the arm)
        """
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
class ParameterError(ValueError):
    """
    A parameter that fails its check: .kind names the kind (the class), .field the parameter, .index the entry (None for the whole parameter).
    """
class Criterion:
    """
    A performance criterion w(q) with its analytic gradient.
    """
    def __reduce__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    def gradient(self, q: typing.Any) -> tuple[float, typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        """
        returns (w, dw/dq)
        """
    def value(self, q: typing.Any) -> float:
        """
        w(q)
        """
    @property
    def kind(self) -> str:
        """
        the kind's run-file name
        """
    @property
    def params(self) -> dict:
        """
        the parameters, defaults filled in (a copy)
        """
class Obstacle:
    """
    An obstacle in the task plane (a circle, a wall segment or a convex polygon), checked when it was made; give a list of them to clearance() or to a controller's obstacles.
    """
    def __reduce__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def kind(self) -> str:
        """
        the kind's run-file name
        """
    @property
    def params(self) -> dict:
        """
        the parameters, defaults filled in (a copy)
        """
class Task:
    """
    A built-in task: call it with t [s] for (x_r, xd_r, xdd_r).
    """
    def __call__(self, t: typing.Any) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        ...
    def __reduce__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    def bound(self, model: typing.Any, q0: typing.Any) -> Task:
        """
        This task for the arm `model` starting at q0 [rad] (n,): what simulate() does with a task that needs the arm (TimeOptimalPathTask); any other task is returned as it is. Its kind and parameters stay the same.
        """
    @property
    def duration(self) -> float:
        """
        end time of the motion [s] (0 for a task that never ends: a point, a circle, or that needs the arm and was built without it)
        """
    @property
    def kind(self) -> str:
        """
        the kind's run-file name
        """
    @property
    def params(self) -> dict:
        """
        the parameters, defaults filled in (a copy)
        """
class Controller:
    """
    A built-in controller; it runs in C++, without Python in the loop.
    """
    def __call__(self, t: typing.Any, q: typing.Any, qd: typing.Any = None, task: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        The controller's output for one state: tau [N m] (dynamic) or qd [rad/s] (kinematic; qd unused),
        with the reference of `task` at t (None: zero reference). A fresh copy of the controller is used (its internal
        states, if it has any, at their initial values).
        """
    def __reduce__(self) -> tuple:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def kind(self) -> str:
        """
        the kind's run-file name
        """
    @property
    def kinematic(self) -> bool:
        """
        True for a velocity-level controller (its output is qd, for kinematic simulation)
        """
    @property
    def params(self) -> dict:
        """
        the parameters, defaults filled in (a copy)
        """
class SolverOptions:
    """
    CVODE's method and tolerances, the output times and the control period.
    
    Keywords: the fields of nrplanar.catalog.entry('solver', 'solver'); every one but t_end has a default.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: SolverOptions) -> bool:
        ...
    def __init__(self, *, method: str = 'adams', iteration: str = 'auto', t0: float = 0.0, t_end: float, rtol: float = 1e-08, atol: float = 1e-10, max_step: float = 0.0, dt: float = 0.01, output_times: numpy.typing.ArrayLike = [], max_steps: int = 100000, fixed_point_iterations: int = 5, record_torques: bool = True, control_period: float = 0.0) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def atol(self) -> typing.Any:
        """
        CVODE's absolute tolerance on every state component [rad, rad/s] (at least 1e-30: below, the error weights leave double's range)
        """
    @atol.setter
    def atol(self, arg1: typing.Any) -> None:
        ...
    @property
    def control_period(self) -> typing.Any:
        """
        period of a sampled controller with zero-order hold (0: continuous control)
        """
    @control_period.setter
    def control_period(self, arg1: typing.Any) -> None:
        ...
    @property
    def dt(self) -> typing.Any:
        """
        output interval when output_times is empty
        """
    @dt.setter
    def dt(self, arg1: typing.Any) -> None:
        ...
    @property
    def fixed_point_iterations(self) -> typing.Any:
        """
        most fixed-point iterations per step before the step is shrunk (CVODE's default is 3)
        """
    @fixed_point_iterations.setter
    def fixed_point_iterations(self, arg1: typing.Any) -> None:
        ...
    @property
    def iteration(self) -> typing.Any:
        """
        the implicit steps' solver: fixed_point (no Jacobian), newton (dense Jacobian), or auto (fixed point for adams, Newton for bdf)
        """
    @iteration.setter
    def iteration(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_step(self) -> typing.Any:
        """
        largest internal step (0: no limit)
        """
    @max_step.setter
    def max_step(self, arg1: typing.Any) -> None:
        ...
    @property
    def max_steps(self) -> typing.Any:
        """
        largest number of internal steps between two outputs, ticks or events
        """
    @max_steps.setter
    def max_steps(self, arg1: typing.Any) -> None:
        ...
    @property
    def method(self) -> typing.Any:
        """
        CVODE's linear multistep family: adams (non-stiff) or bdf (stiff)
        """
    @method.setter
    def method(self, arg1: typing.Any) -> None:
        ...
    @property
    def output_times(self) -> typing.Any:
        """
        explicit output times, increasing, within [t0, t_end] (empty: every dt)
        """
    @output_times.setter
    def output_times(self, arg1: typing.Any) -> None:
        ...
    @property
    def record_torques(self) -> typing.Any:
        """
        record tau, tau_applied and qdd at every output sample (dynamic runs; false: the state, tip, reference and contact alone, about half the cost of a densely sampled run)
        """
    @record_torques.setter
    def record_torques(self, arg1: typing.Any) -> None:
        ...
    @property
    def rtol(self) -> typing.Any:
        """
        CVODE's relative tolerance
        """
    @rtol.setter
    def rtol(self, arg1: typing.Any) -> None:
        ...
    @property
    def t0(self) -> typing.Any:
        """
        start time
        """
    @t0.setter
    def t0(self, arg1: typing.Any) -> None:
        ...
    @property
    def t_end(self) -> typing.Any:
        """
        end time, after t0 (Python and run files: the task's end when left out)
        """
    @t_end.setter
    def t_end(self, arg1: typing.Any) -> None:
        ...
class Limits:
    """
    Actuator and joint limits of the simulated arm: the applied torque is saturated at tau_max, joints meet stops at q_min and q_max (spring-dampers or impacts), joint velocities beyond qd_max are reported.
    
    Keywords: the fields of nrplanar.catalog.entry('limits', 'limits'); a vector left out (None) is no limit.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: Limits) -> bool:
        ...
    def __init__(self, *, tau_max: numpy.typing.ArrayLike = None, q_min: numpy.typing.ArrayLike = None, q_max: numpy.typing.ArrayLike = None, qd_max: numpy.typing.ArrayLike = None, stop: str = 'spring', stop_stiffness: float = 10000.0, stop_damping: float = 50.0, restitution: float = 0.5, rest_velocity: float = 0.001) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def q_max(self) -> typing.Any:
        """
        upper joint stops, each above its q_min
        """
    @q_max.setter
    def q_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def q_min(self) -> typing.Any:
        """
        lower joint stops
        """
    @q_min.setter
    def q_min(self, arg1: typing.Any) -> None:
        ...
    @property
    def qd_max(self) -> typing.Any:
        """
        joint velocity limits: crossings are reported as events, not enforced
        """
    @qd_max.setter
    def qd_max(self, arg1: typing.Any) -> None:
        ...
    @property
    def rest_velocity(self) -> typing.Any:
        """
        impact stops: a joint that rebounds slower than this rests on its stop until it is pulled away
        """
    @rest_velocity.setter
    def rest_velocity(self, arg1: typing.Any) -> None:
        ...
    @property
    def restitution(self) -> typing.Any:
        """
        coefficient of restitution of the impact stops
        """
    @restitution.setter
    def restitution(self, arg1: typing.Any) -> None:
        ...
    @property
    def stop(self) -> typing.Any:
        """
        how a joint meets its stop: spring (a stiff spring-damper) or impact
        """
    @stop.setter
    def stop(self, arg1: typing.Any) -> None:
        ...
    @property
    def stop_damping(self) -> typing.Any:
        """
        damping of the spring stops (it never pulls)
        """
    @stop_damping.setter
    def stop_damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def stop_stiffness(self) -> typing.Any:
        """
        stiffness of the spring stops
        """
    @stop_stiffness.setter
    def stop_stiffness(self, arg1: typing.Any) -> None:
        ...
    @property
    def tau_max(self) -> typing.Any:
        """
        torque limits |tau_i| <= tau_max_i: the applied torque is saturated
        """
    @tau_max.setter
    def tau_max(self, arg1: typing.Any) -> None:
        ...
class Contact:
    """
    Compliant contact of the tip (a ball of radius radius) or of every link (capsules) with the obstacles: Hunt-Crossley normal force F_n = delta^p max(0, k + lambda deltad), never pulling, and Coulomb friction through an elastic bristle that sticks while |k_t z + c_t v_t| < mu F_n and slides with |F_t| = mu F_n.
    
    Arguments: the fields of nrplanar.catalog.entry('contact', 'contact'), in order (Contact(stiffness, damping, friction)) or as keywords; simulate(..., obstacles=[...], contact=Contact(...)).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: Contact) -> bool:
        ...
    def __init__(self, stiffness: float = 10000.0, damping: float = 100000.0, friction: float = 0.3, exponent: float = 1.0, tangential_stiffness: float = 10000.0, tangential_damping: float = 100.0, radius: float = 0.01, links: bool = False) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def damping(self) -> typing.Any:
        """
        Hunt-Crossley damping lambda (lambda / k is the 3 alpha / 2 of Hunt and Crossley)
        """
    @damping.setter
    def damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def exponent(self) -> typing.Any:
        """
        exponent p of the penetration (1: linear spring, 1.5: Hertz)
        """
    @exponent.setter
    def exponent(self, arg1: typing.Any) -> None:
        ...
    @property
    def friction(self) -> typing.Any:
        """
        Coulomb friction coefficient mu: the contact slides at |F_t| = mu F_n
        """
    @friction.setter
    def friction(self, arg1: typing.Any) -> None:
        ...
    @property
    def links(self) -> typing.Any:
        """
        every link touches as a capsule of this radius (false: the tip ball alone)
        """
    @links.setter
    def links(self, arg1: typing.Any) -> None:
        ...
    @property
    def radius(self) -> typing.Any:
        """
        radius of the ball at the tip, and of the links' capsules (> 0 to press on a wall)
        """
    @radius.setter
    def radius(self, arg1: typing.Any) -> None:
        ...
    @property
    def stiffness(self) -> typing.Any:
        """
        normal stiffness k of F_n = delta^p (k + lambda deltad)
        """
    @stiffness.setter
    def stiffness(self, arg1: typing.Any) -> None:
        ...
    @property
    def tangential_damping(self) -> typing.Any:
        """
        damping c_t of the friction bristle; c_t / k_t is its relaxation time
        """
    @tangential_damping.setter
    def tangential_damping(self, arg1: typing.Any) -> None:
        ...
    @property
    def tangential_stiffness(self) -> typing.Any:
        """
        stiffness k_t of the friction bristle: it sticks within |z| < mu F_n / k_t of its anchor
        """
    @tangential_stiffness.setter
    def tangential_stiffness(self, arg1: typing.Any) -> None:
        ...
class Collision:
    """
    How the links meet the obstacles: every link is a capsule of radius link_radius about its centre line, for the clearance the Result records and the collisions that end a run.
    
    Keywords: the fields of nrplanar.catalog.entry('collision', 'collision'); simulate(..., obstacles=[...], link_radius=...) makes one.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: Collision) -> bool:
        ...
    def __init__(self, *, link_radius: float = 0.0) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def link_radius(self) -> typing.Any:
        """
        every link is a capsule of this radius about its centre line
        """
    @link_radius.setter
    def link_radius(self, arg1: typing.Any) -> None:
        ...
class Cost:
    """
    The cost of a run that a gradient differentiates: the weights of the tracking error's, the torques' and the actuators' mechanical energy's integrals, of a criterion's integral and of the final tracking error.
    
    Keywords: the fields of nrplanar.catalog.entry('cost', 'cost'), each 0 by default; nrplanar.gradient(run, {'tracking': 1e6}, ...) makes one.
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: Cost) -> bool:
        ...
    def __init__(self, *, tracking: float = 0.0, effort: float = 0.0, energy: float = 0.0, criterion: float = 0.0, terminal: float = 0.0) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def criterion(self) -> typing.Any:
        """
        weight of the integral of the run's criterion w(q) over the run [s [w]]; negative to climb w
        """
    @criterion.setter
    def criterion(self, arg1: typing.Any) -> None:
        ...
    @property
    def effort(self) -> typing.Any:
        """
        weight of the integral of |tau|^2 over the run (the commanded torques) [N^2 m^2 s]
        """
    @effort.setter
    def effort(self, arg1: typing.Any) -> None:
        ...
    @property
    def energy(self) -> typing.Any:
        """
        weight of the joints' mechanical work, the integral of sum_i |tau_i qd_i| over the run [J]
        """
    @energy.setter
    def energy(self, arg1: typing.Any) -> None:
        ...
    @property
    def terminal(self) -> typing.Any:
        """
        weight of |x_ref - x|^2 at the run's end [m^2]
        """
    @terminal.setter
    def terminal(self, arg1: typing.Any) -> None:
        ...
    @property
    def tracking(self) -> typing.Any:
        """
        weight of the integral of |x_ref - x|^2 over the run [m^2 s]
        """
    @tracking.setter
    def tracking(self, arg1: typing.Any) -> None:
        ...
class ForceSensor:
    """
    The contact force at the tip as a sensor reads it: a first-order low-pass s' = (F - s) / time_constant (a state of the simulation) and, at each sample, Gaussian noise of standard deviation noise per axis, the same for the same seed and sample.
    
    Keywords: the fields of nrplanar.catalog.entry('force_sensor', 'force_sensor'); simulate(..., contact=Contact(...), force_sensor=ForceSensor(...)).
    """
    __hash__: typing.ClassVar[None] = None
    def __eq__(self, arg0: ForceSensor) -> bool:
        ...
    def __init__(self, *, time_constant: float = 0.0, noise: float = 0.0, seed: int = 0) -> None:
        ...
    def __reduce__(self) -> tuple[typing.Any, tuple[str, str, None, dict]]:
        ...
    def __repr__(self) -> str:
        ...
    def to_dict(self) -> dict:
        """
        the settings as a dict of plain values (the keywords that rebuild them)
        """
    @property
    def noise(self) -> typing.Any:
        """
        standard deviation of the noise on each axis of a sample (0: none)
        """
    @noise.setter
    def noise(self, arg1: typing.Any) -> None:
        ...
    @property
    def seed(self) -> typing.Any:
        """
        seed of the noise: the same seed gives the same readings
        """
    @seed.setter
    def seed(self, arg1: typing.Any) -> None:
        ...
    @property
    def time_constant(self) -> typing.Any:
        """
        time constant of the low-pass (0: none); cut-off 1 / (2 pi T) Hz
        """
    @time_constant.setter
    def time_constant(self, arg1: typing.Any) -> None:
        ...
class SimulationError(RuntimeError):
    """
    A simulation that could not reach t_end: .time, .flag (CVODE's, 0 if the failure came from outside the solver), .solver_message and .partial_result (everything recorded up to the failure).
    """
class CollisionError(SimulationError):
    """
    A link touched an obstacle (a SimulationError): .link (0-based), .obstacle (its index), .point (2,) [m] on the link, .time, and .partial_result up to the contact.
    """
class SimulationResult:
    """
    The native record of a simulation; nrplanar.simulate wraps it in an nrplanar.Result.
    """
    def __len__(self) -> int:
        ...
    def __repr__(self) -> str:
        ...
    @property
    def clearance(self) -> numpy.ndarray:
        """
        smallest distance between the arm and the obstacles [m] (T,); (0,) without obstacles
        """
    @property
    def contact_energy(self) -> numpy.ndarray:
        """
        from t0 [J] (T, 4): work on the arm of the normal forces, of the friction forces, energy dissipated by the contact, and the energy it stores now; the first two sum to -(stored - stored at t0) - dissipated
        """
    @property
    def contact_force(self) -> numpy.ndarray:
        """
        total force the environment applies to the arm [N] (T, 2); (0, 0) without a contact
        """
    @property
    def contact_pair_force(self) -> numpy.ndarray:
        """
        pair i's force on the arm in columns 2i, 2i+1 [N] (T, 2P)
        """
    @property
    def contact_point(self) -> numpy.ndarray:
        """
        contact pair i's point in columns 2i, 2i+1 [m] (T, 2P), NaN while apart; P = pairs (elements x obstacles)
        """
    @property
    def contact_state(self) -> numpy.ndarray:
        """
        pair i's state: 0 apart, 1 stick, 2 slip (T, P)
        """
    @property
    def error(self) -> numpy.ndarray:
        """
        task error x_ref - x [m] (T, 2), NaN without a task
        """
    @property
    def error_sensitivity(self) -> dict:
        """
        the task error's sensitivities d(x_ref - x)(t)/dp by parameter name, each (T, 2, size) (a copy); empty without sensitivities or without a task
        """
    @property
    def events(self) -> list:
        """
        what happened on the way, in time order: dicts with time [s], kind, index (joint or link), other (the obstacle of a collision or contact), value (the energy an impact lost [J], a contact's d delta/dt at onset and release [m/s], F_n at stick and slip [N])
        """
    @property
    def measured_force(self) -> numpy.ndarray:
        """
        the tip force the controller was given [N] (T, 2): the contact's, or the force sensor's reading; (0, 0) without a contact
        """
    @property
    def q(self) -> numpy.ndarray:
        """
        joint angles [rad] (T, n)
        """
    @property
    def qd(self) -> numpy.ndarray:
        """
        joint velocities [rad/s] (T, n)
        """
    @property
    def qdd(self) -> numpy.ndarray:
        """
        joint accelerations [rad/s^2] (T, n); (T, 0) in a kinematic run
        """
    @property
    def sensitivity(self) -> dict:
        """
        forward sensitivities d[q, qd](t)/dp by parameter name, each (T, 2n, size) (a copy); empty without
        """
    @property
    def signals(self) -> dict:
        """
        what the built-in controller reports after each call (its signals), by name, each (T,) (a copy); empty for a controller without any, a Python controller, or record_torques=False
        """
    @property
    def stats(self) -> dict:
        """
        the solver's counters (dict)
        """
    @property
    def t(self) -> numpy.ndarray:
        """
        output times [s] (T,)
        """
    @property
    def tau(self) -> numpy.ndarray:
        """
        joint torques [N m] (T, n); (T, 0) in a kinematic run
        """
    @property
    def tau_applied(self) -> numpy.ndarray:
        """
        torques after saturation [N m] (T, n); (T, 0) without torque limits
        """
    @property
    def tau_sensitivity(self) -> dict:
        """
        the commanded torques' sensitivities d tau(t)/dp by parameter name, each (T, n, size) (a copy); empty without sensitivities or with record_torques=False
        """
    @property
    def x(self) -> numpy.ndarray:
        """
        tip position [m] (T, 2)
        """
    @property
    def x_ref(self) -> numpy.ndarray:
        """
        reference position [m] (T, 2), NaN without a task
        """
    @property
    def xd(self) -> numpy.ndarray:
        """
        tip velocity [m/s] (T, 2)
        """
    @property
    def xd_ref(self) -> numpy.ndarray:
        """
        reference velocity [m/s] (T, 2), NaN without a task
        """
class Identification:
    """
    The least-squares estimate of the base parameters (nrplanar.identify).
    """
    def __repr__(self) -> str:
        ...
    @property
    def condition(self) -> float:
        """
        condition number of the stacked regressor W with unit-norm columns
        """
    @property
    def covariance(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
        """
        sigma^2 (W^T W)^-1 (p, p)
        """
    @property
    def names(self) -> list[str]:
        """
        base parameter names (p), as parameter_names(model)
        """
    @property
    def samples(self) -> int:
        """
        number of samples k
        """
    @property
    def sigma(self) -> float:
        """
        residual standard deviation [N m]
        """
    @property
    def std_error(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        standard errors (p,), sqrt(diag(covariance))
        """
    @property
    def theta(self) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
        """
        estimates (p,) [kg m^2, kg m, N m s/rad]
        """
class InfeasiblePathError(ParameterError):
    """
    Limits that a path cannot meet: .field the limit at fault ('tau_max', 'qdd_max', or 'path'), .index the joint (None: no single joint), .s the path parameter and .grid_index the grid point where it fails.
    """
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
class TimedPath:
    """
    A time-optimal motion at any time: the joint path q(s) with the timing s(t) of its TimeOptimalResult, waiting at the start before t0 and at the end after duration. Called with t [s] it gives the tip reference (x, xd, xdd), so it can be simulate()'s task.
    """
    def __call__(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[2, 1]"]]:
        """
        the tip reference at t [s]: (x [m], xd [m/s], xdd [m/s^2]), each (2,)
        """
    def __init__(self, model: Model, path: JointPath, result: TimeOptimalResult, t0: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> None:
        ...
    def joint_reference(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"], typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]]:
        """
        the joint reference at t [s]: (q [rad], qd [rad/s], qdd [rad/s^2]), each (n,)
        """
    def path_state(self, t: typing.SupportsFloat | typing.SupportsIndex) -> tuple[float, float, float]:
        """
        (s, s_dot, s_ddot) at t [s]
        """
    @property
    def duration(self) -> float:
        """
        end time of the motion, t0 + the traversal time [s]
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
def _build(group: str, name: str, model: typing.Any, params: dict) -> typing.Any:
    """
    Build a kind's native object from its parameters (a dict of keywords).
    """
def _catalog() -> list:
    """
    Every kind's table: a list of dicts (group, name, title, summary, fields, signals).
    """
def _check(group: str, name: str, n: typing.SupportsInt | typing.SupportsIndex, params: dict) -> dict:
    """
    Check a kind's parameters for an arm of n joints (-1: unknown) without building anything; returns them with the defaults filled in.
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
def adjoint_gradient(model: Model, controller: typing.Any, task: typing.Any, q0: typing.Any, qd0: typing.Any, options: typing.Any, wrt: collections.abc.Sequence[str], weights: Cost, integrand: typing.Any = None, criterion: typing.Any = None, obstacles: typing.Any = None, collision: typing.Any = None, cancel: typing.Any = None) -> dict:
    """
    A dynamic run's cost and its gradient by the adjoint method; returns a dict.
    
    nrplanar.gradient(run, cost, wrt, method="adjoint") is the function to call. Here: model, controller, task (built-in),
    q0, qd0, options (SolverOptions), wrt (parameter names, as simulate's sensitivities), weights (Cost), integrand (None
    or a callable (t, q, qd, tau, e) -> (l, dl/dq, dl/dqd, dl/dtau, dl/de) at one instant), criterion (None or a built-in
    criterion w(q): its name, a table or a Criterion, whose integral the criterion weight weighs), obstacles, collision,
    cancel. The dict: value, terms (tracking, effort, energy, terminal, criterion, user), gradient (by name, each (size,)), backward (the backward
    integration's counters), result (the forward run's record).
    """
def base_map(model: Model, *, friction: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, n]"]:
    """
    The linear map K (pb, p) from the standard to the base parameters: base = K @ standard, and
    regressor(standard=True) == regressor() @ K. It depends on the lengths L only.
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j).
    """
def base_parameters(model: Model, *, friction: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The base parameters theta (p,) of the model, with regressor(model, q, qd, qdd) @ theta == rnea.
    
    ZZR_i = I_i + m_i Lc_i^2 + L_i^2 M_i+ [kg m^2] and MXR_i = m_i Lc_i + L_i M_i+ [kg m] (M_i+: the mass outboard of
    joint i+1, load included; MXR_0 only with gravity), then the friction entries [N m s/rad]. Names: parameter_names.
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j). ValueError when B has entries the layout leaves out.
    """
def center_of_mass(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> numpy.typing.NDArray[numpy.float64]:
    """
    Centre of mass of all links and the tip load [m] (2,). q (n,) joint angles [rad].
    Raises ValueError for a massless arm.
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def clearance(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], obstacles: typing.Any, link_radius: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> tuple[typing.Any, numpy.typing.NDArray[numpy.float64]]:
    """
    Clearance of the arm: the smallest signed distance between any link and any obstacle, and its gradient.
    
    q (n,) joint angles [rad]; obstacles: a list of nrplanar.Circle(center, radius), Segment(a, b) and
    Polygon(vertices) (convex, either way round) [m], or of dicts with their fields and the kind: {"kind": "circle",
    "center": [x, y], "radius": r}, ...; link_radius: every link is a capsule of this radius [m] >= 0.
    Returns (d, grad): d [m] the distance between the nearest link and obstacle, negative when they overlap (minus the
    length of the shortest translation that separates them), +inf without obstacles; grad (n,) dd/dq [m/rad].
    Batch: q of shape (k, n) gives d (k,) and grad (k, n), computed in C++ without the GIL.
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
def criterion_derivatives(criterion: typing.Any, model: typing.Any, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64, "[m, n]"], wrt: collections.abc.Sequence[str] = []) -> tuple:
    """
    A criterion's w(q) and its exact derivatives at samples; returns (w, dw/dq, {name: dw/dtheta}).
    
    criterion: a name, a table {kind = ..., ...} or a Criterion; model: the arm whose parameters theta enter w; q: (T, n)
    [rad]; wrt: names, of which the arm's (L, Lc, m, I, B, m_load, g0) get dw/dtheta (T, size) at fixed q. w: (T,), dw/dq:
    (T, n). The gradient's forward route uses it for the criterion term.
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
def identify(model: Model, q: typing.Any, qd: typing.Any = None, qdd: typing.Any = None, tau: typing.Any = None, *, friction: typing.Any = None) -> Identification:
    """
    Least-squares identification of the base parameters from k samples of a run: returns an Identification.
    
    q, qd, qdd, tau: arrays (k, n) of joint angles [rad], velocities [rad/s], accelerations [rad/s^2] and measured
    torques [N m]; or q = a Result of nrplanar.simulate (its q, qd, qdd, tau are used). Only model.L and model.g0 are
    used (known geometry). The estimate minimises |W theta - y| over the stacked regressor W (kn, p); the standard
    errors are sqrt(diag(sigma^2 (W^T W)^-1)) with the residual variance sigma^2 (independent torque errors of equal
    variance). Raises ExcitationError (a ValueError) naming the base parameters that the samples do not identify, and
    ValueError for a wrong shape, a non-finite sample or too few samples.
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j).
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
def joint_torques(model: Model, q: typing.Any, force: typing.Any, link: typing.SupportsInt | typing.SupportsIndex = -1, along: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The joint torques tau = J_p(q)^T F [N m] (n,) that the force F [N] (2,) applied at a point of the arm
    produces: the point on link `link` (0..n-1; -1 the last) at `along` [m] from its joint (None: the link's end, so
    the default is the tip). With F the force the environment applies to the arm, an arm at rest balances
    g(q) = tau_motors + joint_torques(model, q, F).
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
def parameter_names(model: Model, *, friction: typing.Any = None, standard: bool = False) -> list[str]:
    """
    Names of the base (or, standard=True, the standard) parameters, in the order of the columns of regressor:
    'ZZR[0]', ..., 'MXR[0]', ..., 'B[0,0]', ... (standard: 'ZZ[i]', 'MX[i]', 'M[i]', 'm_load', 'B[i,j]'); 0-based links.
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j).
    """
def potential_energy(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64]) -> typing.Any:
    """
    Potential energy g0 (sum m_i y_ci + m_load y_tip) [J] (float), zero at the base height. q (n,) [rad].
    Batch: any argument of shape (k, n) gives a leading axis of k on every output, computed in C++ without the GIL.
    """
def regressor(model: Model, q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], qdd: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, friction: typing.Any = None, standard: bool = False) -> numpy.typing.NDArray[numpy.float64]:
    """
    The regressor Y (n, p): tau = Y @ theta = rnea(model, q, qd, qdd), O(n^2).
    
    By default the base (minimal, identifiable) parameters theta = base_parameters(model), p = 2n (2n - 1 for g0 = 0)
    plus the friction entries; standard=True gives the standard parameters theta = standard_parameters(model),
    p = 3n + 1 plus friction. Columns in the order of parameter_names(model). Only model.L, model.g0 and n enter Y.
    q (n,) joint angles [rad]; qd (n,) joint velocities [rad/s]; qdd (n,) joint accelerations [rad/s^2].
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j).
    Batch: any argument of shape (k, n) gives Y of shape (k, n, p), computed in C++ without the GIL.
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
def simulate(model: Model, controller: typing.Any, task: typing.Any, q0: typing.Any, qd0: typing.Any, options: typing.Any, observer: typing.Any = None, limits: typing.Any = None, obstacles: typing.Any = None, collision: typing.Any = None, cancel: typing.Any = None, contact: typing.Any = None, sensitivities: collections.abc.Sequence[str] = [], exact_jacobian: bool = False, force_sensor: typing.Any = None) -> SimulationResult:
    """
    Dynamic closed-loop simulation with CVODE; returns the native record.
    
    nrplanar.simulate() is the function to call: it fills in defaults, accepts the options as keywords and returns an
    nrplanar.Result. Here: model, controller (a built-in controller or a callable (t, q, qd) -> tau), task (None, a
    built-in task or a callable t -> (x, xd, xdd)), q0 [rad] (n,), qd0 [rad/s] (n,), options (SolverOptions),
    observer (None or a callable (t, q, x, steps, contact) -> bool called after every output sample, contact None or
    the pairs' (points, forces), each (P, 2); False stops the run),
    limits (None or a Limits), obstacles (None or a list), collision (None or a Collision: the links' capsules), cancel
    (None or a threading.Event: set, it stops the run within milliseconds, as Ctrl-C does), contact (None or a
    Contact: the obstacles become surfaces the arm presses and slides on), sensitivities (names of parameters: the
    record's .sensitivity then holds d[q, qd]/dp for each), exact_jacobian (Newton's Jacobian from AutoDiff); both need
    a built-in controller and task; force_sensor (None or a ForceSensor: what the controller measures of the contact
    force at the tip).
    """
def simulate_kinematic(model: Model, controller: typing.Any, task: typing.Any, q0: typing.Any, options: typing.Any, observer: typing.Any = None, limits: typing.Any = None, obstacles: typing.Any = None, collision: typing.Any = None, cancel: typing.Any = None, contact: typing.Any = None, force_sensor: typing.Any = None) -> SimulationResult:
    """
    Kinematic closed-loop simulation (state q, input qd); returns the native record.
    
    controller: a kinematic built-in controller (ClikControl) or a callable (t, q) -> qd; the rest as for simulate.
    """
def standard_parameters(model: Model, *, friction: typing.Any = None) -> typing.Annotated[numpy.typing.NDArray[numpy.float64], "[m, 1]"]:
    """
    The standard parameters theta (p,), with regressor(model, q, qd, qdd, standard=True) @ theta == rnea.
    
    ZZ_i = I_i + m_i Lc_i^2 [kg m^2], MX_i = m_i Lc_i [kg m], M_i = m_i [kg], m_load [kg], then the friction entries.
    friction: which friction entries are parameters: None (those of model.B), 'none', 'diagonal' (B_ii) or 'full'
    (B_ij, i <= j).
    """
def time_optimal(model: Model, s: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], Q: typing.Annotated[numpy.typing.ArrayLike, numpy.float64], *, qd_max: typing.Any = None, qdd_max: typing.Any = None, tau_max: typing.Any = None, grid: typing.SupportsInt | typing.SupportsIndex = 1000, discretization: str = 'interpolation', sd_start: typing.SupportsFloat | typing.SupportsIndex = 0.0, sd_end: typing.SupportsFloat | typing.SupportsIndex = 0.0) -> TimeOptimalResult:
    """
    The fastest motion along the joint path through the waypoints Q (k, n) at s (k,), increasing, under
    per-joint limits |qd| <= qd_max [rad/s], |qdd| <= qdd_max [rad/s^2], |tau| <= tau_max [N m] (None: no limit; tau
    through the model, friction included), from rest to rest (sd_start, sd_end), by reachability analysis (TOPP-RA).
    
    The path is the not-a-knot cubic spline through the waypoints (scipy.interpolate.CubicSpline's default); the grid
    has `grid` intervals, uniform in s. discretization: "interpolation" (limits at both ends of every interval) or
    "collocation" (at its start). Raises InfeasiblePathError (a ParameterError with .field, .index, .s, .grid_index) where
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
__version__: str = '0.1.0'
