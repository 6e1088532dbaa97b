"""The ``environment`` section of a config: the wall or the surface plug-in with its contact
law (stiffness, damping, friction), and the wrench disturbances on the plant's frames.

Shapes that depend on the robot are checked here, each problem under its dotted key.
"""

from __future__ import annotations

import numpy as np

from ..plugin_guard import build_plugin
from ..plugins import BuildContext
from .plugin import plugin
from .robot import arm_reach
from .schema import ExperimentConfig

__all__ = ["disturbances"]


def _wall(cfg: ExperimentConfig, ctx: BuildContext):
    """The environment: a wall (``environment.wall``), a surface plug-in
    (``environment.surface``) or None (free space, where no contact key may be given)."""
    from ..environment import Wall

    ec = cfg.environment
    if ec.wall is None and ec.surface is None:  # free space: nothing of a wall may be given
        _free_space(cfg, ctx)
        return None
    for key, what in (
        ("stiffness", "a stiffness-profile plug-in, e.g. {kind: constant, value: 10000.0} [N/m]"),
        ("damping", "B_e, a number >= 0 [N·s/m]"),
    ):
        if getattr(ec, key) is None:
            ctx.problems.append(
                (f"environment.{key}", f"is required with a wall or a surface: expected {what}")
            )
    if ec.stiffness is None or ec.damping is None:
        return None
    if ec.surface is not None:
        return _surface(cfg, ctx)
    assert ec.wall is not None  # neither wall nor surface returned above (free space)
    at = ctx.at("environment.wall")
    point = at.vector("point", ec.wall.point, 3, "x, y, z in m")
    normal = at.vector("normal", ec.wall.normal, 3, "x, y, z")
    if normal is not None and not np.any(normal):
        at.problem("normal", "must be non-zero")
        normal = None
    features = _features(cfg, at, normal)
    stiffness = plugin(ctx, "environment.stiffness", ec.stiffness)
    if point is None or normal is None:
        return None
    retreat = ec.wall.retreat
    friction = ec.friction
    return Wall(
        point,
        normal,
        stiffness,
        ec.damping,
        friction=friction.mu if friction is not None else 0.0,
        slip_speed=friction.slip_speed if friction is not None else 1e-3,
        retreat_times=retreat.times if retreat is not None else None,
        retreat_values=retreat.values if retreat is not None else None,
        features=features,
    )


def _free_space(cfg: ExperimentConfig, ctx: BuildContext) -> None:
    """Free space (no wall, no surface): a contact key or ``initial_state.on_wall`` is refused."""
    ec = cfg.environment
    for key, what in (
        ("stiffness", "K_e"),
        ("damping", "B_e"),
        ("friction", "the wall's friction"),
    ):
        if getattr(ec, key) is not None:
            ctx.problems.append(
                (
                    f"environment.{key}",
                    f"{what} is given but there is no environment.wall or "
                    "environment.surface (free space, no contact): remove it, or add a "
                    "wall or a surface",
                )
            )
    if cfg.initial_state.on_wall:
        ctx.problems.append(
            (
                "initial_state.on_wall",
                "is true but there is no environment.wall or environment.surface (free "
                "space): remove it or set it false",
            )
        )


def _features(cfg: ExperimentConfig, at: BuildContext, normal) -> list:
    """The wall's features (bands along a unit tangent direction, start and end [m], depth
    [m]); None ``normal`` (a problem already recorded): only their shapes are checked."""
    from ..environment.wall import SurfaceFeature, unit_direction

    assert cfg.environment.wall is not None
    features = []
    for i, f in enumerate(cfg.environment.wall.features):
        along = at.vector(f"features[{i}].along", f.along, 3, "x, y, z")
        if along is None or normal is None:
            continue
        n = unit_direction(normal)
        a = np.asarray(along, float)
        length = float(np.linalg.norm(a))
        if abs(length - 1.0) > 1e-6:
            at.problem(
                f"features[{i}].along",
                f"must be a unit vector (its length is {length:.6g})"
                + (": a band needs a direction" if length == 0 else ""),
            )
            continue
        tangent = a - float(a @ n) * n
        if float(np.linalg.norm(tangent)) < 1e-9 * float(np.linalg.norm(a)):
            at.problem(f"features[{i}].along", "must not be along the wall normal")
            continue
        features.append(SurfaceFeature(tangent / np.linalg.norm(tangent), f.start, f.end, f.depth))
    return features


def _surface(cfg: ExperimentConfig, ctx: BuildContext):
    """The ``environment.surface`` plug-in with the environment's contact law attached."""
    ec = cfg.environment
    surface = plugin(ctx, "environment.surface", ec.surface)
    stiffness = plugin(ctx, "environment.stiffness", ec.stiffness)
    if surface is None or stiffness is None:
        return None
    # s is a distance (|∇s| = 1): every point p within the arm's reach ρ of the base has
    # s(p) >= s(base) − ρ, so a surface with s(base) > ρ is never touched.
    reach, gap = arm_reach(ctx.plant_robot), surface.signed_distance(np.zeros(3))
    if gap > reach:
        ctx.problems.append(
            (
                "environment.surface",
                f"the {getattr(ec.surface, 'kind', 'surface')}'s nearest point is {gap:.4g} m "
                f"from the robot's base, beyond the arm's reach {reach:.4g} m (the sum of its "
                "joint-to-joint and joint-to-tool distances): the tool can never touch it; move "
                "it closer or make it larger",
            )
        )
        return None
    friction = ec.friction
    return surface.with_contact(
        stiffness,
        ec.damping,
        friction.mu if friction is not None else 0.0,
        friction.slip_speed if friction is not None else 1e-3,
    )


def disturbances(cfg: ExperimentConfig, ctx: BuildContext, robot) -> list:
    """The wrenches of ``environment.disturbances`` on the plant ``robot`` (its frames)."""
    from ..environment.disturbances import WrenchDisturbance
    from ..plugins import DISTURBANCE_PROFILES

    out = []
    model = robot.model
    for i, dc in enumerate(cfg.environment.disturbances):
        where = f"environment.disturbances[{i}]"
        if not model.existFrame(dc.frame):
            names = ", ".join(repr(f.name) for f in model.frames if f.name != "universe")
            ctx.problems.append(
                (
                    f"{where}.frame",
                    f"no frame {dc.frame!r} in the plant's model; its frames: {names}",
                )
            )
            continue
        if model.frames[model.getFrameId(dc.frame)].parentJoint == 0:
            moving = ", ".join(
                repr(f.name) for f in model.frames if f.parentJoint != 0 and f.name != "universe"
            )
            ctx.problems.append(
                (
                    f"{where}.frame",
                    f"{dc.frame!r} is fixed to the world (no joint moves it): a wrench there "
                    f"moves nothing; one of the moving frames: {moving}",
                )
            )
            continue
        if dc.force is None and dc.torque is None:
            ctx.problems.append(
                (
                    where,
                    f"a wrench at {dc.frame!r} with neither force nor torque pushes nothing: "
                    "give force, torque or both (disturbance-profile plug-ins, e.g. force: "
                    "{kind: constant, value: [0, 0, -10]} [N]), or remove it",
                )
            )
            continue
        profiles = []
        for key in ("force", "torque"):
            config = getattr(dc, key)
            at = f"{where}.{key}"
            profiles.append(
                None
                if config is None
                else build_plugin(DISTURBANCE_PROFILES, config, at, ctx.at(at))
            )
        out.append(WrenchDisturbance(dc.frame, model.getFrameId(dc.frame), *profiles))
    return out
