"""The plant, the outer loop and the closed loop."""

from collections.abc import Sequence
import enum
from typing import Annotated

import numpy
from numpy.typing import NDArray

import impedance_lab._engine.controllers
import impedance_lab._engine.robot
import impedance_lab._engine.stages


class PlantOptions:
    def __init__(self) -> None: ...

    @property
    def substeps(self) -> int:
        """RK4 steps per control period [-]"""

    @substeps.setter
    def substeps(self, arg: int, /) -> None: ...

class Plant:
    """simulation/plant.py: the arm, its contact law, RK4."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, contact: impedance_lab._engine.stages.ContactLaw | None, joint_forces: Sequence[impedance_lab._engine.stages.JointForce], options: PlantOptions, wrenches: Sequence[impedance_lab._engine.stages.ExternalWrench] = []) -> None: ...

class OuterLoopOptions:
    def __init__(self) -> None: ...

    @property
    def M_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the desired inertia per task axis (eqs. 4–7) [kg | kg·m²], (n,)"""

    @M_d.setter
    def M_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def B_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the desired damping per task axis [N·s/m | N·m·s/rad], (n,)"""

    @B_d.setter
    def B_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def K_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the desired stiffness per task axis [N/m | N·m/rad], (n,)"""

    @K_d.setter
    def K_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def selection(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """S, the projector on the force-controlled subspace [-], (n, n)"""

    @selection.setter
    def selection(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def turning(self) -> bool:
        """S turns with the surface's normal each period (a curved surface) [-]"""

    @turning.setter
    def turning(self, arg: bool, /) -> None: ...

class OuterLoop:
    """outer_loop.py HybridImpedance, eqs. 4–7."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, dt: float, options: OuterLoopOptions) -> None: ...

    def state(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """x_t, ẋ_t, as HybridImpedance.state()."""

    def set_state(self, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> None: ...

class Tables:
    """x_d(t), f_d(t) tabulated at the samples."""

    def __init__(self) -> None: ...

    @property
    def x_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """x_d at the samples [m | rad], (N + 1, n)"""

    @x_d.setter
    def x_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def dx_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """ẋ_d at the samples [m/s | rad/s], (N + 1, n)"""

    @dx_d.setter
    def dx_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def ddx_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """ẍ_d at the samples [m/s² | rad/s²], (N + 1, n)"""

    @ddx_d.setter
    def ddx_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def f_d(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the desired normal force at the samples [N], (N + 1,)"""

    @f_d.setter
    def f_d(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def push_direction(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """d, the direction of f_e in task coordinates [-], (n,)"""

    @push_direction.setter
    def push_direction(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class Limits:
    """Divergence bounds and joint ranges."""

    def __init__(self) -> None: ...

    @property
    def max_joint_speed(self) -> float:
        """a run diverges above this |q̇| [rad/s]"""

    @max_joint_speed.setter
    def max_joint_speed(self, arg: float, /) -> None: ...

    @property
    def max_torque(self) -> float:
        """a run diverges above this |τ| [N·m]"""

    @max_torque.setter
    def max_torque(self, arg: float, /) -> None: ...

    @property
    def min_singular_value(self) -> float:
        """
        a run stops below this smallest singular value of J [m/rad] (0: no check)
        """

    @min_singular_value.setter
    def min_singular_value(self, arg: float, /) -> None: ...

    @property
    def check_joint_limits(self) -> bool:
        """stop a run that leaves a joint's range [-]"""

    @check_joint_limits.setter
    def check_joint_limits(self, arg: bool, /) -> None: ...

    @property
    def lower(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the lower ends of q's coordinates [rad | m], (nq,)"""

    @lower.setter
    def lower(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def upper(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """the upper ends of q's coordinates [rad | m], (nq,)"""

    @upper.setter
    def upper(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def limited(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]:
        """
        1 where a coordinate's range binds (never a continuous joint's) [-], (nq,)
        """

    @limited.setter
    def limited(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

class StopKind(enum.Enum):
    """Why a run ended."""

    ok = 0

    singular = 1

    torque_nonfinite = 2

    torque_bound = 3

    state_nonfinite = 4

    speed_bound = 5

    joint_limit = 6

    interrupted = 7

class Stop:
    """How a run ended: kind, t [s], joint, value, q [rad]."""

    @property
    def kind(self) -> StopKind: ...

    @kind.setter
    def kind(self, arg: StopKind, /) -> None: ...

    @property
    def t(self) -> float: ...

    @t.setter
    def t(self, arg: float, /) -> None: ...

    @property
    def joint(self) -> int: ...

    @joint.setter
    def joint(self, arg: int, /) -> None: ...

    @property
    def value(self) -> float: ...

    @value.setter
    def value(self, arg: float, /) -> None: ...

    @property
    def q(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @q.setter
    def q(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

class Loop:
    """The parts of one run, composed."""

    def __init__(self) -> None: ...

    @property
    def steps(self) -> int: ...

    @steps.setter
    def steps(self, arg: int, /) -> None: ...

    @property
    def dt(self) -> float: ...

    @dt.setter
    def dt(self, arg: float, /) -> None: ...

    @property
    def q0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @q0.setter
    def q0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def dq0(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @dq0.setter
    def dq0(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def plant(self) -> Plant: ...

    @plant.setter
    def plant(self, arg: Plant, /) -> None: ...

    @property
    def robot(self) -> impedance_lab._engine.robot.Robot: ...

    @robot.setter
    def robot(self, arg: impedance_lab._engine.robot.Robot, /) -> None: ...

    @property
    def sensor(self) -> list[impedance_lab._engine.stages.SensorStage]: ...

    @sensor.setter
    def sensor(self, arg: Sequence[impedance_lab._engine.stages.SensorStage], /) -> None: ...

    @property
    def outer(self) -> OuterLoop: ...

    @outer.setter
    def outer(self, arg: OuterLoop, /) -> None: ...

    @property
    def controller(self) -> impedance_lab._engine.controllers.Controller: ...

    @controller.setter
    def controller(self, arg: impedance_lab._engine.controllers.Controller, /) -> None: ...

    @property
    def actuator(self) -> list[impedance_lab._engine.stages.ActuatorStage]: ...

    @actuator.setter
    def actuator(self, arg: Sequence[impedance_lab._engine.stages.ActuatorStage], /) -> None: ...

    @property
    def tables(self) -> Tables: ...

    @tables.setter
    def tables(self, arg: Tables, /) -> None: ...

    @property
    def limits(self) -> Limits: ...

    @limits.setter
    def limits(self, arg: Limits, /) -> None: ...

class Log:
    """The log of one run, one row per sample, and its stop."""

    @property
    def q(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @q.setter
    def q(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def dq(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @dq.setter
    def dq(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def tau(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @tau.setter
    def tau(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def tau_applied(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @tau_applied.setter
    def tau_applied(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def x(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @x.setter
    def x(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def dx(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @dx.setter
    def dx(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def x_t(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @x_t.setter
    def x_t(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def dx_t(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @dx_t.setter
    def dx_t(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def f_measured(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @f_measured.setter
    def f_measured(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def f_e(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @f_e.setter
    def f_e(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def f_friction(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @f_friction.setter
    def f_friction(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def push(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @push.setter
    def push(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def states(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]: ...

    @states.setter
    def states(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def controller_seconds(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    @controller_seconds.setter
    def controller_seconds(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def last(self) -> int: ...

    @last.setter
    def last(self, arg: int, /) -> None: ...

    @property
    def stop(self) -> Stop: ...

    @stop.setter
    def stop(self, arg: Stop, /) -> None: ...

    @property
    def loop_seconds(self) -> float: ...

    @loop_seconds.setter
    def loop_seconds(self, arg: float, /) -> None: ...

class Stepper:
    """One period at a time from any state (simulation/period_map.py)."""

    def __init__(self, loop: Loop, bounded: bool) -> None: ...

    @property
    def size(self) -> int: ...

    def sizes(self) -> list[int]:
        """
        The state size of the plant, controller, outer loop, each sensor and actuator stage.
        """

    def state(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]: ...

    def set_state(self, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> None: ...

    def period(self, k: int) -> bool:
        """Period k from the current state; False when it stopped."""

    def step(self, k: int, z: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """set_state(z), period(k), state()."""

def simulate(loop: Loop) -> Log:
    """
    Run the closed loop. A signal handler that raises (KeyboardInterrupt, SystemExit) stops it within 1000 periods.
    """

def simulate_batch(loops: Sequence[Loop], threads: int) -> list[Log]:
    """
    Run each loop as simulate() does, on `threads` C++ threads without the GIL; the logs in the loops' order, each equal to simulate(loop) bit for bit. The loops must share no part (prepare each experiment apart) and have compiled controllers. A signal handler that raises stops every run within 1000 periods.
    """

def mujoco_header_version() -> int:
    """
    The mjVERSION_HEADER of MuJoCo's headers the engine was built with (4002000: 4.2.0); 0: built without them (MujocoPlant then refuses to build).
    """

class MujocoPlantOptions:
    def __init__(self) -> None: ...

    @property
    def library(self) -> str:
        """the libmujoco file Python's mujoco loaded"""

    @library.setter
    def library(self, arg: str, /) -> None: ...

    @property
    def model(self) -> int:
        """mjModel* (MjModel._address) [-]"""

    @model.setter
    def model(self, arg: int, /) -> None: ...

    @property
    def data(self) -> int:
        """mjData* (MjData._address) [-]"""

    @data.setter
    def data(self, arg: int, /) -> None: ...

    @property
    def qpos(self) -> int:
        """the address of data.qpos, to check the layout [-]"""

    @qpos.setter
    def qpos(self, arg: int, /) -> None: ...

    @property
    def substeps(self) -> int:
        """MuJoCo steps per control period [-]"""

    @substeps.setter
    def substeps(self, arg: int, /) -> None: ...

    @property
    def dt(self) -> float:
        """T_s [s]"""

    @dt.setter
    def dt(self, arg: float, /) -> None: ...

    @property
    def site(self) -> int:
        """the tool site's id [-]"""

    @site.setter
    def site(self, arg: int, /) -> None: ...

    @property
    def plane(self) -> int:
        """the wall geom's id, -1 without a wall [-]"""

    @plane.setter
    def plane(self, arg: int, /) -> None: ...

    @property
    def matched(self) -> bool:
        """write the matched solref at each sample [-]"""

    @matched.setter
    def matched(self, arg: bool, /) -> None: ...

    @property
    def stiffness(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]:
        """solref[0] = −K_e(t_k)(1 − d)Â per sample, (N + 1,)"""

    @stiffness.setter
    def stiffness(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def damping(self) -> float:
        """solref[1] = −B_e(1 − d)Â"""

    @damping.setter
    def damping(self, arg: float, /) -> None: ...

    @property
    def plane_pos(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """the plane geom's position per sample [m], (N + 1, 3); 0 rows: fixed"""

    @plane_pos.setter
    def plane_pos(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

    @property
    def fixed_normal(self) -> bool:
        """n is `normal` (a plane), else n(p) [-]"""

    @fixed_normal.setter
    def fixed_normal(self, arg: bool, /) -> None: ...

    @property
    def normal(self) -> Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')]:
        """the plane's outward unit normal [-], (3,)"""

    @normal.setter
    def normal(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(3), order='C')], /) -> None: ...

    @property
    def coord_q(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]:
        """per joint, its idx_q in Pinocchio's q [-]"""

    @coord_q.setter
    def coord_q(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def coord_nq(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]:
        """per joint, its nq in Pinocchio's q (1, 2) [-]"""

    @coord_nq.setter
    def coord_nq(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def push_bodies(self) -> Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')]:
        """MuJoCo body ids of the disturbed frames [-]"""

    @push_bodies.setter
    def push_bodies(self, arg: Annotated[NDArray[numpy.int32], dict(shape=(None,), order='C')], /) -> None: ...

    @property
    def pushes(self) -> Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')]:
        """
        their (f, m) per MuJoCo step start [N, N·m], ((N + 1)·substeps, 6·bodies)
        """

    @pushes.setter
    def pushes(self, arg: Annotated[NDArray[numpy.float64], dict(shape=(None, None), order='C')], /) -> None: ...

class MujocoPlant(Plant):
    """simulation/mujoco_plant.py: MuJoCo's plant, from C++."""

    def __init__(self, robot: impedance_lab._engine.robot.Robot, contact: impedance_lab._engine.stages.ContactLaw | None, options: MujocoPlantOptions, owner: object) -> None:
        """
        `owner` holds the MjModel and MjData (kept alive as long as this plant).
        """

    def sample(self, k: int, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], dq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> tuple:
        """
        MujocoPlant.contact at t_k: (f_n [N], the force on the robot [N], its tangential part [N]), world axes.
        """

    def step(self, k: int, dt: float, q: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], dq: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], tau: Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]) -> tuple[Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')], Annotated[NDArray[numpy.float64], dict(shape=(None,), order='C')]]:
        """MujocoPlant.step from t_k over dt [s] with τ [N·m] held: (q, q̇)."""
