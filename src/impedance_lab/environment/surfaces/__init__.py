"""Surface kinds of ``environment.surface`` (plane, sphere, cylinder); see :class:`Surface`."""

from .cylinder import CylinderSurface
from .plane import PlaneSurface
from .sphere import SphereSurface
from .surface import Surface

__all__ = ["CylinderSurface", "PlaneSurface", "SphereSurface", "Surface"]
