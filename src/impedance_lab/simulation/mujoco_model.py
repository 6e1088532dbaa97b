"""The MJCF of MuJoCo's plant, written joint by joint from the plant's Pinocchio model.

Each joint's placement in its parent, its axis, its body's mass, centre of mass and inertia
about it, the model's gravity and armature and the joints' viscous damping; a sphere of radius
:data:`TOOL_RADIUS` at the tool frame and, given a wall, the wall as a ``plane`` geom moved
back by that radius (so MuJoCo's penetration −dist is eq. 3's δ = d − nᵀp), or a curved
surface as a ``sphere`` or ``cylinder`` geom of its radius less the tool's (δ = −s(p)). See
:mod:`impedance_lab.simulation.mujoco_plant`.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import Any, NamedTuple
from xml.sax.saxutils import quoteattr

import numpy as np
import pinocchio as pin

from ..exceptions import ImpedanceLabError

__all__ = [
    "CONTINUOUS",
    "CYLINDER_HALF_LENGTH",
    "MATCHED_IMPEDANCE",
    "MESH_FORMATS",
    "MIN_INERTIA",
    "TOOL_RADIUS",
    "VisualMesh",
    "mjcf_from_model",
    "visual_meshes",
]

#: Radius of the tool's contact sphere [m]; the wall plane is moved back by it.
TOOL_RADIUS = 1.0e-3
#: The mesh files MuJoCo loads (by extension); a visual mesh of another format is skipped.
MESH_FORMATS = (".stl", ".obj")
#: Half the length of a cylinder surface's geom [m] (the surface is infinite).
CYLINDER_HALF_LENGTH = 1.0e3
#: The smallest principal moment of inertia given to MuJoCo [kg·m²].
MIN_INERTIA = 1.0e-12
#: The constraint impedance d of ``contact: matched`` [-] (MuJoCo's smallest, mjMINIMP).
MATCHED_IMPEDANCE = 1.0e-4

_HINGE = {"JointModelRX": (1, 0, 0), "JointModelRY": (0, 1, 0), "JointModelRZ": (0, 0, 1)}
_SLIDE = {"JointModelPX": (1, 0, 0), "JointModelPY": (0, 1, 0), "JointModelPZ": (0, 0, 1)}
CONTINUOUS = {
    "JointModelRUBX": (1, 0, 0),
    "JointModelRUBY": (0, 1, 0),
    "JointModelRUBZ": (0, 0, 1),
}


class VisualMesh(NamedTuple):
    """A URDF ``<visual>`` mesh placed on the plant's model.

    Attributes:
        joint: The joint whose body carries it (0: the fixed base).
        placement: Its pose in that joint's frame (the link frame's, then the visual's
            ``<origin>``).
        file: The mesh file's absolute path.
        scale: The URDF's ``scale`` [-], (3,).
    """

    joint: int
    placement: pin.SE3
    file: str
    scale: tuple[float, float, float]


def visual_meshes(robot: Any) -> tuple[list[VisualMesh], list[str]]:
    """The URDF's visual meshes MuJoCo can load, and one note per visual it cannot.

    Read from the robot's URDF text (not loaded: Pinocchio's geometry builder would read
    every mesh file, seconds on the stock robots). A mesh of a format other than
    :data:`MESH_FORMATS` (e.g. COLLADA ``.dae``) is skipped with a note, as is one whose link
    is not a frame of the plant's model or whose file is not found; primitive visuals (box,
    cylinder, sphere) are not drawn.
    """
    import xml.etree.ElementTree as ET

    from ..robot.loading import resolve_package_uri

    if getattr(robot, "urdf_xml", None) is None:
        return [], []
    model = robot.model
    source = Path(robot.source)
    base = source.parent if source.is_file() else Path.cwd()
    meshes: list[VisualMesh] = []
    skipped: list[str] = []
    for link in ET.fromstring(robot.urdf_xml).iter("link"):
        for visual in link.findall("visual"):
            mesh = visual.find("geometry/mesh")
            if mesh is None:
                continue
            uri = mesh.get("filename", "")
            name = uri.rsplit("/", 1)[-1]
            if Path(name).suffix.lower() not in MESH_FORMATS:
                skipped.append(f"{name} (MuJoCo loads {' and '.join(MESH_FORMATS)} only)")
                continue
            try:
                path = resolve_package_uri(uri, robot.package_dirs)
            except ImpedanceLabError:
                skipped.append(f"{name} (not found)")
                continue
            path = path if path.is_absolute() else base / path
            if not path.is_file():
                skipped.append(f"{name} (not found)")
                continue
            if not model.existFrame(link.get("name", "")):
                skipped.append(f"{name} (link {link.get('name')!r} is not in the model)")
                continue
            frame = model.frames[model.getFrameId(link.get("name"))]
            origin = visual.find("origin")
            xyz = np.zeros(3)
            rpy = np.zeros(3)
            if origin is not None:
                xyz = np.array([float(v) for v in origin.get("xyz", "0 0 0").split()])
                rpy = np.array([float(v) for v in origin.get("rpy", "0 0 0").split()])
            local = pin.SE3(pin.rpy.rpyToMatrix(*rpy), xyz)
            try:
                sx, sy, sz = (float(v) for v in (mesh.get("scale") or "1 1 1").split())
            except ValueError:
                skipped.append(f"{name} (scale {mesh.get('scale')!r} is not 3 numbers)")
                continue
            meshes.append(
                VisualMesh(int(frame.parentJoint), frame.placement * local, str(path), (sx, sy, sz))
            )
    return meshes, skipped


def _visual_geoms(visuals: Sequence[VisualMesh], joint: int) -> list[str]:
    """The visual-only geoms (contype = conaffinity = 0: no contact, no mass) on ``joint``."""
    out = []
    for k, v in enumerate(visuals):
        if v.joint != joint:
            continue
        x, y, z, w = pin.Quaternion(v.placement.rotation).coeffs()
        out.append(
            f'<geom name="visual{k}" type="mesh" mesh="visual{k}" '
            f'pos="{_fmt(v.placement.translation)}" quat="{_fmt((w, x, y, z))}" '
            'contype="0" conaffinity="0" group="1" mass="0"/>'
        )
    return out


def _fmt(values) -> str:
    return " ".join(repr(float(v)) for v in np.ravel(values))


def _joint_xml(model: pin.Model, i: int, damping: np.ndarray) -> str:
    joint = model.joints[i]
    name, idx_v = joint.shortname(), joint.idx_v
    extra = f'armature="{float(model.armature[idx_v])!r}" damping="{float(damping[idx_v])!r}"'
    if name in _HINGE or name in CONTINUOUS:
        axis = _HINGE.get(name) or CONTINUOUS[name]
        return f'<joint name="j{i}" type="hinge" axis="{_fmt(axis)}" limited="false" {extra}/>'
    if name in _SLIDE:
        return (
            f'<joint name="j{i}" type="slide" axis="{_fmt(_SLIDE[name])}" limited="false" {extra}/>'
        )
    if name in ("JointModelRevoluteUnaligned", "JointModelPrismaticUnaligned"):
        kind = "hinge" if "Revolute" in name else "slide"
        axis = joint.extract().axis
        return f'<joint name="j{i}" type="{kind}" axis="{_fmt(axis)}" limited="false" {extra}/>'
    raise ImpedanceLabError(
        f"simulation.plant: mujoco: joint {model.names[i]!r} is a {name}, which MuJoCo's plant "
        "cannot take (revolute, prismatic or continuous joints only)"
    )


def _positive(inertia: np.ndarray) -> np.ndarray:
    """The rotational inertia with principal moments below :data:`MIN_INERTIA` raised to it
    (MuJoCo requires positive ones; a thin rod's zero moment about its axis then becomes
    1e-12 kg·m², far below rounding in every shipped robot's dynamics)."""
    w, V = np.linalg.eigh(np.asarray(inertia, float))
    if w.min() >= MIN_INERTIA:
        return np.asarray(inertia, float)
    return (V * np.maximum(w, MIN_INERTIA)) @ V.T


def _body_xml(
    model: pin.Model, i: int, damping: np.ndarray, tool: pin.Frame, children, pushes, visuals
) -> str:
    """Joint ``i``'s body: its joint, inertia, the tool (site and sphere) if it carries it,
    its visual geoms, and a massless body ``push<frame id>`` at the origin of each frame of
    ``pushes`` on it: MuJoCo applies ``xfrc_applied`` at a body's centre of mass, and that
    body's is the frame's origin, at every RK4 stage's configuration (the generalized force
    J_linᵀ f + J_angᵀ m of the Pinocchio plant; a massless body changes no dynamics). A frame
    on the fixed base (joint 0) gets none: a wrench there moves nothing."""
    placement = model.jointPlacements[i]
    x, y, z, w = pin.Quaternion(placement.rotation).coeffs()
    inertia = model.inertias[i]
    mass = max(float(inertia.mass), 1.0e-12)
    I = _positive(inertia.inertia)  # about the centre of mass, joint axes [kg·m²], (3, 3)
    full = (I[0, 0], I[1, 1], I[2, 2], I[0, 1], I[0, 2], I[1, 2])
    parts = [
        f'<body name="b{i}" pos="{_fmt(placement.translation)}" quat="{_fmt((w, x, y, z))}">',
        _joint_xml(model, i, damping),
        f'<inertial pos="{_fmt(inertia.lever)}" mass="{mass!r}" fullinertia="{_fmt(full)}"/>',
    ]
    if tool.parentJoint == i:
        p = tool.placement.translation
        parts.append(f'<site name="tool" pos="{_fmt(p)}"/>')
        parts.append(
            f'<geom name="tool" type="sphere" size="{TOOL_RADIUS!r}" pos="{_fmt(p)}" '
            'contype="0" conaffinity="0" mass="0"/>'
        )
    for fid in pushes:
        frame = model.frames[fid]
        if frame.parentJoint == i:  # a massless body whose CoM is the frame's origin
            parts.append(
                f'<body name="push{fid}" pos="{_fmt(frame.placement.translation)}">'
                '<inertial pos="0 0 0" mass="0" diaginertia="0 0 0"/></body>'
            )
    parts += _visual_geoms(visuals, i)
    parts += [_body_xml(model, c, damping, tool, children, pushes, visuals) for c in children[i]]
    parts.append("</body>")
    return "\n".join(parts)


def _surface_geom(wall: Any) -> str:
    """The contact surface as a geom ``wall``, shrunk by the tool sphere's radius so that
    MuJoCo's penetration −dist is eq. 3's δ = −s(p) of the tool frame's origin p: a plane moved
    back by it, a sphere or a cylinder of radius R − :data:`TOOL_RADIUS` (the cylinder
    :data:`CYLINDER_HALF_LENGTH` long each way along its axis: no end is ever reached)."""
    from ..environment.surfaces import CylinderSurface, SphereSurface

    off = 'contype="0" conaffinity="0"'
    if isinstance(wall, SphereSurface):
        radius = wall.radius - TOOL_RADIUS
        return (
            f'<geom name="wall" type="sphere" size="{radius!r}" pos="{_fmt(wall.center)}" {off}/>'
        )
    if isinstance(wall, CylinderSurface):
        size = f"{wall.radius - TOOL_RADIUS!r} {CYLINDER_HALF_LENGTH!r}"
        return (
            f'<geom name="wall" type="cylinder" size="{size}" pos="{_fmt(wall.axis_point)}" '
            f'zaxis="{_fmt(wall.axis)}" {off}/>'
        )
    n = np.asarray(wall.normal, float)
    pos = (wall.offset - TOOL_RADIUS) * n  # MuJoCo's −dist is then δ = d − nᵀp [m]
    return (
        f'<geom name="wall" type="plane" size="0 0 1" pos="{_fmt(pos)}" zaxis="{_fmt(n)}" {off}/>'
    )


def _mesh_assets(visuals: Sequence[VisualMesh]) -> str:
    """The ``<asset>`` of the visual meshes (``visual<k>``), or nothing."""
    meshes = "".join(
        f'<mesh name="visual{k}" file={quoteattr(v.file)} scale="{_fmt(v.scale)}"/>'
        for k, v in enumerate(visuals)
    )
    return f"<asset>{meshes}</asset>" if meshes else ""


def mjcf_from_model(
    model: pin.Model,
    tool_frame_id: int,
    wall: Any = None,
    damping: np.ndarray | None = None,
    friction: float = 0.0,
    pushes: Sequence[int] = (),
    visuals: Sequence[VisualMesh] = (),
) -> str:
    """The MJCF of a Pinocchio model with its tool sphere and, given a wall, the wall's geom
    (a plane, a sphere or a cylinder, see :func:`_surface_geom`), a massless body at each
    frame of ``pushes`` (see :func:`_body_xml`) and the visual meshes.

    Args:
        model: The plant's Pinocchio model (after locked joints and payload).
        tool_frame_id: The tool frame's id in ``model``.
        wall: A plane :class:`~impedance_lab.environment.Wall`, a sphere or a cylinder
            surface, or None (free space).
        damping: Viscous damping per velocity coordinate [N·m·s/rad], (nv,); None: zero.
        friction: The wall's friction coefficient μ [-] (0: a frictionless contact, condim 1).
        pushes: Frame ids of ``model`` where external wrenches act.
        visuals: The URDF's visual meshes (:func:`visual_meshes`): visual-only mesh geoms
            (contype = conaffinity = 0, so the tool sphere stays the only contact, and no
            mass: with ``inertiafromgeom="false"`` the bodies keep Pinocchio's inertias).
    """
    damping = np.zeros(model.nv) if damping is None else np.asarray(damping, float)
    children: dict[int, list[int]] = {i: [] for i in range(model.njoints)}
    for i in range(1, model.njoints):
        children[model.parents[i]].append(i)
    tool = model.frames[tool_frame_id]
    pushes = sorted(set(int(f) for f in pushes))
    bodies = "\n".join(
        _body_xml(model, c, damping, tool, children, pushes, visuals) for c in children[0]
    )
    base = "\n".join(_visual_geoms(visuals, 0))
    assets = _mesh_assets(visuals)
    g = model.gravity.linear
    plane = pair = ""
    if wall is not None:
        plane = _surface_geom(wall)
        condim = 1 if friction == 0.0 else 3
        pair = (
            f'<contact><pair name="tool_wall" geom1="wall" geom2="tool" condim="{condim}" '
            f'friction="{friction!r} {friction!r} 0 0 0"/></contact>'
        )
    return f"""<mujoco model="impedance_lab">
  <compiler angle="radian" inertiafromgeom="false" balanceinertia="false" boundmass="0"
            boundinertia="0"/>
  <option timestep="0.001" integrator="RK4" gravity="{_fmt(g)}" cone="elliptic"/>
  {assets}
  <worldbody>
{plane}
{base}
{bodies}
  </worldbody>
  {pair}
</mujoco>
"""
