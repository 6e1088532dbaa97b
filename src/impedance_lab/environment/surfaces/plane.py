"""``surface: {kind: plane}``: the plane wall of eq. 3, the very law ``environment.wall`` builds.

:class:`PlaneSurface` is :class:`~impedance_lab.environment.Wall` itself (its ``Config`` is
the kind's point and normal); the moving, stepped and feature options stay under
``environment.wall``.
"""

from __future__ import annotations

from ..wall import PlaneSurfaceConfig, Wall

__all__ = ["PlaneSurface", "PlaneSurfaceConfig"]

#: The plane surface kind: the :class:`Wall` contact law (one law, two spellings).
PlaneSurface = Wall
