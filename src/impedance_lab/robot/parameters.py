"""Parameter sets in which the dynamics are linear (paper eq. 16).

Slotine–Li torque, linear in any parameter set p that determines the dynamics:

    M(q) q̈_r + C(q, q̇) q̇_r + g(q) = W(q, q̇, q̇_r, q̈_r) p

:class:`PaperParameterization` is Spong & Vidyasagar's 5-parameter set of the planar 2-link arm
used by the paper (gravity folded in). Because p₂ = m₂l₁l_c2 and p₅ = m₂l_c2·g come from the
same standard parameter m₂l_c2, W cannot be one regressor times one constant matrix: it is
built as ``[Y_inertial · R_i | Y_gravity · R_g]``, where Y are Pinocchio's regressors with
gravity off and gravity alone, and R_i, R_g are right inverses of the constant maps
p₁..₃ = L_i π and p₄..₅ = L_g π from the standard parameters π.

:class:`BaseParameterization` (any URDF) finds the base parameters numerically from Pinocchio's
standard regressor stacked over random states, by QR with column pivoting (Gautier & Khalil).
"""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any

import numpy as np

from ..exceptions import ParameterizationError
from .model import RobotModel

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["BaseParameterization", "PaperParameterization", "Parameterization"]


class Parameterization(abc.ABC):
    """A parameter vector p (shape (m,)) in which the dynamics are linear, with its regressor."""

    #: One short name per parameter, with its unit.
    names: tuple[str, ...]

    @property
    def size(self) -> int:
        """Number of parameters m."""
        return len(self.names)

    @abc.abstractmethod
    def true_parameters(self) -> np.ndarray:
        """p of the robot model this parameterization was built from, shape (m,)."""

    @abc.abstractmethod
    def regressor(self, q, dq, dq_r, ddq_r) -> np.ndarray:
        """W(q, q̇, q̇_r, q̈_r) with W p = M q̈_r + C(q, q̇) q̇_r + g, shape (nv, m)."""


class PaperParameterization(Parameterization):
    """Spong & Vidyasagar's parameter set of a planar 2R arm (paper, Section 5; our order):

    p = [m₁l_c1² + m₂(l₁² + l_c2²) + I₁ + I₂,  m₂l₁l_c2,  m₂l_c2² + I₂,
         (m₁l_c1 + m₂l₁)·g,  m₂l_c2·g]
    units [kg·m², kg·m², kg·m², N·m, N·m].

    Args:
        robot: A planar 2R arm: two revolute joints about parallel z axes, joint 2 offset along
            link 1's x axis, centres of mass on the link x axes.

    Raises:
        ParameterizationError: The robot does not have that structure.
    """

    names = (
        "p1 = m1 lc1^2 + m2 (l1^2 + lc2^2) + I1 + I2 [kg m^2]",
        "p2 = m2 l1 lc2 [kg m^2]",
        "p3 = m2 lc2^2 + I2 [kg m^2]",
        "p4 = (m1 lc1 + m2 l1) g [N m]",
        "p5 = m2 lc2 g [N m]",
    )

    def __init__(self, robot: RobotModel) -> None:
        model = robot.model
        problems = []
        if model.nv != 2 or model.njoints != 3:
            problems.append(f"needs exactly 2 joints, the robot has {model.nv}")
        else:
            for j in (1, 2):
                if model.joints[j].shortname() != "JointModelRZ":
                    problems.append(
                        f"joint {model.names[j]} is {model.joints[j].shortname()}, needs a revolute "
                        "joint about z"
                    )
            placement = model.jointPlacements[2]
            if (
                not np.allclose(placement.rotation, np.eye(3))
                or abs(placement.translation[1]) > 1e-12
            ):
                problems.append("joint 2 must sit on link 1's x axis with no rotation")
            for j in (1, 2):
                c = model.inertias[j].lever
                if abs(c[1]) > 1e-12:
                    problems.append(f"the centre of mass of body {j} is off its x axis")
        if problems:
            raise ParameterizationError(
                "the paper's 5-parameter set needs a planar 2R arm: " + "; ".join(problems)
            )
        self.robot = robot
        l1 = float(np.linalg.norm(model.jointPlacements[2].translation))  # [m]
        g = float(np.linalg.norm(robot.gravity))  # [m/s²]
        self.link1_length = l1
        n = robot.n_standard_parameters
        # Pinocchio order per body: m, mcx, mcy, mcz, Ixx, Ixy, Iyy, Ixz, Iyz, Izz.
        m2, mcx1, mcx2, izz1, izz2 = 10, 1, 11, 9, 19
        L_i = np.zeros((3, n))
        L_i[0, [izz1, izz2, m2]] = [1.0, 1.0, l1**2]  # Izz about joints: I + m lc²
        L_i[1, mcx2] = l1
        L_i[2, izz2] = 1.0
        L_g = np.zeros((2, n))
        L_g[0, [mcx1, m2]] = [g, g * l1]
        L_g[1, mcx2] = g
        self.map_inertial = L_i
        self.map_gravity = L_g
        self._R_i = np.linalg.pinv(L_i)  # (n, 3)
        self._R_g = np.linalg.pinv(L_g)  # (n, 2)

    def true_parameters(self) -> np.ndarray:
        pi = self.robot.standard_parameters()
        return np.concatenate([self.map_inertial @ pi, self.map_gravity @ pi])

    def regressor(self, q, dq, dq_r, ddq_r) -> np.ndarray:
        W = np.empty((2, 5))
        W[:, :3] = self.robot._inertial_regressor(q, dq, dq_r, ddq_r) @ self._R_i  # (2, 3)
        W[:, 3:] = self.robot._gravity_regressor(q) @ self._R_g  # (2, 2)
        return W

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ parameterization: W = [Y_i R_i | Y_g R_g] with this arm's maps."""
        return ctx.engine.controllers.PaperParameterization(self._R_i, self._R_g)


class BaseParameterization(Parameterization):
    """Base parameters of any arm, identified numerically (Gautier & Khalil).

    The standard regressor Y(q, q̇, q̈) (Pinocchio) is stacked over ``samples`` random states;
    QR with column pivoting of the stack gives its rank r, the r independent columns (the base
    parameters' leading standard parameters) and the regrouping matrix β with
    Y = Y_b [I β] P ᵀ, so that p_b = π_b + β π_d.

    Args:
        robot: Any arm of :class:`RobotModel`.
        samples: Random states to stack.
        seed: Seed of the random states (the result is deterministic).
        tol: Relative tolerance on |R_ii| for the rank decision.
    """

    def __init__(self, robot: RobotModel, samples: int = 60, seed: int = 0, tol: float = 1e-8):
        import scipy.linalg

        self.robot = robot
        rng = np.random.default_rng(seed)
        lo, hi = robot.position_limits
        # Sample inside the URDF limits; where they are missing, empty or huge, use [−π, π].
        usable = np.isfinite(lo) & np.isfinite(hi) & (hi - lo > 1e-3) & (lo > -10) & (hi < 10)
        lo = np.where(usable, lo, -np.pi)
        hi = np.where(usable, hi, np.pi)
        rows = []
        for _ in range(samples):
            q = rng.uniform(lo, hi)
            if not robot.vector_space:  # a continuous joint's (cos, sin) back on its circle
                q = robot.configuration(robot.joint_angles(q))
            rows.append(
                robot.torque_regressor(q, rng.normal(size=robot.nv), rng.normal(size=robot.nv))
            )
        stack = np.vstack(rows)  # (samples·nv, 10·nb)
        scale = np.linalg.norm(stack, axis=0)
        scale[scale == 0] = 1.0
        _, R, perm = scipy.linalg.qr(stack / scale, mode="economic", pivoting=True)
        diag = np.abs(np.diag(R))
        rank = int(np.sum(diag > tol * diag[0]))
        self.rank = rank
        self.independent = perm[:rank]  # standard-parameter indices kept
        self.dependent = perm[rank:]
        # Y_d = Y_b β  (least squares over the stack, exact up to round-off)
        Yb = stack[:, self.independent]
        Yd = stack[:, self.dependent]
        beta, *_ = np.linalg.lstsq(Yb, Yd, rcond=None)
        beta[np.abs(beta) < 1e-10] = 0.0
        self.beta = beta  # (r, n-r)
        n = robot.n_standard_parameters
        L = np.zeros((rank, n))
        L[np.arange(rank), self.independent] = 1.0
        L[:, self.dependent] = beta
        self.map = L  # p_b = L π, shape (r, n)
        std_names = robot.standard_parameter_names
        self.names = tuple(
            _regroup_name(std_names, i, row) for i, row in zip(self.independent, L, strict=True)
        )

    def true_parameters(self) -> np.ndarray:
        return self.map @ self.robot.standard_parameters()

    def regressor(self, q, dq, dq_r, ddq_r) -> np.ndarray:
        robot = self.robot
        Y = robot._inertial_regressor(q, dq, dq_r, ddq_r)
        Y += robot._gravity_regressor(q)  # (nv, 10·nb)
        return Y[:, self.independent]

    def torque_regressor(self, q, dq, ddq) -> np.ndarray:
        """Base regressor Y_b(q, q̇, q̈) with Y_b p_b = RNEA(q, q̇, q̈), shape (nv, r)."""
        return self.robot.torque_regressor(q, dq, ddq)[:, self.independent]

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The C++ parameterization: W = (Y_i + Y_g)[:, independent]."""
        return ctx.engine.controllers.BaseParameterization(
            np.asarray(self.independent, dtype=np.int32)
        )


def _regroup_name(std_names: list[str], lead: int, row: np.ndarray) -> str:
    terms = [std_names[lead]]
    for j in np.flatnonzero(row):
        if j != lead:
            terms.append(f"{row[j]:+.4g}*{std_names[j]}")
    return " ".join(terms)
