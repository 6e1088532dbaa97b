"""``surface: {kind: cylinder}``: a solid infinite circular cylinder, the robot outside it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from ..wall import unit_direction
from .surface import Surface

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["CylinderSurface"]


class CylinderSurfaceConfig(PluginConfig):
    """A solid cylinder of ``radius`` about the line through ``point`` along ``axis``."""

    point: list[float] = Field(description="a point a of the axis, 3 numbers [m]")
    axis: list[float] = Field(
        description="axis direction u, nonzero, normalized here (any finite length) [-]"
    )
    radius: float = Field(description="R > 0 [m]")


class CylinderSurface(Surface):
    """A solid infinite cylinder: with r = (p − a) − ((p − a)·u) u the radial offset,
    s(p) = |r| − R and n(p) = r/|r| (no end caps; the robot outside).

    On the axis itself the normal is undefined; a unit vector normal to u is taken.

    Args:
        point: a, a point of the axis [m], shape (3,).
        axis: u, normalized here, shape (3,).
        radius: R [m], > 0.
    """

    Config = CylinderSurfaceConfig

    def __init__(self, point, axis, radius: float) -> None:
        self.axis_point = np.asarray(point, float)
        self.axis = unit_direction(axis)  # safe for an axis like [0, 0, 1e300]
        self.radius = float(radius)
        helper = np.eye(3)[int(np.argmin(np.abs(self.axis)))]
        side = helper - float(helper @ self.axis) * self.axis
        self._side = side / np.linalg.norm(side)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> CylinderSurface:
        point = ctx.vector("point", config.point, 3, "x, y, z in m")
        axis = ctx.vector("axis", config.axis, 3, "x, y, z")
        if axis is not None and not np.any(axis):
            ctx.problem("axis", f"must be non-zero (got {axis.tolist()}): the cylinder's direction")
        if not config.radius > 0.0:
            ctx.problem("radius", f"must be positive (a cylinder of radius {config.radius:g} m)")
        ctx.check()
        return cls(point, axis, config.radius)

    @property
    def point(self) -> np.ndarray:
        return self.axis_point + self.radius * self._side

    def _radial(self, position) -> np.ndarray:
        a = np.asarray(position, float) - self.axis_point
        return a - float(a @ self.axis) * self.axis

    def signed_distance(self, position) -> float:
        r = self._radial(position)
        return float(np.sqrt(r @ r)) - self.radius

    def normal_at(self, position) -> np.ndarray:
        r = self._radial(position)
        norm = float(np.sqrt(r @ r))
        if norm == 0.0:
            return self._side
        return r / norm

    def distance_and_normal(self, position) -> tuple[float, np.ndarray]:
        r = self._radial(position)
        norm = float(np.sqrt(r @ r))
        return norm - self.radius, (r / norm if norm != 0.0 else self._side)

    def describe(self) -> dict:
        """``kind: cylinder`` with ``point`` on its axis, ``axis`` and ``radius`` [m] (see
        ContactLaw.describe)."""
        out = super().describe()
        out.update(
            kind="cylinder",
            point=[float(c) for c in self.axis_point],
            axis=[float(c) for c in self.axis],
            radius=self.radius,
        )
        return out

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled ``CylinderContact`` law (K_e(t) tabulated at samples and stages)."""
        o = self._contact_options(ctx.engine.stages.CylinderContactOptions(), ctx)
        o.point, o.axis, o.radius, o.side = self.axis_point, self.axis, self.radius, self._side
        return ctx.engine.stages.CylinderContact(o)
