"""The initial state of an experiment from a config: the rotation reference, q₀ (given or by
IK) and q̇₀, the null-space posture task, and the check that the tool starts at the task's
start and on (not inside) the wall.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pinocchio as pin

from ..exceptions import ImpedanceLabError
from ..plugins import BuildContext
from .schema import ExperimentConfig

__all__ = ["check_start"]


def _initial_state(cfg: ExperimentConfig, ctx: BuildContext, plant_robot, controller_robot):
    from ..robot import planar_2link_ik, solve_ik
    from ..robot.ik import UnreachableTarget

    ist, rc = cfg.initial_state, cfg.robot
    n, nv = plant_robot.n_task, plant_robot.nv
    at = ctx.at("initial_state")
    if (ist.q is None) == (ist.ik is None):
        at.problem("", "give exactly one of initial_state.q or initial_state.ik")
        ctx.check()
    # Rotational task coordinates are measured from a reference orientation.
    ref = rc.orientation_reference
    seed = None
    if ist.ik is not None:
        seed_value = ist.ik.seed if ist.ik.seed is not None else np.zeros(nv)
        seed = at.vector("ik.seed", seed_value, nv, "joint positions in rad")
        if seed is not None:  # joint angles θ → Pinocchio's q (cos θ, sin θ: continuous)
            seed = plant_robot.configuration(seed)
    if ref == "identity":
        R_ref = np.eye(3)
    elif ref == "initial":
        q_ref = ist.q if ist.q is not None else seed
        R_ref = None
        if ist.q is not None and len(ist.q) == nv:
            q_ref = plant_robot.configuration(ist.q)
        if q_ref is not None and len(q_ref) == plant_robot.nq:
            R_ref = plant_robot.tool_pose(q_ref).rotation_tool_in_world
    else:
        rpy = ctx.at("robot").vector("orientation_reference", ref, 3, "roll, pitch, yaw in rad")
        R_ref = pin.rpy.rpyToMatrix(*rpy) if rpy is not None else None
    if R_ref is not None:
        plant_robot.set_rotation_reference(R_ref)
        controller_robot.set_rotation_reference(R_ref)

    q0 = None
    if ist.q is not None:
        what = "joint positions in rad"
        if not plant_robot.vector_space:
            what = "one angle per joint in rad: a continuous joint's θ, not its cos and sin"
        theta0 = at.vector("q", ist.q, nv, what)
        # The user writes joint angles θ (one per joint); the state holds Pinocchio's q.
        q0 = None if theta0 is None else plant_robot.configuration(theta0)
    elif ist.ik is not None:
        axes = ", ".join(plant_robot.task_axes)
        target = at.vector("ik.position", ist.ik.position, n, f"one per task axis {axes}")
        if target is not None and seed is not None:
            try:
                if nv == 2 and plant_robot.task_axes == ("x", "y") and ist.ik.seed is None:
                    q0 = planar_2link_ik(plant_robot, target, ist.ik.elbow).q
                else:
                    q0 = solve_ik(plant_robot, target, seed).q
            except (UnreachableTarget, ImpedanceLabError) as exc:
                at.problem("ik.position", str(exc))
    dq_value = ist.dq if ist.dq is not None else np.zeros(nv)
    dq0 = at.vector("dq", dq_value, nv, "joint velocities in rad/s")
    return q0, dq0


def _null_space(cfg: ExperimentConfig, ctx: BuildContext, robot, q0):
    """The posture task of a redundant arm (None for a square task)."""
    from ..signals import NullSpaceTask

    ns = cfg.task.null_space
    if robot.n_task == robot.nv:
        if ns is not None:
            ctx.problems.append(
                (
                    "task.null_space",
                    f"the arm has no spare joint ({robot.n_task} task axes for {robot.nv} "
                    "joints): there is no null space to hold a posture in; remove "
                    "task.null_space",
                )
            )
        return None
    ns_posture: Any = None if ns is None else ns.posture
    ns_k: Any = 20.0 if ns is None else ns.stiffness
    ns_d: Any = 5.0 if ns is None else ns.damping
    at = ctx.at("task.null_space")
    joints = "one per joint in rad"
    posture = at.vector("posture", ns_posture, robot.nv, joints) if ns_posture is not None else None
    # The posture in joint angles θ becomes a configuration (cos θ, sin θ: continuous joints).
    posture = (
        q0 if ns_posture is None else None if posture is None else robot.configuration(posture)
    )
    K = at.vector("stiffness", ns_k, robot.nv, "one per joint in N·m/rad")
    D = at.vector("damping", ns_d, robot.nv, "one per joint in N·m·s/rad")
    ctx.check()
    assert K is not None and D is not None
    return NullSpaceTask(np.asarray(posture, float), K, D)


def _fmt(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in v) + ")"


def _surface_name(cfg) -> str:
    """'wall', or the surface's kind ('sphere', 'cylinder', 'plane'), for messages."""
    surface = cfg.environment.surface
    return "wall" if surface is None else str(getattr(surface, "kind", "surface"))


def check_start(cfg, ctx: BuildContext, robot, wall, q0, position_profile) -> None:
    """The initial tool is at task.position's start and on the wall (not inside it), within
    ``initial_state.tolerance``: a moved wall or start must not silently begin deep in it."""
    tol = cfg.initial_state.tolerance
    x0 = robot.kinematics(q0, np.zeros(robot.nv)).position  # [m | rad], (n,)
    x_d0 = np.asarray(position_profile(0.0).position, float)
    gap = np.abs(robot.task_difference(x_d0, x0)) if x_d0.shape == x0.shape else None
    if gap is not None and gap.max() > tol:
        nl = len(robot.translational_rows)
        where = [f"{gap[:nl].max() * 1e3:.3g} mm"] if nl and gap[:nl].max() > tol else []
        if gap[nl:].size and gap[nl:].max() > tol:
            where.append(f"{gap[nl:].max() * 1e3:.3g} mrad")
        ctx.problems.append(
            (
                "initial_state",
                f"the initial tool {_fmt(x0)} is {' and '.join(where)} from task.position's "
                f"start {_fmt(x_d0)} [m | rad] (tolerance {tol:g}): move one of them",
            )
        )
    if wall is not None:
        p0 = robot.tool_pose(q0).position_tool_in_world
        depth = wall.penetration(p0)  # [m], > 0 inside
        if depth > tol:
            force = wall.stiffness(0.0) * depth
            ctx.problems.append(
                (
                    "initial_state",
                    f"the initial tool {_fmt(p0)} m starts {depth * 1e3:.3g} mm inside the "
                    f"{_surface_name(cfg)} "
                    f"(about {force:.3g} N at t = 0; tolerance {tol * 1e3:g} mm)",
                )
            )
        elif cfg.initial_state.on_wall is not False and depth < -tol:
            ctx.problems.append(
                (
                    "initial_state",
                    f"the initial tool {_fmt(p0)} m is {-depth * 1e3:.3g} mm off the "
                    f"{_surface_name(cfg)}"
                    + ("" if wall.turning else f" through {_fmt(wall.point)} m")
                    + f" (tolerance {tol * 1e3:g} mm); set "
                    "initial_state.on_wall: false for a start in free space",
                )
            )
    ctx.check()
