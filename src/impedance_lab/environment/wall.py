"""A plane wall with a unilateral spring–damper contact (paper eq. 3), optionally moving,
stepped, and with Coulomb friction.

For a wall through ``point`` with outward unit normal n (pointing out of the wall, towards the
robot), the tool origin p penetrates by

    δ = n·(point − p) − r(t) − h(p)   [m]

where r(t) [m] is how far the surface has retreated (a tabulated profile, default 0) and h(p)
the depth of a surface feature under p (a step ``depth`` metres deeper, or no surface at all
in a gap). The normal force on the environment, along −n, is unilateral (eq. 3, clamped so the
wall can only push):

    f_n = max(0, K_e(t) δ + B_e δ̇)  for δ > 0,   f_n = 0 otherwise,   δ̇ = −n·ṗ − ṙ(t)

Coulomb friction μ opposes the tangential slip velocity v_t = ṗ − (n·ṗ) n, regularized near
zero slip so that the force is smooth (no sticking state to switch):

    f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²)     (on the robot)

its magnitude is μ f_n |v_t| / sqrt(|v_t|² + v_s²): μ f_n to a relative 1e-6 once |v_t| is
700·v_s, and a viscous μ f_n / v_s below v_s (``slip_speed``, default 1 mm/s).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ..exceptions import ShapeError
from ..plugins import BuildContext, PluginConfig
from .contact_law import ContactForce, ContactLaw
from .stiffness.profile import StiffnessProfile

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["PlaneSurfaceConfig", "SurfaceFeature", "Wall", "regularized_friction", "unit_direction"]


def unit_direction(vector) -> np.ndarray:
    """``vector / |vector|``, shape (3,) [-], computed safely.

    When |v| would overflow or underflow (a normal or axis like [0, 0, 1e300] or [0, 0, 1e-300]),
    v is first divided by its largest |component|, so the direction comes out right instead
    of as zeros or NaN; for |v| within [1e-150, 1e150] the result is ``v / |v|`` bit for bit
    (every shipped config).

    Raises:
        ValueError: ``vector`` is zero or not finite.
    """
    v = np.asarray(vector, dtype=float)
    if not np.all(np.isfinite(v)) or not np.any(v):
        raise ValueError(f"a direction must be finite and non-zero, got {v.tolist()}")
    with np.errstate(over="ignore", under="ignore"):  # |v| may overflow: handled below
        norm = float(np.linalg.norm(v))
    if not 1e-150 <= norm <= 1e150:
        v = v / float(np.max(np.abs(v)))  # largest component ±1: |v| in [1, sqrt(3)]
        norm = float(np.linalg.norm(v))
    return v / norm


def regularized_friction(
    mu: float, slip_speed: float, normal_force: float, velocity, normal
) -> np.ndarray:
    """Regularized Coulomb friction on the robot, f_t = −μ f_n v_t / sqrt(|v_t|² + v_s²) with
    the slip velocity v_t = v − (n·v) n in the tangent plane of the unit normal n [N], world
    axes, shape (3,); zero without friction or contact. The law of the plane wall and of every
    curved surface.

    Args:
        mu: Coulomb coefficient μ [-].
        slip_speed: v_s [m/s].
        normal_force: f_n [N].
        velocity: Tool velocity v [m/s], shape (3,).
        normal: Unit normal n [-], shape (3,).
    """
    if mu == 0.0 or normal_force <= 0.0:
        return np.zeros(3)
    n = np.asarray(normal, float)
    v = np.asarray(velocity, float)
    v_t = v - float(n @ v) * n  # slip velocity [m/s]
    scale = mu * normal_force / np.sqrt(float(v_t @ v_t) + slip_speed**2)
    return -scale * v_t


@dataclass(frozen=True)
class SurfaceFeature:
    """A band of the surface, between ``start`` and ``end`` along a tangent, that lies
    ``depth`` metres deeper (a step or groove) or is absent (``depth=None``: a gap).

    Attributes:
        along: Unit tangent direction in the world, shape (3,).
        start: Band start, coordinate of p − point along ``along`` [m].
        end: Band end [m] (> start).
        depth: How much deeper the surface lies there [m]; None: no surface.
    """

    along: np.ndarray
    start: float
    end: float
    depth: float | None


class PlaneSurfaceConfig(PluginConfig):
    """A fixed plane through ``point`` with outward normal ``normal`` (towards the robot)."""

    point: list[float] = Field(description="a point of the plane, 3 numbers [m]")
    normal: list[float] = Field(description="outward normal (towards the robot), 3 numbers [-]")


class Wall(ContactLaw):
    """A plane wall with a unilateral spring–damper contact (eq. 3): the plane contact law.

    ``environment.wall`` builds it, and so does ``environment.surface: {kind: plane}`` (this
    class is that kind, :class:`~impedance_lab.environment.surfaces.PlaneSurface`): the two
    spellings are one law, bit for bit. The moving, stepped and feature options are
    ``environment.wall``'s.

    Args:
        point: A point of the wall surface in the world [m], shape (3,).
        normal: Outward normal (towards the robot), normalised here, shape (3,).
        stiffness: Profile K_e(t) [N/m] (None: a bare plane until :meth:`with_contact`).
        damping: B_e [N·s/m] on the normal velocity.
        friction: Coulomb coefficient μ [-] (0: frictionless, the paper's wall).
        slip_speed: Regularization speed v_s of the friction law [m/s].
        retreat_times: Sample times [s] of the retreat r(t) (strictly increasing), or None.
        retreat_values: r at those times [m], linearly interpolated, held outside.
        features: Steps and gaps of the surface.
    """

    Config = PlaneSurfaceConfig
    turning = False

    def __init__(
        self,
        point,
        normal,
        stiffness: StiffnessProfile | None = None,
        damping: float = 0.0,
        *,
        friction: float = 0.0,
        slip_speed: float = 1e-3,
        retreat_times: Sequence[float] | None = None,
        retreat_values: Sequence[float] | None = None,
        features: Sequence[SurfaceFeature] = (),
    ) -> None:
        point = np.asarray(point, dtype=float)
        normal = np.asarray(normal, dtype=float)
        if point.shape != (3,):
            raise ShapeError("wall.point", (3,), point.shape)
        if normal.shape != (3,):
            raise ShapeError("wall.normal", (3,), normal.shape)
        if not np.any(normal):
            raise ValueError("wall normal must be non-zero")
        self._point = point
        self.normal = unit_direction(normal)
        if stiffness is not None:  # else a bare plane (the class's None until with_contact)
            self.stiffness = stiffness
        self.damping = float(damping)
        self.friction = float(friction)
        self.slip_speed = float(slip_speed)
        self.features = tuple(features)
        self._times = None if retreat_times is None else np.asarray(retreat_times, float)
        self._values = None if retreat_values is None else np.asarray(retreat_values, float)
        self._n0, self._n1, self._n2 = (float(c) for c in self.normal)
        #: n·point [m]: the penetration of a point p is δ = offset − n·p (plain wall).
        self.offset = float(self.normal @ self.point)
        self.plain = self._is_plain()

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> Wall:
        """The bare plane of ``environment.surface: {kind: plane}`` (its point and normal)."""
        point = ctx.vector("point", config.point, 3, "x, y, z in m")
        normal = ctx.vector("normal", config.normal, 3, "x, y, z")
        if normal is not None and not np.any(normal):
            ctx.problem("normal", "must be non-zero")
        ctx.check()
        return cls(point, normal)

    def with_contact(self, stiffness, damping, friction=0.0, slip_speed=1e-3) -> Wall:
        """This plane with the contact law's K_e(t) [N/m], B_e [N·s/m], μ [-], v_s [m/s]: the
        very :class:`Wall` that ``environment.wall`` builds for the same point and normal."""
        out = super().with_contact(stiffness, damping, friction, slip_speed)
        out.plain = out._is_plain()
        return out

    def _is_plain(self) -> bool:
        return self.friction == 0.0 and not self.features and self._times is None

    #: True for the paper's wall: fixed, flat, frictionless (the plant's fast path, and the
    #: compiled ``PlaneWallOptions.plain``). Set by the constructor and :meth:`with_contact`.
    plain: bool

    @property
    def point(self) -> np.ndarray:
        """The given point of the wall surface [m], shape (3,)."""
        return self._point

    @property
    def moving(self) -> bool:
        """Whether the surface retreats over time (``environment.wall.retreat``)."""
        return self._times is not None

    @property
    def logs_friction(self) -> bool:
        """Runs log ``f_friction`` on any wall but the plain one."""
        return not self.plain

    # ---------------------------------------------------------------- geometry
    def retreat(self, t: float) -> tuple[float, float]:
        """(r(t) [m], ṙ(t) [m/s]): how far the surface has moved back along −n, and how fast."""
        if self._times is None or self._values is None:
            return 0.0, 0.0
        times, values = self._times, self._values
        r = float(np.interp(t, times, values))
        i = int(np.searchsorted(times, t, side="right"))
        if i == 0 or i == len(times):
            return r, 0.0
        return r, float((values[i] - values[i - 1]) / (times[i] - times[i - 1]))

    def retreat_sample(self, times) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`retreat` at many times [s] at once: (r [m], ṙ [m/s]), each shaped like times."""
        t = np.asarray(times, float)
        if self._times is None or self._values is None:
            return np.zeros(t.shape), np.zeros(t.shape)
        T, V = self._times, self._values
        r = np.interp(t, T, V)
        i = np.searchsorted(T, t, side="right")
        inside = (i > 0) & (i < len(T))
        j = np.clip(i, 1, len(T) - 1)
        rate = np.where(inside, (V[j] - V[j - 1]) / (T[j] - T[j - 1]), 0.0)
        return r, rate

    def feature_depth(self, position) -> float | None:
        """Extra depth of the surface under ``position`` [m]: 0 on the plain surface, a step's
        depth, or None in a gap (no surface)."""
        p = np.asarray(position, float)
        for f in self.features:
            s = float(f.along @ (p - self.point))
            if f.start <= s <= f.end:
                return f.depth
        return 0.0

    def signed_distance(self, position) -> float:
        """s(p) = −δ at t = 0 [m]: positive on the robot's side, +inf over a gap."""
        return -self.penetration(position)

    def normal_at(self, position) -> np.ndarray:
        """The plane's constant outward unit normal n [-], shape (3,)."""
        return self.normal

    def penetration(self, position, t: float = 0.0) -> float:
        """δ [m]; positive when the tool is inside the wall, -inf over a gap."""
        p = np.asarray(position, float)
        delta = self.offset - float(self.normal @ p)
        if self.plain:
            return delta
        depth = self.feature_depth(p)
        if depth is None:
            return float("-inf")
        return delta - self.retreat(t)[0] - depth

    # ---------------------------------------------------------------- forces
    def normal_force(self, t: float, position, velocity) -> float:
        """f_n, magnitude of the force on the environment along −n [N] (eq. 3, unilateral),
        for the tool position [m] and velocity [m/s]."""
        n0, n1, n2 = self._n0, self._n1, self._n2
        if self.plain:
            delta = self.offset - (n0 * position[0] + n1 * position[1] + n2 * position[2])
            rate = 0.0
        else:
            delta = self.penetration(position, t)
            rate = self.retreat(t)[1]
        if delta <= 0.0:
            return 0.0
        assert self.stiffness is not None
        delta_dot = -(n0 * velocity[0] + n1 * velocity[1] + n2 * velocity[2]) - rate  # [m/s]
        force = self.stiffness(t) * delta + self.damping * delta_dot
        return force if force > 0.0 else 0.0

    def friction_on_robot(self, normal_force: float, velocity) -> np.ndarray:
        """f_t, the friction force the wall applies to the robot, world axes [N], shape (3,)."""
        return regularized_friction(
            self.friction, self.slip_speed, normal_force, velocity, self.normal
        )

    def force_on_robot(self, t: float, position, velocity) -> np.ndarray:
        """The wall's push and friction on the robot, f_n n + f_t, world axes [N], shape (3,)."""
        fn = self.normal_force(t, position, velocity)
        if fn == 0.0:
            return np.zeros(3)
        return fn * self.normal + self.friction_on_robot(fn, velocity)

    def force_on_environment(self, t: float, position, velocity) -> np.ndarray:
        """f_e, the force the tool exerts on the wall, in world axes [N], shape (3,)."""
        if self.plain:
            return -self.normal_force(t, position, velocity) * self.normal
        return -self.force_on_robot(t, position, velocity)

    def contact_at(self, t: float, position, velocity) -> ContactForce:
        """f_n [N], f_e [N] (3,), δ [m] and n at the tool position [m] and velocity [m/s]."""
        fn = self.normal_force(t, position, velocity)
        if self.plain:
            return ContactForce(fn, -fn * self.normal, self.penetration(position), self.normal)
        f_env = -(fn * self.normal + self.friction_on_robot(fn, velocity))
        return ContactForce(fn, f_env, self.penetration(position, t), self.normal)

    def joint_torque(self, t: float, position, jacobian, dq) -> np.ndarray | None:
        """J_linᵀ (f_n n + f_t) [N·m], (nv,), or None without contact. The plain wall takes
        the fast path f_n (nᵀ J_lin) with f_n = K_e δ − B_e nᵀ J_lin q̇ (eq. 3)."""
        if not self.plain:
            return super().joint_torque(t, position, jacobian, dq)
        delta = self.offset - float(self.normal @ position)
        if delta > 0.0:  # in contact: eq. 3 with δ̇ = −nᵀ J q̇
            Jn = self.normal @ jacobian  # nᵀ J_lin [m/rad], (nv,)
            assert self.stiffness is not None
            fn = self.stiffness(t) * delta - self.damping * float(Jn @ dq)  # [N]
            if fn > 0.0:  # unilateral: the wall only pushes
                return fn * Jn  # Jᵀ(f_n n) [N·m], (nv,)
        return None

    # ---------------------------------------------------------------- outputs
    def describe(self) -> dict:
        """``{"kind": "plane", "point", "normal", "meta"}`` (see :meth:`ContactLaw.describe`):
        a plain wall adds nothing to the meta, any other a ``faults`` line."""
        meta: dict = {}
        if not self.plain:
            meta["faults"] = [
                f"wall: friction mu {self.friction:g}, {len(self.features)} surface features, "
                f"{'moving' if self.moving else 'fixed'}"
            ]
        return {
            "kind": "plane",
            "point": [float(c) for c in self.point],
            "normal": [float(c) for c in self.normal],
            "meta": meta,
        }

    # ---------------------------------------------------------------- compiled
    def to_compiled(self, ctx: CompileContext) -> Any:
        """This wall as the compiled engine's contact law (``PlaneWall``): the same law, with
        K_e(t) and the retreat r(t), ṙ(t) tabulated at the samples and RK4 stage times."""
        o = ctx.engine.stages.PlaneWallOptions()
        o.normal, o.offset, o.damping = self.normal, self.offset, self.damping
        o.stiffness_sample, o.stiffness_stage = ctx.compile(self.stiffness, "stiffness profile")
        o.plain = self.plain
        if not self.plain:
            o.point, o.friction, o.slip_speed = self.point, self.friction, self.slip_speed
            features = self.features
            o.feature_along = np.array([f.along for f in features], float).reshape(-1, 3)
            o.feature_start = np.array([f.start for f in features], float)
            o.feature_end = np.array([f.end for f in features], float)
            # A gap (no surface) is NaN: the only non-finite value the law accepts.
            o.feature_depth = np.array(
                [np.nan if f.depth is None else f.depth for f in features], float
            )
            if self._times is not None:
                r, rate = self.retreat_sample(ctx.sample_times)
                o.retreat_sample = np.stack([r, rate], axis=1)
                times = ctx.stage_times
                r, rate = self.retreat_sample(times)
                o.retreat_stage = np.stack([r, rate], axis=2).reshape(len(times), 6)
        return ctx.engine.stages.PlaneWall(o)
