"""``surface: {kind: plane}``: the plane wall of eq. 3, the same object as ``environment.wall``."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from ..wall import Wall, unit_direction
from .surface import Surface

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["PlaneSurface"]


class PlaneSurfaceConfig(PluginConfig):
    """A fixed plane through ``point`` with outward normal ``normal`` (towards the robot)."""

    point: list[float] = Field(description="a point of the plane, 3 numbers [m]")
    normal: list[float] = Field(description="outward normal (towards the robot), 3 numbers [-]")


class PlaneSurface(Surface):
    """The plane as a surface kind. :meth:`with_contact` returns the very
    :class:`~impedance_lab.environment.Wall` that ``environment.wall`` builds (bit-for-bit the
    same run); the moving, stepped and feature options stay under ``environment.wall``.

    Args:
        point: A point of the plane [m], shape (3,).
        normal: Outward normal, normalized here, shape (3,).
    """

    Config = PlaneSurfaceConfig
    turning = False

    def __init__(self, point, normal) -> None:
        self._point = np.asarray(point, float)
        self.normal = unit_direction(normal)  # safe for a normal like [0, 0, 1e300]

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> PlaneSurface:
        point = ctx.vector("point", config.point, 3, "x, y, z in m")
        normal = ctx.vector("normal", config.normal, 3, "x, y, z")
        if normal is not None and not np.any(normal):
            ctx.problem("normal", "must be non-zero")
        ctx.check()
        return cls(point, normal)

    @property
    def point(self) -> np.ndarray:
        return self._point

    def signed_distance(self, position) -> float:
        return float(self.normal @ (np.asarray(position, float) - self._point))

    def normal_at(self, position) -> np.ndarray:
        return self.normal

    def with_contact(self, stiffness, damping, friction=0.0, slip_speed=1e-3) -> Wall:
        """The :class:`Wall` through ``point`` with this normal and contact law."""
        return Wall(
            self._point, self.normal, stiffness, damping, friction=friction, slip_speed=slip_speed
        )

    def to_compiled(self, ctx: CompileContext) -> Any:
        raise NotImplementedError("a plane surface is simulated as its Wall (with_contact)")
