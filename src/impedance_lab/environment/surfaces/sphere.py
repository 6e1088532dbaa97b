"""``surface: {kind: sphere}``: a solid ball, the robot outside it."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np
from pydantic import Field

from ...plugins import BuildContext, PluginConfig
from .surface import Surface

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["SphereSurface"]


class SphereSurfaceConfig(PluginConfig):
    """A solid ball of ``radius`` about ``center``; the robot presses on it from outside."""

    center: list[float] = Field(description="center c of the ball, 3 numbers [m]")
    radius: float = Field(description="R > 0 [m]")


class SphereSurface(Surface):
    """A solid ball: s(p) = |p − c| − R, n(p) = (p − c)/|p − c|.

    Only pressing from outside is supported (the material is the ball, the robot on the side
    the normal points to); the inside of a hollow sphere is not a kind. At the center itself
    the normal is undefined and +z is taken (a tool a whole radius deep is a diverged run).

    Args:
        center: c [m], shape (3,).
        radius: R [m], > 0.
    """

    Config = SphereSurfaceConfig

    def __init__(self, center, radius: float) -> None:
        self.center = np.asarray(center, float)
        self.radius = float(radius)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> SphereSurface:
        center = ctx.vector("center", config.center, 3, "x, y, z in m")
        if not config.radius > 0.0:
            ctx.problem("radius", f"must be positive (a sphere of radius {config.radius:g} m)")
        ctx.check()
        return cls(center, config.radius)

    @property
    def point(self) -> np.ndarray:
        return self.center + np.array([0.0, 0.0, self.radius])

    def signed_distance(self, position) -> float:
        r = np.asarray(position, float) - self.center
        return float(np.sqrt(r @ r)) - self.radius

    def normal_at(self, position) -> np.ndarray:
        r = np.asarray(position, float) - self.center
        norm = float(np.sqrt(r @ r))
        if norm == 0.0:
            return np.array([0.0, 0.0, 1.0])
        return r / norm

    def distance_and_normal(self, position) -> tuple[float, np.ndarray]:
        r = np.asarray(position, float) - self.center
        norm = float(np.sqrt(r @ r))
        return norm - self.radius, (r / norm if norm != 0.0 else np.array([0.0, 0.0, 1.0]))

    def describe(self) -> dict:
        """``kind: sphere`` with its ``center`` and ``radius`` [m] (see ContactLaw.describe)."""
        out = super().describe()
        out.update(kind="sphere", center=[float(c) for c in self.center], radius=self.radius)
        return out

    def to_compiled(self, ctx: CompileContext) -> Any:
        """The compiled ``SphereContact`` law (K_e(t) tabulated at samples and stages)."""
        o = self._contact_options(ctx.engine.stages.SphereContactOptions(), ctx)
        o.center, o.radius = self.center, self.radius
        return ctx.engine.stages.SphereContact(o)
