"""Inverse kinematics for building initial states.

:func:`planar_2link_ik` is the closed form for a planar 2R arm (both elbow branches), with the
link vectors read from the Pinocchio model; :func:`solve_ik` is damped least squares on the
task coordinates for any arm (Pinocchio Jacobians). Both check the answer with Pinocchio's
forward kinematics.
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np

from ..exceptions import ImpedanceLabError, ParameterizationError
from .model import RobotModel

__all__ = ["IKSolution", "UnreachableTarget", "planar_2link_ik", "solve_ik"]


class UnreachableTarget(ImpedanceLabError):
    """An IK target outside the workspace, or one the solver did not reach."""


class IKSolution(NamedTuple):
    """Result of an IK solve.

    Attributes:
        q: Joint configuration [rad], Pinocchio's q, shape (nq,) (a continuous joint is
            (cos θ, sin θ); ``robot.joint_angles(q)`` gives θ).
        residual: |x(q) − x_target| after the solve [m | rad].
    """

    q: np.ndarray
    residual: float


def planar_2link_ik(robot: RobotModel, position, elbow: int = +1) -> IKSolution:
    """Joint positions putting the tool of a planar 2R arm at ``position`` (x, y) [m].

    The tool is at p₀ + R(q₁)[r₁ + R(q₂) r₂] with r₁, r₂ the link vectors of the URDF. The two
    branches differ in the sign of the relative link angle β = q₂ + ∠r₂ − ∠r₁.

    Args:
        robot: A planar 2R arm about z axes.
        position: Tool target (x, y) in the world [m].
        elbow: +1 or −1, the sign of β (for the paper's arm, the sign of q₂).

    Raises:
        UnreachableTarget: The point is outside the annulus |l₁ − l₂| ≤ d ≤ l₁ + l₂.
        ParameterizationError: The robot is not a planar 2R arm.
    """
    model = robot.model
    about_z = ("JointModelRZ", "JointModelRUBZ")  # revolute or continuous
    if model.nv != 2 or any(model.joints[j].shortname() not in about_z for j in (1, 2)):
        raise ParameterizationError("planar_2link_ik needs two revolute joints about z")
    if elbow not in (1, -1):
        raise ValueError("elbow must be +1 or -1")
    base = model.jointPlacements[1].translation[:2]
    r1 = model.jointPlacements[2].translation[:2]
    frame = model.frames[robot.tool_frame_id]
    r2 = frame.placement.translation[:2]
    l1, l2 = float(np.hypot(*r1)), float(np.hypot(*r2))
    o1, o2 = float(np.arctan2(r1[1], r1[0])), float(np.arctan2(r2[1], r2[0]))
    d = np.asarray(position, dtype=float)[:2] - base
    dist2 = float(d @ d)
    c = (dist2 - l1**2 - l2**2) / (2 * l1 * l2)
    if c > 1 + 1e-12 or c < -1 - 1e-12:
        raise UnreachableTarget(
            f"tool target {np.asarray(position).tolist()} m is out of reach: distance "
            f"{np.sqrt(dist2):.4f} m, reach [{abs(l1 - l2):.4f}, {l1 + l2:.4f}] m"
        )
    beta = elbow * float(np.arccos(np.clip(c, -1.0, 1.0)))
    theta1 = np.arctan2(d[1], d[0]) - np.arctan2(l2 * np.sin(beta), l1 + l2 * np.cos(beta))
    q = np.array([theta1 - o1, beta - o2 + o1])
    q = robot.configuration((q + np.pi) % (2 * np.pi) - np.pi)  # (cos, sin) if continuous
    reached = robot.tool_pose(q).position_tool_in_world[:2]
    return IKSolution(q, float(np.linalg.norm(reached - np.asarray(position, float)[:2])))


def solve_ik(
    robot: RobotModel,
    target,
    q_seed,
    *,
    damping: float = 1e-6,
    tol: float = 1e-10,
    max_iter: int = 500,
    max_step: float = 0.2,
) -> IKSolution:
    """Damped-least-squares IK on the task coordinates, from ``q_seed`` [rad].

    Iterates q ← q ⊕ Δq with Δq = Jᵀ(JJᵀ + λI)⁻¹ (x_target ⊖ x(q)), its norm capped at
    ``max_step`` [rad] so that long moves do not overshoot (⊕: Pinocchio's ``integrate``, so
    continuous joints stay on their circle; q + Δq for revolute/prismatic arms).
    ``q_seed`` is a configuration (nq,).

    Raises:
        UnreachableTarget: No convergence to ``tol`` within ``max_iter`` iterations.
    """
    q = robot.check_q(q_seed).copy()
    target = np.asarray(target, dtype=float)
    err = np.inf
    for _ in range(max_iter):
        kin = robot.kinematics(q, np.zeros(robot.nv))
        e = robot.task_difference(target, kin.position)
        err = float(np.linalg.norm(e))
        if err < tol:
            return IKSolution(q, err)
        J = kin.jacobian
        step = J.T @ np.linalg.solve(J @ J.T + damping * np.eye(len(e)), e)
        norm = float(np.linalg.norm(step))
        if norm > max_step:
            step *= max_step / norm
        q = robot.integrate(q, step)
    raise UnreachableTarget(
        f"IK did not converge to {target.tolist()} from q = {np.asarray(q_seed).tolist()}: "
        f"residual {err:.3e} after {max_iter} iterations"
    )
