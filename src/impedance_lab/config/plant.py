"""The physical side of an experiment from a validated config: the robots (:mod:`.robot`), the
initial state (:mod:`.initial_state`) and the environment (:mod:`.environment`), gathered in a
:class:`PlantSetup` with the build context the rest of the build uses.

Shapes that depend on the robot are checked there, each problem under its dotted key, before
anything runs. Plug-in sections are built by their own ``from_config`` (:func:`.plugin.plugin`).
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..plugins import BuildContext
from .environment import _wall, disturbances
from .initial_state import _initial_state, _null_space, check_start
from .plugin import plugin
from .robot import _robots, arm_reach, joint_friction
from .schema import ExperimentConfig

__all__ = [
    "PlantSetup",
    "arm_reach",
    "build_plant",
    "check_start",
    "disturbances",
    "joint_friction",
    "plugin",
    "setup",
]


class PlantSetup(NamedTuple):
    """The physical side of an experiment, built from the robot, initial-state and
    environment sections (what a viewer needs, without controller or task).

    Attributes:
        plant_robot: The simulated robot (payload included).
        controller_robot: The model the controller believes.
        wall: The environment (None only while problems are pending).
        q0: Initial joint positions [rad], shape (nq,).
        dq0: Initial joint velocities [rad/s], shape (nv,).
    """

    plant_robot: Any
    controller_robot: Any
    wall: Any
    q0: np.ndarray | None
    dq0: np.ndarray | None


def setup(
    cfg: ExperimentConfig, source: str | None, robot_cache: Any = None
) -> tuple[PlantSetup, BuildContext]:
    """The physical side and the build context of a config (problems collected, not raised).

    Args:
        robot_cache: A :class:`~impedance_lab.robot.cache.RobotCache` the robots (and the
            IAC's base parameters) come from; None: nothing cached.
    """
    ctx = BuildContext("", None, None, cfg.simulation.dt, cfg.task.duration, [], source)
    ctx.robot_cache = robot_cache
    plant_robot, controller_robot = _robots(cfg, ctx)
    ctx.robot, ctx.plant_robot = controller_robot, plant_robot
    q0, dq0 = _initial_state(cfg, ctx, plant_robot, controller_robot)
    wall = _wall(cfg, ctx)
    if q0 is not None:
        ctx.null_space = _null_space(cfg, ctx, controller_robot, q0)
    if cfg.simulation.singularity == "damped":
        ctx.singularity_damping = cfg.simulation.singularity_damping
    return PlantSetup(plant_robot, controller_robot, wall, q0, dq0), ctx


def build_plant(
    cfg: ExperimentConfig, source: str | None = None, robot_cache: Any = None
) -> PlantSetup:
    """Only the physical side of a config (robots, initial state, wall): no controller is
    built, no base parameters identified. Raises :class:`ConfigError` on any problem.
    ``robot_cache``: as for :func:`setup`."""
    setup_, ctx = setup(cfg, source, robot_cache)
    ctx.check()
    return setup_
