"""Outer hybrid impedance loop (paper Section 3, eqs. 4–7).

The task space splits into a force-controlled subspace (projector S, along the wall normal)
and an impedance-controlled one (I − S). With diagonal M_d, B_d, K_d:

    ẍ_tf = M_d⁻¹ (−B_d ẋ + f_d − f_e)                                 (eq. 5)
    ẍ_ti = ẍ_d + M_d⁻¹ [B_d (ẋ_d − ẋ) + K_d (x_d − x) − f_e]          (eq. 7)
    ẍ_t  = S ẍ_tf + (I − S) ẍ_ti

and the target trajectory is integrated once per control period by semi-implicit Euler,
ẋ_t ← ẋ_t + T_s ẍ_t, then x_t ← x_t + T_s ẋ_t, from x_t(0) = x(0), ẋ_t(0) = ẋ(0).

**A turning S (curved surfaces).** The paper takes S constant (a plane). On a sphere or a
cylinder (:meth:`HybridImpedance.turn_with`), S_k = d_k d_kᵀ is recomputed every control
period k from the outward normal n_k at the surface point nearest the tool (the true tool
position of the plant at the sample: the surface's geometry and where the tool is on it are
taken as known exactly; the controller's own model does not enter), d_k = −n_k on the
translational rows (renormalized; S_k = 0 if n_k has no component there). Then

* eq. 5 and eq. 7 are evaluated unchanged, with f_d = f_d(t) d_k (the push turns with n);
* ẍ_t = S_k ẍ_tf + (I − S_k) ẍ_ti, with S_k held over the period (zero-order hold);
* one target state (x_t, ẋ_t) is integrated in task coordinates (semi-implicit Euler, as
  above), not one state per subspace. Whatever the target accumulated along the old normal is
  carried, unchanged, into the coordinates of the new one: as S turns, the subspaces mix.
* Neglected: the Ṡ terms. Writing x_t = S x_tf + (I − S) x_ti and differentiating twice gives
  ẍ_t = S ẍ_tf + (I − S) ẍ_ti + 2 Ṡ (ẋ_tf − ẋ_ti) + S̈ (x_tf − x_ti); the last two terms
  (of order 2 |ẋ| |ẋ_tf − ẋ_ti| / R and (|ẋ|/R)² |x_tf − x_ti| for a tool sliding at |ẋ| on
  a radius R) are dropped. They vanish for a plane, where this is eqs. 4–7 exactly.
* A consequence: a tool sliding at ω on a surface of radius R runs on the circle of radius
  r = R − δ (δ = f_e/K_e its penetration), so the target accelerates by ω² r along d, and in
  the force subspace only eq. 5 can supply it: steady sliding settles at
  f_e = f_d − M_d ω² r (2.5 kg · 0.4² s⁻² · 0.148 m = 0.059 N on
  configs/surface/cylinder_*.yaml, where δ = 20 N / 10⁴ N/m = 2 mm; tests/test_surfaces.py).
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from .robot.model import RobotModel
from .signals import Sample, Target
from .state import StateField, Stateful
from .trajectories import DesiredMotion

if TYPE_CHECKING:
    from .simulation.context import CompileContext

__all__ = ["HybridImpedance", "critical_damping", "selection_from_normal"]


def critical_damping(M_d, K_d) -> np.ndarray:
    """B_d = 2·sqrt(M_d K_d) [N·s/m] per axis, for a critically damped impedance."""
    return 2.0 * np.sqrt(np.asarray(M_d, float) * np.asarray(K_d, float))


def selection_from_normal(robot: RobotModel, normal) -> tuple[np.ndarray, np.ndarray]:
    """S = d dᵀ in task coordinates and d, the unit push direction (−n on translational rows).

    Args:
        robot: Defines which task rows are translational.
        normal: Wall's outward normal in the world, shape (3,).

    Returns:
        (S, d): S of shape (n, n), d of shape (n,), with d the direction of f_e (into the wall).

    Raises:
        ValueError: The normal has no component in the task's translational coordinates.
    """
    n = np.asarray(normal, float)
    n = n / np.linalg.norm(n)
    d = np.zeros(robot.n_task)
    lin = robot.translational_rows
    d[: len(lin)] = -n[lin]
    norm = np.linalg.norm(d)
    if norm < 1e-9:
        raise ValueError(
            f"the wall normal {n.tolist()} has no component along the task axes {robot.task_axes}"
        )
    if norm < 1 - 1e-9:
        raise ValueError(
            f"the wall normal {n.tolist()} leaves the task's translational axes "
            f"{[a for a in robot.task_axes if a in 'xyz']}: a task must contain the normal"
        )
    d = d / norm
    return np.outer(d, d), d


class HybridImpedance(Stateful):
    """Target generator of the hybrid impedance controller (eqs. 4–7).

    Args:
        M_d: Desired inertia per task axis [kg | kg·m²], shape (n,).
        B_d: Desired damping per task axis [N·s/m | N·m·s/rad], shape (n,).
        K_d: Desired stiffness per task axis [N/m | N·m/rad], shape (n,).
        selection: S, projector on the force-controlled subspace, shape (n, n).
        dt: Control period T_s [s].
        difference: Task error a ⊖ b (default a − b); a robot's ``task_difference`` makes
            orientation errors geodesic.
    """

    def __init__(self, M_d, B_d, K_d, selection, dt: float, difference=None) -> None:
        self.M_d = np.asarray(M_d, float)
        self.B_d = np.asarray(B_d, float)
        self.K_d = np.asarray(K_d, float)
        self.S = np.asarray(selection, float)
        #: S as built (a turning S starts from it; results report it as ``selection``).
        self.initial_selection = self.S
        n = len(self.M_d)
        self.I_minus_S = np.eye(n) - self.S
        self.dt = float(dt)
        self._M_inv = 1.0 / self.M_d
        self._difference = difference if difference is not None else np.subtract
        self.x_t = np.zeros(n)
        self.dx_t = np.zeros(n)
        #: Translational task rows when S turns with the surface normal (None: S fixed).
        self.turning_rows: np.ndarray | None = None

    def state_fields(self) -> tuple[StateField, ...]:
        """The target x_t [m | rad] and ẋ_t [m/s | rad/s], (n,) each (a turning S is
        recomputed from the normal every period: not state)."""
        n = len(self.M_d)
        return (StateField("x_t", (n,), "outer_loop"), StateField("dx_t", (n,), "outer_loop"))

    def state_values(self) -> list:
        return [self.x_t, self.dx_t]

    def put_state_values(self, values: list) -> None:
        self.x_t, self.dx_t = values

    def turn_with(self, translational_rows) -> None:
        """Let S turn: :meth:`turn` then sets S = d dᵀ from a surface normal each period.

        Args:
            translational_rows: World axes (0, 1, 2 for x, y, z) of the task's translational
                rows, in task order (the robot's ``translational_rows``).
        """
        self.turning_rows = np.asarray(translational_rows, dtype=int)

    def turn(self, normal) -> np.ndarray:
        """S ← d dᵀ with d the unit push direction −n on the translational rows (0 if n has
        no component there), for the outward normal n in the world; returns d, shape (n,).
        The turning S is described in this module's docstring."""
        rows = self.turning_rows
        assert rows is not None
        n = len(self.M_d)
        d = np.zeros(n)
        d[: len(rows)] = -np.asarray(normal, float)[rows]
        norm = float(np.sqrt(d @ d))
        if norm > 1e-12:
            d = d / norm
        else:
            d = np.zeros(n)
        self.S = np.outer(d, d)
        self.I_minus_S = np.eye(n) - self.S
        return d

    def reset(self, x0, dx0) -> None:
        """Start the target at the measured x(0) [m], ẋ(0) [m/s]."""
        self.x_t = np.array(x0, dtype=float)
        self.dx_t = np.array(dx0, dtype=float)

    def target_acceleration(self, x, dx, f_e, desired: DesiredMotion, f_d) -> np.ndarray:
        """ẍ_t = S ẍ_tf + (I − S) ẍ_ti from eqs. 5 and 7 [m/s²], shape (n,)."""
        Minv, B, K = self._M_inv, self.B_d, self.K_d
        ddx_tf = Minv * (-B * dx + f_d - f_e)  # eq. 5
        ddx_ti = desired.acceleration + Minv * (
            B * (desired.velocity - dx) + K * self._difference(desired.position, x) - f_e
        )  # eq. 7
        return self.S @ ddx_tf + self.I_minus_S @ ddx_ti

    def step(self, sample: Sample, desired: DesiredMotion, f_d) -> Target:
        """Target at this sample, then advance (x_t, ẋ_t) by one period (semi-implicit Euler)."""
        ddx_t = self.target_acceleration(sample.x, sample.dx, sample.force, desired, f_d)
        # x_t, ẋ_t are rebound (never mutated) below, so the target can hold them as they are.
        target = Target(
            self.x_t,
            self.dx_t,
            ddx_t,
            desired.position,
            desired.velocity,
            desired.acceleration,
            f_d,
            self.S,
        )
        self.dx_t = self.dx_t + self.dt * ddx_t
        self.x_t = self.x_t + self.dt * self.dx_t
        return target

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled outer loop (eqs. 4–7) on the experiment's controller robot."""
        o = ctx.engine.loop.OuterLoopOptions()
        o.M_d, o.B_d, o.K_d, o.selection = self.M_d, self.B_d, self.K_d, self.S
        if self.turning_rows is not None:
            o.turning = True
        return ctx.engine.loop.OuterLoop(ctx.robot(ctx.experiment.controller_robot), self.dt, o)
