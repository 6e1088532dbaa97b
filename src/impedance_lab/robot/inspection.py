"""Checks of a URDF before it is simulated or drawn: inertias that can exist, joints that
can move (a non-zero axis, finite origins), mesh files that stay inside the robot's package
folders.

The links are read with yourdfpy (no meshes loaded). A link's inertia can belong to a real
rigid body when its mass m ≥ 0 and its rotational inertia about the centre of mass is symmetric
positive semi-definite with principal moments obeying the triangle inequality
λ_i + λ_j ≥ λ_k (a slender rod's axial moment is 0, the limit of a real body; tolerance 1e-9
relative). A link with m = 0 must have no inertia (a massless frame such as ``tool0``); a
moving joint must carry some mass (checked on Pinocchio's bodies, where fixed links merge).
"""

from __future__ import annotations

import io
import xml.etree.ElementTree as ET
from pathlib import Path
from typing import NamedTuple

import numpy as np

from ..exceptions import URDFError

__all__ = [
    "LinkInertia",
    "check_inertias",
    "check_joints",
    "check_mesh_paths",
    "link_inertias",
    "mesh_uris",
    "mimic_joints",
]

_TOL = 1e-9


class LinkInertia(NamedTuple):
    """The inertial element of one URDF link.

    Attributes:
        link: Link name.
        mass: m [kg].
        inertia: Rotational inertia about the centre of mass [kg·m²], shape (3, 3).
    """

    link: str
    mass: float
    inertia: np.ndarray


def _from_elementtree(xml: str) -> list[LinkInertia]:
    out = []
    for link in ET.fromstring(xml).iter("link"):
        inertial = link.find("inertial")
        if inertial is None:
            continue
        mass_el, inertia_el = inertial.find("mass"), inertial.find("inertia")
        mass = float(mass_el.get("value", "0")) if mass_el is not None else 0.0
        I = np.zeros((3, 3))
        if inertia_el is not None:
            g = {
                k: float(inertia_el.get(k, "0")) for k in ("ixx", "ixy", "ixz", "iyy", "iyz", "izz")
            }
            I = np.array(
                [
                    [g["ixx"], g["ixy"], g["ixz"]],
                    [g["ixy"], g["iyy"], g["iyz"]],
                    [g["ixz"], g["iyz"], g["izz"]],
                ]
            )
        out.append(LinkInertia(link.get("name", "?"), mass, I))
    return out


def link_inertias(xml: str, source: str) -> list[LinkInertia]:
    """Every link's inertial element (links without one are left out).

    Raises:
        URDFError: A number in an inertial element that cannot be read.
    """
    import yourdfpy

    try:
        urdf = yourdfpy.URDF.load(
            io.BytesIO(xml.encode("utf-8")),
            load_meshes=False,
            build_scene_graph=False,
            build_collision_scene_graph=False,
            load_collision_meshes=False,
        )
        return [
            LinkInertia(
                link.name,
                float(link.inertial.mass if link.inertial.mass is not None else 0.0),
                np.asarray(
                    link.inertial.inertia
                    if link.inertial.inertia is not None
                    else np.zeros((3, 3)),
                    float,
                ),
            )
            for link in urdf.robot.links
            if link.inertial is not None
        ]
    except Exception:  # yourdfpy is stricter than Pinocchio on some files (e.g. ur3.urdf)
        try:
            return _from_elementtree(xml)
        except (ValueError, ET.ParseError) as exc:
            raise URDFError(source, f"unreadable inertial element: {exc}") from None


def check_inertias(xml: str, source: str) -> None:
    """Refuse a link whose mass or inertia no rigid body can have, naming the link.

    Raises:
        URDFError: Negative or non-finite mass, a massless link with inertia, or an inertia
            that is not symmetric positive semi-definite or breaks the triangle inequality.
    """
    for item in link_inertias(xml, source):
        m, I = item.mass, item.inertia
        where = f"link {item.link!r}"
        if not np.isfinite(m) or not np.all(np.isfinite(I)):
            raise URDFError(source, f"{where}: mass and inertia must be finite")
        if m < 0:
            raise URDFError(source, f"{where} has mass {m:g} kg: a mass cannot be negative")
        scale = max(float(np.abs(I).max()), 1e-300)
        if m == 0:
            if np.abs(I).max() > 0:
                raise URDFError(source, f"{where} has mass 0 but a non-zero inertia")
            continue
        if np.abs(I - I.T).max() > _TOL * scale:
            raise URDFError(source, f"{where}: inertia matrix is not symmetric")
        lam = np.sort(np.linalg.eigvalsh(I))
        if lam[0] < -_TOL * scale:
            raise URDFError(
                source,
                f"{where}: inertia is not positive semi-definite (principal moments "
                f"{', '.join(f'{v:.4g}' for v in lam)} kg·m²)",
            )
        if lam[0] + lam[1] < lam[2] - _TOL * scale:
            raise URDFError(
                source,
                f"{where}: principal moments {', '.join(f'{v:.4g}' for v in lam)} kg·m² break "
                "the triangle inequality I1 + I2 >= I3: no rigid body has them",
            )


_MOVING = ("revolute", "continuous", "prismatic")


def _numbers(text: str | None, default: str) -> list[float] | None:
    """The numbers of an ``xyz``/``rpy`` attribute (None when they are not numbers)."""
    try:
        return [float(v) for v in (text if text is not None else default).split()]
    except ValueError:
        return None


def check_joints(xml: str, source: str) -> None:
    """Refuse a joint that cannot be simulated as written, naming it: a moving joint whose
    ``<axis>`` is (0, 0, 0) or not finite; a joint with two ``<limit>`` or two ``<dynamics>``
    elements (the parser would keep the first and ignore the rest, a negative damping
    included); a revolute or prismatic joint whose lower limit is above its upper (it would
    have no limit at all; lower = upper, as some URDFs write for "none", stays allowed); or an
    ``<origin>`` (of a joint, or a link's inertial, visual or collision element) whose numbers
    are not finite.

    Raises:
        URDFError: The first such joint or link.
    """
    root = ET.fromstring(xml)
    for joint in root.iter("joint"):
        _check_joint(joint, source)
    _check_origins(root, source)


def _check_joint(joint: ET.Element, source: str) -> None:
    """One ``<joint>``: its axis, its single ``<limit>`` and ``<dynamics>``, lower ≤ upper."""
    name = joint.get("name", "?")
    axis = joint.find("axis")
    if joint.get("type") in _MOVING and axis is not None:
        xyz = _numbers(axis.get("xyz"), "1 0 0")
        if xyz is None or len(xyz) != 3 or not np.all(np.isfinite(xyz)):
            raise URDFError(
                source, f"joint {name!r}: axis {axis.get('xyz')!r} is not 3 finite numbers"
            )
        if not any(xyz):
            raise URDFError(
                source, f"joint {name!r} has axis (0, 0, 0): a moving joint needs a direction"
            )
    for tag in ("limit", "dynamics"):
        found = joint.findall(tag)
        if len(found) > 1:
            said = "; ".join(
                " ".join(f'{k}="{v}"' for k, v in element.attrib.items()) or "(empty)"
                for element in found
            )
            raise URDFError(
                source,
                f"joint {name!r} has {len(found)} <{tag}> elements ({said}): the URDF parser "
                "reads the first and silently ignores the others; keep one",
            )
    limit = joint.find("limit")
    if joint.get("type") in ("revolute", "prismatic") and limit is not None:
        bounds = [_numbers(limit.get(k), "0") for k in ("lower", "upper")]
        if all(b is not None and len(b) == 1 for b in bounds):
            lower, upper = bounds[0][0], bounds[1][0]  # type: ignore[index]
            if lower > upper:
                unit = "rad" if joint.get("type") == "revolute" else "m"
                raise URDFError(
                    source,
                    f'joint {name!r}: <limit lower="{limit.get("lower", "0")}" upper='
                    f'"{limit.get("upper", "0")}"> has its lower limit above its upper '
                    f"({lower:g} > {upper:g} {unit}; an absent one is 0): the joint would "
                    "have no range at all; swap them",
                )


def _check_origins(root: ET.Element, source: str) -> None:
    """Every ``<origin>`` of a joint or a link's inertial, visual or collision: finite numbers."""
    for parent in root.iter():
        origin = parent.find("origin")
        if origin is None or parent.tag not in ("joint", "inertial", "visual", "collision"):
            continue
        for attr in ("xyz", "rpy"):
            values = _numbers(origin.get(attr), "0 0 0")
            if values is not None and not np.all(np.isfinite(values)):
                owner = parent if parent.tag == "joint" else _owner(root, parent)
                what = f"{owner.tag} {owner.get('name', '?')!r}"
                where = "" if parent.tag == "joint" else f" {parent.tag}"
                raise URDFError(
                    source,
                    f"{what}:{where} origin {attr}={origin.get(attr)!r} is not finite",
                )


def _owner(root: ET.Element, element: ET.Element) -> ET.Element:
    for link in root.iter("link"):
        if any(child is element for child in link):
            return link
    return element


def mimic_joints(xml: str) -> dict[str, str]:
    """Joints with a ``<mimic>`` element: name -> the joint it follows."""
    out = {}
    for joint in ET.fromstring(xml).iter("joint"):
        mimic = joint.find("mimic")
        if mimic is not None and joint.get("type") in _MOVING:
            out[joint.get("name", "?")] = mimic.get("joint", "?")
    return out


def mesh_uris(xml: str) -> list[str]:
    """The ``filename`` of every ``<mesh>`` element (visual and collision)."""
    return [m.get("filename", "") for m in ET.fromstring(xml).iter("mesh")]


def _inside(path: Path, root: Path) -> bool:
    return path == root or path.is_relative_to(root)


def check_mesh_paths(xml: str, source: str, package_dirs: list[str], urdf_dir: Path | None) -> None:
    """Every mesh file stays inside the robot's package folders.

    * ``package://NAME/rest`` is ``DIR/NAME/rest`` for a package folder ``DIR``; ``NAME`` must
      be a plain name and the resolved file (``..`` and symbolic links followed) must lie in
      ``DIR/NAME``.
    * A relative or absolute path, or a ``file://`` URI, must resolve inside the URDF's folder
      or the folder above it (``robot_description/urdf/x.urdf`` → ``robot_description/``).

    So a URDF cannot pull an arbitrary file into a "self-contained" HTML export.

    Raises:
        URDFError: A mesh path that leaves those folders, naming the path.
    """
    local_roots = []
    if urdf_dir is not None:
        local_roots = [Path(urdf_dir).resolve(), Path(urdf_dir).resolve().parent]
    for uri in mesh_uris(xml):
        if uri.startswith("package://"):
            name, _, rest = uri[len("package://") :].partition("/")
            ok = name not in ("", ".", "..") and "\\" not in name
            if ok:
                homes = [(Path(d) / name).resolve() for d in package_dirs]
                existing = [h for h in homes if (h / rest).exists()] or homes[:1]
                ok = bool(existing) and all(_inside((h / rest).resolve(), h) for h in existing)
            allowed = f"its package folder {name!r} under {', '.join(package_dirs) or '(none)'}"
        else:
            raw = Path(uri[len("file://") :] if uri.startswith("file://") else uri)
            base = Path(urdf_dir) if urdf_dir is not None else Path.cwd()
            target = (raw if raw.is_absolute() else base / raw).resolve()
            ok = any(_inside(target, r) for r in local_roots)
            allowed = ", ".join(str(r) for r in local_roots) or "(no URDF folder)"
        if not ok:
            raise URDFError(
                source, f"mesh {uri!r} leaves the robot's package folders (allowed: {allowed})"
            )
