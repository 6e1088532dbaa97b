"""The scene's style, and how the viewer draws a contact law: from its ``describe()`` (a plane as a slab, a sphere,
a cylinder), and any other law as a marker at its point; plus the rotations the scene uses.

No meshcat import here: the caller passes meshcat's ``geometry`` module.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pinocchio as pin

__all__ = ["SceneStyle", "contact_shape", "homogeneous", "rotation_taking"]


@dataclass(frozen=True)
class SceneStyle:
    """Colours and sizes of the scene.

    Attributes:
        wall_rgb: Wall colour (0xRRGGBB); drawn translucent.
        wall_opacity: 0 … 1.
        wall_size: Edge of the square slab [m].
        wall_thickness: Slab thickness [m].
        force_rgb: Force arrow colour.
        force_scale: Arrow length per newton [m/N].
        force_radius: Arrow shaft radius [m].
        path_rgb: Colour of the tool's actual path.
        desired_rgb: Colour of the desired path.
    """

    wall_rgb: int = 0x2E8B57
    wall_opacity: float = 0.35
    wall_size: float = 1.4
    wall_thickness: float = 0.03
    force_rgb: int = 0xE0119D
    force_scale: float = 0.008
    force_radius: float = 0.012
    path_rgb: int = 0x1F77B4
    desired_rgb: int = 0xFFA500


#: Radius of the marker drawn for a contact law of a kind the viewer has no shape for [m].
MARKER_RADIUS = 0.03


def rotation_taking(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """A rotation matrix R with R a = b for unit vectors a, b."""
    a = a / np.linalg.norm(a)
    b = b / np.linalg.norm(b)
    v = np.cross(a, b)
    c = float(a @ b)
    if np.linalg.norm(v) < 1e-12:
        if c > 0:
            return np.eye(3)
        # 180°: any axis orthogonal to a.
        axis = np.cross(a, [1.0, 0.0, 0.0])
        if np.linalg.norm(axis) < 1e-6:
            axis = np.cross(a, [0.0, 1.0, 0.0])
        return pin.exp3(np.pi * axis / np.linalg.norm(axis))
    return pin.exp3(v / np.linalg.norm(v) * np.arctan2(np.linalg.norm(v), c))


def homogeneous(R: np.ndarray, p: np.ndarray) -> np.ndarray:
    """The 4×4 transform of rotation R and translation p [m]."""
    T = np.eye(4)
    T[:3, :3] = R
    T[:3, 3] = p
    return T


def _vector(description: dict, key: str) -> np.ndarray:
    value = np.asarray(description[key], float)
    if value.shape != (3,) or not np.all(np.isfinite(value)):
        raise ValueError(f"{key} is not 3 finite numbers")
    return value


def _plane(g, d: dict, style, size: float, centre) -> tuple[Any, np.ndarray]:
    n, point = _vector(d, "normal"), _vector(d, "point")
    if abs(float(np.linalg.norm(n)) - 1.0) > 1e-12:  # a law's own description: made unit
        n = n / np.linalg.norm(n)
    on_plane = point if centre is None else centre - n * float(n @ (centre - point))
    R = rotation_taking(np.array([1.0, 0.0, 0.0]), n)  # box x along the normal
    box = g.Box([style.wall_thickness, size, size])
    return box, homogeneous(R, on_plane - n * (style.wall_thickness / 2))


def _sphere(g, d: dict, style, size: float, centre) -> tuple[Any, np.ndarray]:
    return g.Sphere(float(d["radius"])), homogeneous(np.eye(3), _vector(d, "center"))


def _cylinder(g, d: dict, style, size: float, centre) -> tuple[Any, np.ndarray]:
    u, foot = _vector(d, "axis"), _vector(d, "point")
    if abs(float(np.linalg.norm(u)) - 1.0) > 1e-12:
        u = u / np.linalg.norm(u)
    if centre is not None:  # ``size`` long, centred at ``centre``'s foot on the axis
        foot = foot + u * float(u @ (np.asarray(centre, float) - foot))
    R = rotation_taking(np.array([0.0, 1.0, 0.0]), u)  # meshcat cylinders are along y
    return g.Cylinder(size, float(d["radius"])), homogeneous(R, foot)


_SHAPES = {"plane": _plane, "sphere": _sphere, "cylinder": _cylinder}


def contact_shape(g, law: Any, style, size: float, centre=None) -> tuple[Any, np.ndarray] | None:
    """(meshcat geometry, world transform) of a contact law, from ``law.describe()``: a slab of
    edge ``size`` [m] on a plane (centred near ``centre`` [m], projected onto it), a sphere, a
    cylinder ``size`` long; a marker ball at ``describe()["point"]`` for any other kind, or
    when the description lacks a shape's keys; None when there is not even a point."""
    try:
        description = dict(law.describe())
    except Exception:  # a user's describe() failed: draw what its point gives
        description = {}
    draw = _SHAPES.get(str(description.get("kind")))
    if draw is not None:
        try:
            return draw(g, description, style, size, centre)
        except (KeyError, TypeError, ValueError):
            pass
    try:
        point = _vector(description, "point") if "point" in description else None
        if point is None:
            point = np.asarray(law.point, float).reshape(3)
    except Exception:
        return None
    return g.Sphere(MARKER_RADIUS), homogeneous(np.eye(3), point)
