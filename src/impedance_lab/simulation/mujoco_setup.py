"""Setting up MuJoCo's plant: its options (``simulation.mujoco``), what it refuses, and the
choice of plant ``simulation.plant`` makes (:func:`make_plant`). The plant itself is
:class:`~impedance_lab.simulation.mujoco_plant.MujocoPlant`.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np

from ..exceptions import ImpedanceLabError
from .mujoco_model import TOOL_RADIUS
from .plant import JointFriction

__all__ = ["MujocoOptions", "MujocoUnavailable", "import_mujoco", "unsupported"]


class MujocoUnavailable(ImpedanceLabError):
    """``simulation.plant: mujoco`` without the ``mujoco`` package installed."""

    def __init__(self) -> None:
        super().__init__(
            "simulation.plant: mujoco needs the mujoco package: pip install 'impedance_lab[mujoco]'"
        )


class MujocoOptions(NamedTuple):
    """How MuJoCo's plant integrates and contacts (``simulation.mujoco``).

    Attributes:
        contact: ``matched`` (solref from K_e, B_e; see the module) or ``native``.
        integrator: ``RK4`` (the Pinocchio plant's) or ``implicitfast``.
        solref: The user's solref (2,) for ``native`` [s, -] or (−N/m-like, −N·s/m-like) in
            MuJoCo's direct form; None: MuJoCo's default (0.02, 1).
        solimp: The user's solimp (5,) for ``native`` [-, -, m, -, -]; None: MuJoCo's default.
        meshes: Put the URDF's STL/OBJ visual meshes into the model (visual only).
    """

    contact: str = "matched"
    integrator: str = "RK4"
    solref: tuple[float, ...] | None = None
    solimp: tuple[float, ...] | None = None
    meshes: bool = True


def import_mujoco() -> Any:
    try:
        import mujoco
    except ImportError:
        raise MujocoUnavailable() from None
    return mujoco


def unsupported(wall: Any, joint_friction: JointFriction | None) -> tuple[str, str] | None:
    """(dotted key, why) for what MuJoCo's plant cannot simulate in this environment, or None."""
    from ..environment import Wall
    from ..environment.surfaces import CylinderSurface, SphereSurface

    if wall is not None and type(wall) not in (Wall, SphereSurface, CylinderSurface):
        return "environment.surface", (
            f"a {type(wall).__name__} surface: MuJoCo's plant takes a plane, a sphere or a "
            "cylinder, not a user's geometry or contact law (simulation.plant: pinocchio takes it)"
        )
    if type(wall) in (SphereSurface, CylinderSurface) and not wall.radius > TOOL_RADIUS:
        return "environment.surface.radius", (
            f"{wall.radius:g} m must exceed the tool sphere's radius {TOOL_RADIUS:g} m "
            "(MuJoCo's surface geom has radius R minus it)"
        )
    if type(wall) is Wall and wall.features:
        return "environment.wall.features", (
            "MuJoCo's plant takes a flat plane only (simulation.plant: pinocchio takes features)"
        )
    if joint_friction is not None and np.any(np.asarray(joint_friction.coulomb) != 0.0):
        return "robot.joint_friction.coulomb", (
            "MuJoCo's plant models viscous joint damping only (set coulomb to 0, or use "
            "simulation.plant: pinocchio)"
        )
    return None
