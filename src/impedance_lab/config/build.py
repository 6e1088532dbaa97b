"""Building an :class:`~impedance_lab.simulation.Experiment` from a validated config.

The physical side (robots, initial state, wall) comes from :mod:`.plant`; here the task
profiles, sensor and actuator chains, the outer loop and the controller are added. Plug-in
sections are built by their own ``from_config``; nothing here depends on which kind they are.
"""

from __future__ import annotations

import numpy as np

from ..exceptions import ConfigError
from ..plugin_guard import build_plugin
from ..plugins import BuildContext
from ..simulation.mujoco_plant import make_plant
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

__all__ = ["PlantSetup", "build_experiment", "build_plant"]


def _chain(ctx: BuildContext, section: str, configs: list, first=None):
    """The plug-ins of a list section, built in order (each under ``section[i]``)."""
    from ..actuators.delay import CommandDelay
    from ..environment.sensors.delay import Delay
    from ..plugins import LIST_REGISTRIES

    registry = LIST_REGISTRIES[section]
    stages = [first] if first is not None else []
    steps = round(ctx.duration / ctx.dt)
    for i, config in enumerate(configs):
        where = f"{section}[{i}]"
        stage = build_plugin(registry, config, where, ctx.at(where))
        if isinstance(stage, (Delay, CommandDelay)) and steps > 0 and stage.samples >= steps:
            ctx.problems.append(
                (
                    f"{where}.samples",
                    f"a delay of {stage.samples} periods ({stage.samples * ctx.dt:g} s) is not "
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
    from ..outer_loop import HybridImpedance, critical_damping, selection_from_normal
    from ..simulation import DivergenceLimits, Experiment
    from ..trajectories.constant_force import ConstantForce

    (plant_robot, controller_robot, wall, q0, dq0), ctx = setup(cfg, source, robot_cache)
    tc, sim = cfg.task, cfg.simulation
    from ..actuators import ActuatorChain
    from ..environment import SensorChain

    position_profile = plugin(ctx, "task.position", tc.position)
    free_space = cfg.environment.wall is None and cfg.environment.surface is None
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
    sensor = plugin(ctx, "environment.sensor", cfg.environment.sensor)
    faults = _chain(ctx, "environment.sensor_faults", cfg.environment.sensor_faults)
    if faults:
        sensor = SensorChain([sensor, *faults])
    actuators = _chain(ctx, "simulation.actuator_faults", sim.actuator_faults)
    actuator = ActuatorChain(actuators) if actuators else None
    friction = joint_friction(cfg, ctx, plant_robot)
    pushes = disturbances(cfg, ctx, plant_robot)

    ic = ctx.at("impedance")
    M_d = ic.per_axis("M_d", cfg.impedance.M_d)
    K_d = ic.per_axis("K_d", cfg.impedance.K_d)
    if cfg.impedance.B_d == "critical":
        B_d = critical_damping(M_d, K_d) if M_d is not None and K_d is not None else None
    else:
        B_d = ic.per_axis("B_d", cfg.impedance.B_d)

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
    ctx.check()
    check_start(cfg, ctx, plant_robot, wall, q0, position_profile)

    turning = bool(getattr(wall, "turning", False))
    if free_space:  # no contact: S = 0, every axis impedance-controlled, no push direction
        n = controller_robot.n_task
        S, push = np.zeros((n, n)), np.zeros(n)
    else:
        # A curved surface: S of the normal where the tool starts (the loop turns it every
        # period).
        normal = (
            wall.normal_at(plant_robot.tool_pose(q0).position_tool_in_world)
            if turning
            else wall.normal
        )
        try:
            S, push = selection_from_normal(controller_robot, normal)
        except ValueError as exc:
            key = "environment.surface" if turning else "environment.wall.normal"
            message = str(exc).replace("the wall normal", "the surface normal at the initial tool")
            raise ConfigError([(key, message if turning else str(exc))], source) from None
    outer = HybridImpedance(M_d, B_d, K_d, S, sim.dt, controller_robot.task_difference)
    if turning:
        outer.turn_with(controller_robot.translational_rows)
    controller = plugin(ctx, "controller", cfg.controller)
    ctx.check()
    assert q0 is not None and dq0 is not None  # else a problem was recorded and raised

    limits = DivergenceLimits(
        sim.max_joint_speed,
        sim.max_torque,
        sim.min_singular_value if sim.singularity == "stop" else 0.0,
        sim.joint_limits == "stop",
    )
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
        limits=limits,
        name=cfg.name,
        actuator=actuator,
        engine=sim.engine,
    )
    return exp
