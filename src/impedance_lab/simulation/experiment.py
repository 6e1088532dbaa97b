"""What one run is: the parts of the experiment, its divergence bounds and its run meta.

Both engines take an :class:`Experiment`: :func:`~impedance_lab.simulation.simulator.simulate`
(the Python loop, the readable specification) and
:func:`~impedance_lab.simulation.compiled.simulate_compiled` (the compiled loop). Neither imports
the other, and this module imports neither: :func:`impedance_lab.simulation.engines.run` picks
one, and :meth:`Experiment.run` calls it (the ``impedance_lab.simulation`` package installs
it, see :data:`RUNNER`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any

import numpy as np

from ..controllers.controller import Controller
from ..environment import ForceSensorModel, SensorChain
from ..outer_loop import HybridImpedance
from ..robot.model import RobotModel
from ..trajectories import ForceProfile, PositionProfile
from .plant import Plant

if TYPE_CHECKING:
    from .result import Result

__all__ = [
    "DivergenceLimits",
    "Experiment",
    "applied_joint_friction",
    "disturbance_columns",
    "run_meta",
]


@dataclass(frozen=True)
class DivergenceLimits:
    """Bounds beyond which a run is declared diverged.

    Attributes:
        max_joint_speed: Largest |q̇_i| allowed [rad/s].
        max_torque: Largest |τ_i| allowed [N·m].
        min_singular_value: Smallest singular value of J allowed [m/rad]; 0 disables the check.
        joint_limits: Stop (status ``stopped``) when a joint leaves its URDF range.
    """

    max_joint_speed: float = 50.0
    max_torque: float = 1.0e5
    min_singular_value: float = 1.0e-3
    joint_limits: bool = True


@dataclass
class Experiment:
    """Everything one run needs; usually built from YAML by :mod:`impedance_lab.config`.

    Attributes:
        plant: The simulated arm and wall.
        controller_robot: The model the controller believes (kinematics for the loop).
        controller: The inner-loop controller.
        outer_loop: The hybrid impedance target generator.
        position_profile: x_d(t).
        force_profile: f_d(t) [N].
        push_direction: d, direction of f_e in task coordinates, shape (n,).
        sensor: Force sensor.
        q0: Initial configuration [rad | m], Pinocchio's q, shape (nq,) (a continuous joint
            as (cos θ, sin θ); equal to the joint angles for revolute/prismatic arms).
        dq0: Initial joint velocities [rad/s], shape (nv,).
        dt: Control period T_s [s].
        duration: Length of the run T [s].
        limits: Divergence bounds.
        name: Label of the run.
        actuator: Actuator model between the controller's τ and the plant (None: ideal).
        engine: ``compiled`` (the C++ loop of :mod:`.compiled` when every part has a
            ``to_compiled``, else the Python loop of :mod:`.simulator`) or ``python`` (always
            the Python loop).
        compile_cache: Values the compiled engine may reuse between the experiments of one
            group (:mod:`impedance_lab.config.groups`: they share every part but the
            controller and the outer loop); None: nothing reused.
        whole: With a compile cache, builds this experiment whole (no part shared), for a
            run the compiled engine cannot take (the Python loop steps the parts it runs).
    """

    plant: Plant
    controller_robot: RobotModel
    controller: Controller
    outer_loop: HybridImpedance
    position_profile: PositionProfile
    force_profile: ForceProfile
    push_direction: np.ndarray
    sensor: ForceSensorModel
    q0: np.ndarray
    dq0: np.ndarray
    dt: float
    duration: float
    limits: DivergenceLimits = DivergenceLimits()
    name: str = "run"
    actuator: Any = None
    engine: str = "compiled"
    compile_cache: dict | None = field(default=None, repr=False, compare=False)
    whole: Callable[[], Experiment] | None = field(default=None, repr=False, compare=False)

    @property
    def steps(self) -> int:
        """N = T / T_s control periods (N + 1 samples)."""
        return round(self.duration / self.dt)

    def run(self, observer: Callable[[float, np.ndarray, float], None] | None = None) -> Result:
        """Simulate on the chosen engine: :func:`impedance_lab.simulation.engines.run`.

        ``result.meta["engine"]`` records which loop ran, and why Python when compiled was
        asked for but a part of the experiment has no ``to_compiled``.
        """
        return RUNNER[0](self, observer)


#: The engine-choosing ``run(experiment, observer)``, installed by
#: :mod:`impedance_lab.simulation.engines` (imported with the ``impedance_lab.simulation``
#: package, so always there): this module imports no engine.
RUNNER: list[Callable[..., Result]] = []


def applied_joint_friction(robot: RobotModel, friction: Any) -> dict[str, dict]:
    """What joint friction the plant applies, per joint name of the (reduced) plant model:
    ``viscous`` b [N·m·s/rad | N·s/m], ``coulomb`` τ_c [N·m | N] and ``source`` (``config``
    for ``robot.joint_friction``, ``urdf`` for the URDF's ``<dynamics>``, ``none``)."""
    model = robot.model
    out: dict[str, dict] = {}
    for j in range(1, model.njoints):
        i, n = model.joints[j].idx_v, model.joints[j].nv
        if friction is None:
            b, c, src = [0.0] * n, [0.0] * n, ["none"] * n
        else:
            b = [float(x) for x in friction.viscous[i : i + n]]
            c = [float(x) for x in friction.coulomb[i : i + n]]
            src = list(friction.sources[i : i + n]) if friction.sources else ["config"] * n
        one = n == 1
        out[model.names[j]] = {
            "viscous": b[0] if one else b,
            "coulomb": c[0] if one else c,
            "source": src[0] if one else src,
        }
    return out


def disturbance_columns(exp: Experiment, t: np.ndarray) -> dict[str, np.ndarray]:
    """The external wrenches of ``exp``'s plant at the sample times ``t`` [s], one column per
    disturbance, frame and axis: ``dist<i>_<frame>_f{x,y,z}`` [N], ``…_m{x,y,z}`` [N·m]
    (the same for both engines: f(t), m(t) depend on time alone)."""
    cols: dict[str, np.ndarray] = {}
    for i, push in enumerate(exp.plant.disturbances):
        w = push.sample(t)  # [N, N·m], (K+1, 6)
        for j, axis in enumerate(("fx", "fy", "fz", "mx", "my", "mz")):  # [N] then [N·m]
            cols[f"dist{i + 1}_{push.frame}_{axis}"] = w[:, j]
    return cols


def run_meta(exp: Experiment) -> dict:
    """The Result's ``meta`` of a run of ``exp``: its name, the faults and friction models in
    it (one line each), the disturbances on the plant (one line each), the joint friction
    applied and the controller's facts; the same whichever engine runs it. Built from the
    parts' own ``describe()`` (a sensor or actuator chain, the contact law, each disturbance)
    and the controller's ``info()``."""
    plant, wall = exp.plant, exp.plant.wall
    meta: dict = {"name": exp.name}
    faults = []
    if isinstance(exp.sensor, SensorChain):  # the build chains a sensor with its faults
        faults.append(f"sensor: {exp.sensor.describe()}")
    if exp.actuator is not None:
        faults.append(f"actuator: {exp.actuator.describe()}")
    if plant.joint_friction is not None:
        jf = plant.joint_friction
        origin = " (the URDF's <dynamics>)" if "urdf" in jf.sources else ""
        faults.append(
            f"joint friction{origin}: viscous {jf.viscous.tolist()} N·m·s/rad, coulomb "
            f"{jf.coulomb.tolist()} N·m"
        )
    contact = wall.describe()["meta"] if wall is not None else {}
    if "surface" in contact:
        meta["surface"] = contact["surface"]
    faults.extend(contact.get("faults", []))
    if faults:
        meta["faults"] = faults
    if plant.disturbances:  # pushes on the plant: not faults, listed apart
        meta["disturbances"] = [push.describe() for push in plant.disturbances]
    meta["joint_friction"] = applied_joint_friction(plant.robot, plant.joint_friction)
    describe = getattr(plant, "describe", None)  # MuJoCo's plant: its version and meshes
    if describe is not None:
        meta["plant"] = describe()
    info = exp.controller.info()
    if info:
        meta["controller_info"] = info
    return meta
