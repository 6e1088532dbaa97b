"""Task-space kinematics of a robot model: the tool pose, the task coordinates (translational
[m] and rotation-vector [rad] rows), their Jacobian J, J̇ and J̇ q̇ in one Pinocchio pass, and the
task error a ⊖ b.

Rotational coordinates are components of the rotation vector log(R · R_refᵀ) [rad] of the tool
orientation relative to ``R_ref`` (identity unless set); their Jacobian is the world-aligned
angular Jacobian mapped through the inverse left Jacobian of SO(3).
"""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import ShapeError
from .base import _LWA, RobotBase, _as_vector


class ToolPose(NamedTuple):
    """Pose of the tool frame in the world.

    Attributes:
        position_tool_in_world: Tool origin [m], shape (3,).
        rotation_tool_in_world: Tool orientation, rotation matrix, shape (3, 3).
    """

    position_tool_in_world: np.ndarray
    rotation_tool_in_world: np.ndarray


class TaskKinematics(NamedTuple):
    """Task-space kinematics at one state (q, q̇).

    Attributes:
        position: Task coordinates x [m | rad], shape (n,).
        velocity: Task velocity ẋ = J q̇ [m/s | rad/s], shape (n,).
        jacobian: Task Jacobian J(q) [m/rad | -], shape (n, nv).
        jacobian_dot: Time derivative J̇(q, q̇), shape (n, nv).
        jacobian_dot_times_dq: J̇ q̇ [m/s² | rad/s²], shape (n,).
        position_tool_in_world: Tool origin [m], shape (3,).
        rotation_tool_in_world: Tool orientation, shape (3, 3).
        velocity_tool_in_world: Linear velocity of the tool origin [m/s], shape (3,).
        jacobian_world_aligned: Full 6-D tool Jacobian (linear; angular) in the world-aligned
            frame, shape (6, nv).
    """

    position: np.ndarray
    velocity: np.ndarray
    jacobian: np.ndarray
    jacobian_dot: np.ndarray
    jacobian_dot_times_dq: np.ndarray
    position_tool_in_world: np.ndarray
    rotation_tool_in_world: np.ndarray
    velocity_tool_in_world: np.ndarray
    jacobian_world_aligned: np.ndarray


def _jl_inv(phi: np.ndarray) -> np.ndarray:
    """Inverse left Jacobian of SO(3) at rotation vector φ: ω_world = Jl(φ) φ̇."""
    return pin.Jlog3(pin.exp3(phi)).T


class Kinematics(RobotBase):
    """Task-space part of :class:`~impedance_lab.robot.model.RobotModel`."""

    @property
    def translational_rows(self) -> np.ndarray:
        """Indices (into x y z) of the task's translational coordinates."""
        return self._lin

    @property
    def rotational_rows(self) -> np.ndarray:
        """Indices (into rx ry rz) of the task's rotational coordinates."""
        return self._ang

    def tool_pose(self, q) -> ToolPose:
        """Pose of the tool frame in the world at joint positions ``q`` [rad]."""
        q = self.check_q(q)
        pin.framesForwardKinematics(self.model, self.data, q)
        oMf = self.data.oMf[self.tool_frame_id]
        return ToolPose(oMf.translation.copy(), oMf.rotation.copy())

    def jacobian_world_aligned(self, q) -> np.ndarray:
        """6-D tool Jacobian (linear rows first) in the world-aligned frame, shape (6, nv)."""
        q = self.check_q(q)
        J6 = pin.computeFrameJacobian(self.model, self.data, q, self.tool_frame_id, _LWA)
        return np.reshape(J6, (6, self.model.nv)).copy()  # eigenpy gives (6,) when nv = 1

    def _orientation_coordinates(self, R: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Rotation vector φ = log(R R_refᵀ) [rad] and the inverse left Jacobian Jl(φ)⁻¹."""
        R_rel = R @ self.rotation_reference.T
        phi = pin.log3(R_rel)
        # ω_world = Jl(φ) φ̇ and Jl(φ)⁻¹ = Jr(φ)⁻ᵀ = Jlog3(R_rel)ᵀ.
        return phi, pin.Jlog3(R_rel).T

    def task_position(self, q) -> np.ndarray:
        """Task coordinates x(q) [m | rad], shape (n,)."""
        pose = self.tool_pose(q)
        x = np.empty(self.n_task)
        nl = len(self._lin)
        x[:nl] = pose.position_tool_in_world[self._lin]
        if len(self._ang):
            x[nl:] = self._orientation_coordinates(pose.rotation_tool_in_world)[0][self._ang]
        return x

    def task_jacobian(self, q) -> np.ndarray:
        """Task Jacobian J(q), shape (n, nv)."""
        return self.kinematics(q, np.zeros(self.nv)).jacobian

    def kinematics(self, q, dq) -> TaskKinematics:
        """Task position, velocity, J, J̇ and J̇ q̇ at (q [rad], q̇ [rad/s]) in one Pinocchio pass.

        Rotational rows use φ = log(R R_refᵀ): J_φ = Jl(φ)⁻¹ J_ω and
        J̇_φ = d/dt[Jl(φ)⁻¹] J_ω + Jl(φ)⁻¹ J̇_ω, the first term by a central difference of
        Jl⁻¹ along φ̇ (step 1e-6 s).
        """
        q = self.check_q(q)
        dq = _as_vector("dq", dq, self.nv)
        model, data, fid = self.model, self.data, self.tool_frame_id
        pin.computeJointJacobiansTimeVariation(model, data, q, dq)
        pin.updateFramePlacement(model, data, fid)
        # (6, nv); eigenpy returns a 1-D (6,) for a one-joint robot (nv = 1): reshape
        J6 = np.reshape(pin.getFrameJacobian(model, data, fid, _LWA), (6, model.nv))
        dJ6 = np.reshape(pin.getFrameJacobianTimeVariation(model, data, fid, _LWA), (6, model.nv))
        oMf = data.oMf[fid]
        p = oMf.translation.copy()  # [m], (3,)
        R = oMf.rotation.copy()
        lin = self._lin_index
        if len(self._ang) == 0:
            J = J6[lin]
            dJ = dJ6[lin]
            x = p[lin]
        else:
            phi, jl_inv = self._orientation_coordinates(R)
            Jw = J6[3:]
            dphi = jl_inv @ (Jw @ dq)  # φ̇ [rad/s]
            h = 1e-6
            djl_inv = (_jl_inv(phi + h * dphi) - _jl_inv(phi - h * dphi)) / (2 * h)
            ang = self._ang
            J = np.vstack([J6[lin], (jl_inv @ Jw)[ang]])
            dJ = np.vstack([dJ6[lin], (djl_inv @ Jw + jl_inv @ dJ6[3:])[ang]])
            x = np.concatenate([p[lin], phi[ang]])
        return TaskKinematics(
            position=x,
            velocity=J @ dq,
            jacobian=J,
            jacobian_dot=dJ,
            jacobian_dot_times_dq=dJ @ dq,
            position_tool_in_world=p,
            rotation_tool_in_world=R,
            velocity_tool_in_world=J6[:3] @ dq,
            jacobian_world_aligned=J6,
        )

    def task_difference(self, a, b) -> np.ndarray:
        """Task error a ⊖ b [m | rad], shape (n,).

        Translational rows: a − b. Rotational rows: with all three of rx, ry, rz the error is
        geodesic, Jl(φ_b)⁻¹ log(R_a R_bᵀ) with R = exp(φ) R_ref (equal to φ_a − φ_b to first
        order, and the true rotation between the two orientations); with a subset (planar
        arms, rotation about one fixed axis) it is φ_a − φ_b, exact there.
        """
        d = a - b
        if len(self._ang) == 3:
            nl = len(self._lin)
            Ra, Rb = pin.exp3(a[nl:]), pin.exp3(b[nl:])
            d[nl:] = _jl_inv(b[nl:]) @ pin.log3(Ra @ Rb.T)
        return d

    def set_rotation_reference(self, rotation) -> None:
        """Make ``rotation`` (3×3) the orientation at which the rotational coordinates are 0."""
        R = np.asarray(rotation, dtype=float)
        if R.shape != (3, 3):
            raise ShapeError("rotation_reference", (3, 3), R.shape)
        self.rotation_reference = R.copy()
