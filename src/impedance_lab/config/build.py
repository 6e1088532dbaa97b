"""Building an :class:`~impedance_lab.simulation.Experiment` from a validated config.

The physical side (robots, initial state, wall) comes from :mod:`.plant`; here the task
profiles, sensor and actuator chains, the outer loop and the controller are added. Plug-in
sections are built by their own ``from_config``; nothing here depends on which kind they are.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..exceptions import ConfigError
from ..plugin_guard import build_plugin
from ..plugins import BuildContext
from .plant import (
    PlantSetup,
    build_plant,
    check_start,
    disturbances,
    joint_friction,
    plugin,
    setup,
)
from .schema import ExperimentConfig

__all__ = [
    "Numbers",
    "PlantSetup",
    "assemble",
    "build_experiment",
    "build_plant",
    "rebuild_numbers",
]


def _chain(ctx: BuildContext, section: str, configs: list, first=None):
    """The plug-ins of a list section, built in order (each under ``section[i]``)."""
    from ..plugins import LIST_REGISTRIES

    registry = LIST_REGISTRIES[section]
    stages = [first] if first is not None else []
    steps = round(ctx.duration / ctx.dt)
    for i, config in enumerate(configs):
        where = f"{section}[{i}]"
        stage = build_plugin(registry, config, where, ctx.at(where))
        key = stage.delay_key  # the stage declares its whole-period delay (None: it has none)
        periods = int(getattr(stage, key)) if key is not None else 0
        if steps > 0 and periods >= steps:
            ctx.problems.append(
                (
                    f"{where}.{key}",
                    f"a delay of {periods} periods ({periods * ctx.dt:g} s) is not "
                    f"shorter than the run (task.duration {ctx.duration:g} s = {steps} periods): "
                    "every value would be the first one",
                )
            )
        stages.append(stage)
    return stages


def run_size_problem(steps: int, sim, robot) -> tuple[str, str] | None:
    """``(key, message)`` when a run of ``steps`` control periods is refused before it starts
    (None: it may run): more periods than ``simulation.max_steps`` (the documented step cap,
    10⁷ by default), or a log that needs more memory than this process may still use (the
    estimate of :mod:`impedance_lab.simulation.budget`). Both messages give the step count
    and the memory estimate."""
    from ..simulation.budget import log_bytes, memory_problem
    from ..simulation.compiled import engine_module

    engine = "compiled" if sim.engine == "compiled" and engine_module() is not None else "python"
    need = log_bytes(steps + 1, robot.nv, robot.n_task, engine, sim.substeps)  # [B]
    periods = f"task.duration / simulation.dt = {steps:.4g} control periods"
    if steps > sim.max_steps:
        return (
            "simulation.max_steps",
            f"{periods} exceeds max_steps {sim.max_steps:.4g} (the log alone would need about "
            f"{need / 1e9:.2g} GB on the {engine} engine); raise max_steps to run it anyway",
        )
    problem = memory_problem(steps, robot.nv, robot.n_task, engine, sim.substeps)
    if problem is not None:
        return ("simulation.dt", problem)
    return None


def build_experiment(cfg: ExperimentConfig, source: str | None = None, robot_cache=None):
    """Build the :class:`~impedance_lab.simulation.Experiment` of a validated config.

    Args:
        cfg: The validated config.
        source: The config file, for messages.
        robot_cache: A :class:`~impedance_lab.robot.cache.RobotCache` the robots and the IAC's
            base parameters come from (shared by many builds, e.g. a tune worker's), or None
            (the default: nothing cached).

    Raises:
        ConfigError: A shape or value that does not fit the robot (dotted key named).
        URDFError, FrameNotFound, RobotNotFound: From loading the robot.
    """
    return assemble(cfg, source, robot_cache)[0]


def assemble(cfg: ExperimentConfig, source: str | None = None, robot_cache=None):
    """:func:`build_experiment`'s experiment, with what :func:`rebuild_numbers` needs to build
    another cell of the same structure from it: ``(experiment, Numbers)``."""
    from ..simulation import Experiment
    from ..simulation.plant_choice import make_plant

    (plant_robot, controller_robot, wall, q0, dq0), ctx = setup(cfg, source, robot_cache)
    tc, sim = cfg.task, cfg.simulation
    free_space = cfg.environment.wall is None and cfg.environment.surface is None
    position_profile, force_profile = _profiles(cfg, ctx, free_space)
    sensor, actuator = _stages(cfg, ctx)
    friction = joint_friction(cfg, ctx, plant_robot)
    pushes = disturbances(cfg, ctx, plant_robot)
    gains = _impedance(cfg, ctx)
    _check_steps(cfg, ctx, plant_robot)
    ctx.check()
    check_start(cfg, ctx, plant_robot, wall, q0, position_profile)
    S, push = _selection(cfg, source, plant_robot, controller_robot, wall, q0)
    turning = wall is not None and wall.turning
    outer = _hybrid(gains, S, sim.dt, controller_robot, turning)
    controller = plugin(ctx, "controller", cfg.controller)
    ctx.check()
    assert q0 is not None and dq0 is not None  # else a problem was recorded and raised

    exp = Experiment(
        plant=make_plant(sim, plant_robot, wall, friction, pushes, source),
        controller_robot=controller_robot,
        controller=controller,
        outer_loop=outer,
        position_profile=position_profile,
        force_profile=force_profile,
        push_direction=push,
        sensor=sensor,
        q0=q0,
        dq0=dq0,
        dt=sim.dt,
        duration=tc.duration,
        limits=_limits(sim),
        name=cfg.name,
        actuator=actuator,
        engine=sim.engine,
    )
    return exp, Numbers(ctx, S, turning)


class Numbers(NamedTuple):
    """What a cell that differs from a built experiment only in its ``controller`` and
    ``impedance`` sections needs to rebuild those two parts (:func:`rebuild_numbers`): the
    build context (robots, periods, null space), the selection S and whether S turns."""

    ctx: BuildContext
    S: np.ndarray
    turning: bool


def rebuild_numbers(template, numbers: Numbers, cfg: ExperimentConfig):
    """``template`` (built by :func:`assemble` from a config equal to ``cfg`` but in its
    ``name``, ``controller`` and ``impedance`` sections) with ``cfg``'s outer loop and
    controller built as :func:`build_experiment` builds them, every other part shared; None
    when a problem is recorded (the caller builds the cell whole, for the same error)."""
    import dataclasses

    ctx = dataclasses.replace(numbers.ctx, problems=[])
    gains = _impedance(cfg, ctx)
    if ctx.problems:
        return None
    robot = template.controller_robot
    outer = _hybrid(gains, numbers.S.copy(), cfg.simulation.dt, robot, numbers.turning)
    controller = plugin(ctx, "controller", cfg.controller)
    if ctx.problems:
        return None
    return dataclasses.replace(template, controller=controller, outer_loop=outer, name=cfg.name)


def _profiles(cfg: ExperimentConfig, ctx: BuildContext, free_space: bool):
    """The task's position and force profiles; ``task.force`` is required with a wall or a
    surface and refused in free space (a zero force profile stands in there)."""
    from ..trajectories.constant_force import ConstantForce

    tc = cfg.task
    position_profile = plugin(ctx, "task.position", tc.position)
    if free_space and tc.force is not None:
        ctx.problems.append(
            (
                "task.force",
                "is given in free space (no environment.wall or environment.surface): there is "
                "no contact force to control; remove task.force, or add a wall or a surface",
            )
        )
    elif not free_space and tc.force is None:
        ctx.problems.append(
            (
                "task.force",
                "is required with a wall or a surface: expected a force-profile plug-in, e.g. "
                "{kind: constant, value: 20.0} [N]",
            )
        )
    force_profile = (
        plugin(ctx, "task.force", tc.force) if tc.force is not None else ConstantForce(0.0)
    )
    return position_profile, force_profile


def _stages(cfg: ExperimentConfig, ctx: BuildContext):
    """The force sensor (its faults chained after it) and the actuator chain (None: none)."""
    from ..actuators import ActuatorChain
    from ..environment import SensorChain

    sensor = plugin(ctx, "environment.sensor", cfg.environment.sensor)
    faults = _chain(ctx, "environment.sensor_faults", cfg.environment.sensor_faults)
    if faults:
        sensor = SensorChain([sensor, *faults])
    actuators = _chain(ctx, "simulation.actuator_faults", cfg.simulation.actuator_faults)
    return sensor, (ActuatorChain(actuators) if actuators else None)


def _impedance(cfg: ExperimentConfig, ctx: BuildContext):
    """The target impedance (M_d [kg], B_d [N·s/m], K_d [N/m], per task axis); ``B_d:
    critical`` is 2 √(M_d K_d)."""
    from ..outer_loop import critical_damping

    ic = ctx.at("impedance")
    M_d = ic.per_axis("M_d", cfg.impedance.M_d)
    K_d = ic.per_axis("K_d", cfg.impedance.K_d)
    if cfg.impedance.B_d == "critical":
        B_d = critical_damping(M_d, K_d) if M_d is not None and K_d is not None else None
    else:
        B_d = ic.per_axis("B_d", cfg.impedance.B_d)
    return M_d, B_d, K_d


def _check_steps(cfg: ExperimentConfig, ctx: BuildContext, plant_robot) -> None:
    """``simulation.dt`` divides ``task.duration`` into whole steps, and a run of that many
    steps fits the step cap and the memory (see :func:`run_size_problem`)."""
    tc, sim = cfg.task, cfg.simulation
    steps = tc.duration / sim.dt
    if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
        ctx.problems.append(
            (
                "simulation.dt",
                f"{sim.dt} s does not divide task.duration {tc.duration} s into whole steps",
            )
        )
    else:
        problem = run_size_problem(round(steps), sim, plant_robot)
        if problem is not None:
            ctx.problems.append(problem)


def _selection(cfg, source, plant_robot, controller_robot, wall, q0):
    """The selection S and the push direction of the outer loop: S from the wall's normal, or
    from a curved surface's normal where the tool starts (the loop turns it every period);
    S = 0 in free space."""
    from ..outer_loop import selection_from_normal

    free_space = cfg.environment.wall is None and cfg.environment.surface is None
    turning = wall is not None and wall.turning
    if free_space:  # no contact: S = 0, every axis impedance-controlled, no push direction
        n = controller_robot.n_task
        return np.zeros((n, n)), np.zeros(n)
    normal = wall.normal_at(plant_robot.tool_pose(q0).position_tool_in_world)
    try:
        return selection_from_normal(controller_robot, normal)
    except ValueError as exc:
        key = "environment.surface" if turning else "environment.wall.normal"
        message = str(exc).replace("the wall normal", "the surface normal at the initial tool")
        raise ConfigError([(key, message if turning else str(exc))], source) from None


def _hybrid(gains, S, dt: float, controller_robot, turning: bool):
    """The hybrid impedance outer loop (eqs. 4–7) of the gains (M_d, B_d, K_d) and S, at the
    control period ``dt`` [s]."""
    from ..outer_loop import HybridImpedance

    M_d, B_d, K_d = gains
    outer = HybridImpedance(M_d, B_d, K_d, S, dt, controller_robot.task_difference)
    if turning:
        outer.turn_with(controller_robot.translational_rows)
    return outer


def _limits(sim):
    """The divergence, singularity and joint-limit stops of ``simulation``."""
    from ..simulation import DivergenceLimits

    return DivergenceLimits(
        sim.max_joint_speed,
        sim.max_torque,
        sim.min_singular_value if sim.singularity == "stop" else 0.0,
        sim.joint_limits == "stop",
    )
