"""The physical side of an experiment from a validated config: the robots (payload, locked
joints), the initial state and its checks, the wall, joint friction and the null-space task.

Shapes that depend on the robot are checked here, each problem under its dotted key, before
anything runs. Plug-in sections are built by their own ``from_config``.
"""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
import pinocchio as pin

from ..exceptions import ImpedanceLabError
from ..plugin_guard import build_plugin
from ..plugins import REGISTRIES, BuildContext
from .schema import ExperimentConfig

__all__ = [
    "PlantSetup",
    "build_plant",
    "check_start",
    "disturbances",
    "joint_friction",
    "plugin",
    "setup",
]


def plugin(ctx: BuildContext, section: str, config: Any) -> Any:
    """Build the plug-in configured at ``section`` by its own ``from_config`` (a user's
    plug-in inside the guard of :mod:`impedance_lab.plugin_guard`)."""
    return build_plugin(REGISTRIES[section], config, section, ctx.at(section))


class PlantSetup(NamedTuple):
    """The physical side of an experiment, built from the robot, initial-state and
    environment sections (what a viewer needs, without controller or task).

    Attributes:
        plant_robot: The simulated robot (payload included).
        controller_robot: The model the controller believes.
        wall: The environment (None only while problems are pending).
        q0: Initial joint positions [rad], shape (nq,).
        dq0: Initial joint velocities [rad/s], shape (nv,).
    """

    plant_robot: Any
    controller_robot: Any
    wall: Any
    q0: np.ndarray | None
    dq0: np.ndarray | None


def _robots(cfg: ExperimentConfig, ctx: BuildContext) -> tuple[Any, Any]:
    from ..robot import RobotModel

    rc = cfg.robot
    if len(set(rc.task_axes)) != len(rc.task_axes):
        ctx.problems.append(("robot.task_axes", f"duplicate axes in {rc.task_axes}"))
    gravity_or_none = ctx.at("robot").vector("gravity", rc.gravity, 3, "x, y, z in m/s²")
    ctx.check()
    gravity = [float(g) for g in np.asarray(gravity_or_none)]  # [m/s²], (3,)

    cache = ctx.robot_cache

    def load(urdf: str | None):
        if urdf is None:
            assert rc.stock is not None  # the schema requires exactly one of urdf, stock
            if cache is None:
                return RobotModel.from_example_robot_data(
                    rc.stock, rc.tool_frame, rc.task_axes, gravity
                )
            from ..robot.loading import stock_robot_urdf

            urdf = str(stock_robot_urdf(rc.stock))
        if cache is not None:
            return cache.from_urdf(urdf, rc.tool_frame, rc.task_axes, gravity)
        return RobotModel.from_urdf(urdf, rc.tool_frame, rc.task_axes, gravity)

    plant_robot = load(rc.urdf)
    controller_robot = load(rc.controller_urdf) if rc.controller_urdf else plant_robot.copy()
    _check_mimic_and_locks(cfg, ctx, plant_robot, controller_robot)
    shapes = [(r.nq, r.nv, r.continuous_joints) for r in (plant_robot, controller_robot)]
    if rc.controller_urdf and shapes[0] != shapes[1]:
        (nq, nv, cont), (cnq, cnv, ccont) = shapes
        ctx.problems.append(
            (
                "robot.controller_urdf",
                f"has nq = {cnq}, nv = {cnv} (continuous: {', '.join(ccont) or 'none'}) where the "
                f"plant has nq = {nq}, nv = {nv} (continuous: {', '.join(cont) or 'none'}): the "
                "controller's model needs the same joints, continuous where the plant's are",
            )
        )
        ctx.check()
    if rc.locked_joints:
        names, values = list(rc.locked_joints), list(rc.locked_joints.values())
        try:
            plant_robot = plant_robot.with_locked_joints(names, values)
            controller_robot = controller_robot.with_locked_joints(names, values)
        except KeyError as exc:
            ctx.problems.append(("robot.locked_joints", str(exc.args[0])))
            ctx.check()
    if rc.payload is not None and rc.payload.mass > 0:
        offset = ctx.at("robot.payload").vector(
            "offset", rc.payload.offset, 3, "tool-frame x, y, z in m"
        )
        ctx.check()
        assert offset is not None  # else a problem was recorded and raised
        reach = arm_reach(plant_robot)
        distance = float(np.linalg.norm(offset))
        if distance > reach:
            ctx.problems.append(
                (
                    "robot.payload.offset",
                    f"{distance:.4g} m from the tool is beyond the arm's reach {reach:.4g} m "
                    "(the sum of its joint-to-joint and joint-to-tool distances): a payload is "
                    "held within that bound",
                )
            )
            ctx.check()
        plant_robot = plant_robot.with_payload(rc.payload.mass, offset)
    n, nv = plant_robot.n_task, plant_robot.nv
    if n > nv:
        ctx.problems.append(
            (
                "robot.task_axes",
                f"{n} task axes {rc.task_axes} for {nv} joints: a task may have at most as many "
                f"axes as the arm has joints, choose at most {nv} among x y z rx ry rz",
            )
        )
        ctx.check()
    return plant_robot, controller_robot


def arm_reach(robot) -> float:
    """An upper bound of how far any point of the arm gets from its base (the world origin)
    [m]: the sum of the distances between consecutive joints and from the tool's joint to the
    tool frame, plus each prismatic joint's largest travel (inf when one has no limit)."""
    model = robot.model
    reach = sum(
        float(np.linalg.norm(model.jointPlacements[j].translation)) for j in range(1, model.njoints)
    )
    lower, upper = robot.position_limits
    for j in range(1, model.njoints):
        kind = model.joints[j].shortname()
        if kind in ("JointModelPX", "JointModelPY", "JointModelPZ") or "Prismatic" in kind:
            i = model.joints[j].idx_q
            if not robot.bounded_coordinates[i]:
                return float("inf")  # no range that binds: no bound on the reach
            reach += max(abs(float(lower[i])), abs(float(upper[i])))
    return reach + float(np.linalg.norm(model.frames[robot.tool_frame_id].placement.translation))


def _check_mimic_and_locks(
    cfg: ExperimentConfig, ctx: BuildContext, plant_robot, controller_robot
) -> None:
    """Refuse a ``<mimic>`` joint that is not locked (it would move freely: neither engine
    couples it) unless ``robot.mimic: independent`` says so, and a locked joint held outside
    its URDF limits."""
    from ..robot.inspection import mimic_joints

    rc = cfg.robot
    robots = [("robot.urdf" if rc.urdf else "robot.stock", plant_robot)]
    if rc.controller_urdf:
        robots.append(("robot.controller_urdf", controller_robot))
    for key, robot in robots if rc.mimic == "refuse" else []:
        for name, leader in mimic_joints(robot.urdf_xml or "<robot/>").items():
            if name in rc.locked_joints or not robot.model.existJointName(name):
                continue
            ctx.problems.append(
                (
                    key,
                    f"joint {name!r} is a <mimic> joint (it follows {leader!r}), which is not "
                    "simulated: it would move on its own; lock it (robot.locked_joints: "
                    f"{{{name}: VALUE}}), remove its <mimic> element, or accept it as an independent "
                    "joint (robot.mimic: independent)",
                )
            )
            break
    lower, upper = plant_robot.position_limits
    model = plant_robot.model
    for name, value in rc.locked_joints.items():
        if not model.existJointName(name):
            continue  # with_locked_joints names the joints there are
        j = model.joints[model.getJointId(name)]
        if j.nq != 1:
            continue
        lo, hi = float(lower[j.idx_q]), float(upper[j.idx_q])
        if (
            np.isfinite(lo)
            and np.isfinite(hi)
            and hi > lo
            and not lo - 1e-12 <= value <= hi + 1e-12
        ):
            ctx.problems.append(
                (
                    f"robot.locked_joints.{name}",
                    f"{value:g} is outside the joint's URDF limits [{lo:g}, {hi:g}]",
                )
            )
    ctx.check()


def _initial_state(cfg: ExperimentConfig, ctx: BuildContext, plant_robot, controller_robot):
    from ..robot import planar_2link_ik, solve_ik
    from ..robot.ik import UnreachableTarget

    ist, rc = cfg.initial_state, cfg.robot
    n, nv = plant_robot.n_task, plant_robot.nv
    at = ctx.at("initial_state")
    if (ist.q is None) == (ist.ik is None):
        at.problem("", "give exactly one of initial_state.q or initial_state.ik")
        ctx.check()
    # Rotational task coordinates are measured from a reference orientation.
    ref = rc.orientation_reference
    seed = None
    if ist.ik is not None:
        seed_value = ist.ik.seed if ist.ik.seed is not None else np.zeros(nv)
        seed = at.vector("ik.seed", seed_value, nv, "joint positions in rad")
        if seed is not None:  # joint angles θ → Pinocchio's q (cos θ, sin θ: continuous)
            seed = plant_robot.configuration(seed)
    if ref == "identity":
        R_ref = np.eye(3)
    elif ref == "initial":
        q_ref = ist.q if ist.q is not None else seed
        R_ref = None
        if ist.q is not None and len(ist.q) == nv:
            q_ref = plant_robot.configuration(ist.q)
        if q_ref is not None and len(q_ref) == plant_robot.nq:
            R_ref = plant_robot.tool_pose(q_ref).rotation_tool_in_world
    else:
        rpy = ctx.at("robot").vector("orientation_reference", ref, 3, "roll, pitch, yaw in rad")
        R_ref = pin.rpy.rpyToMatrix(*rpy) if rpy is not None else None
    if R_ref is not None:
        plant_robot.set_rotation_reference(R_ref)
        controller_robot.set_rotation_reference(R_ref)

    q0 = None
    if ist.q is not None:
        what = "joint positions in rad"
        if not plant_robot.vector_space:
            what = "one angle per joint in rad: a continuous joint's θ, not its cos and sin"
        theta0 = at.vector("q", ist.q, nv, what)
        # The user writes joint angles θ (one per joint); the state holds Pinocchio's q.
        q0 = None if theta0 is None else plant_robot.configuration(theta0)
    elif ist.ik is not None:
        axes = ", ".join(plant_robot.task_axes)
        target = at.vector("ik.position", ist.ik.position, n, f"one per task axis {axes}")
        if target is not None and seed is not None:
            try:
                if nv == 2 and plant_robot.task_axes == ("x", "y") and ist.ik.seed is None:
                    q0 = planar_2link_ik(plant_robot, target, ist.ik.elbow).q
                else:
                    q0 = solve_ik(plant_robot, target, seed).q
            except (UnreachableTarget, ImpedanceLabError) as exc:
                at.problem("ik.position", str(exc))
    dq_value = ist.dq if ist.dq is not None else np.zeros(nv)
    dq0 = at.vector("dq", dq_value, nv, "joint velocities in rad/s")
    return q0, dq0


def _wall(cfg: ExperimentConfig, ctx: BuildContext):
    from ..environment import Wall
    from ..environment.wall import SurfaceFeature, unit_direction

    ec = cfg.environment
    if ec.wall is None and ec.surface is None:  # free space: nothing of a wall may be given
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
    features = []
    for i, f in enumerate(ec.wall.features):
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


def joint_friction(cfg: ExperimentConfig, ctx: BuildContext, robot):
    """The plant's joint friction: ``robot.joint_friction`` when given (it replaces the URDF's
    values on every joint), else the plant URDF's ``<dynamics damping friction>`` (as Pinocchio
    reads them into ``model.damping`` and ``model.friction``, of the reduced model when joints
    are locked) unless ``robot.urdf_dynamics: ignore``; None when every value is zero (the
    frictionless plant, bit for bit as without friction)."""
    from ..simulation import JointFriction
    from .schema import JointFrictionConfig

    rc = cfg.robot
    jf = rc.joint_friction
    if jf is not None:
        at = ctx.at("robot.joint_friction")
        viscous = at.vector("viscous", jf.viscous, robot.nv, "one per joint in N·m·s/rad")
        coulomb = at.vector("coulomb", jf.coulomb, robot.nv, "one per joint in N·m")
        for key, value in (("viscous", viscous), ("coulomb", coulomb)):
            if value is not None and np.any(value < 0):
                at.problem(key, "must be non-negative")
        ctx.check()
        assert viscous is not None and coulomb is not None
        return JointFriction(viscous, coulomb, jf.slip_speed, ("config",) * robot.nv)
    if rc.urdf_dynamics == "ignore":
        return None
    viscous = np.array(robot.model.damping, float)  # [N·m·s/rad | N·s/m], (nv,)
    coulomb = np.array(robot.model.friction, float)  # [N·m | N], (nv,)
    key = "robot.urdf" if rc.urdf else "robot.stock"
    model = robot.model
    for j in range(1, model.njoints):
        sl = slice(model.joints[j].idx_v, model.joints[j].idx_v + model.joints[j].nv)
        for attr, values in (("damping", viscous[sl]), ("friction", coulomb[sl])):
            if not (np.all(np.isfinite(values)) and np.all(values >= 0)):
                ctx.problems.append(
                    (
                        key,
                        f"joint {model.names[j]!r} declares <dynamics {attr}="
                        f'"{", ".join(f"{v:g}" for v in values)}">: it must be a finite '
                        "number >= 0; fix the URDF, or set robot.urdf_dynamics: ignore or "
                        "robot.joint_friction",
                    )
                )
    ctx.check()
    if not (np.any(viscous) or np.any(coulomb)):
        return None
    sources = tuple("urdf" if b or c else "none" for b, c in zip(viscous, coulomb, strict=True))
    slip_speed = JointFrictionConfig.model_fields["slip_speed"].default  # [rad/s]
    return JointFriction(viscous, coulomb, float(slip_speed), sources)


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


def _null_space(cfg: ExperimentConfig, ctx: BuildContext, robot, q0):
    """The posture task of a redundant arm (None for a square task)."""
    from ..signals import NullSpaceTask

    ns = cfg.task.null_space
    if robot.n_task == robot.nv:
        if ns is not None:
            ctx.problems.append(
                (
                    "task.null_space",
                    f"the arm has no spare joint ({robot.n_task} task axes for {robot.nv} "
                    "joints): there is no null space to hold a posture in; remove "
                    "task.null_space",
                )
            )
        return None
    ns_posture: Any = None if ns is None else ns.posture
    ns_k: Any = 20.0 if ns is None else ns.stiffness
    ns_d: Any = 5.0 if ns is None else ns.damping
    at = ctx.at("task.null_space")
    joints = "one per joint in rad"
    posture = at.vector("posture", ns_posture, robot.nv, joints) if ns_posture is not None else None
    # The posture in joint angles θ becomes a configuration (cos θ, sin θ: continuous joints).
    posture = (
        q0 if ns_posture is None else None if posture is None else robot.configuration(posture)
    )
    K = at.vector("stiffness", ns_k, robot.nv, "one per joint in N·m/rad")
    D = at.vector("damping", ns_d, robot.nv, "one per joint in N·m·s/rad")
    ctx.check()
    assert K is not None and D is not None
    return NullSpaceTask(np.asarray(posture, float), K, D)


def setup(
    cfg: ExperimentConfig, source: str | None, robot_cache: Any = None
) -> tuple[PlantSetup, BuildContext]:
    """The physical side and the build context of a config (problems collected, not raised).

    Args:
        robot_cache: A :class:`~impedance_lab.robot.cache.RobotCache` the robots (and the
            IAC's base parameters) come from; None: nothing cached.
    """
    ctx = BuildContext("", None, None, cfg.simulation.dt, cfg.task.duration, [], source)
    ctx.robot_cache = robot_cache
    plant_robot, controller_robot = _robots(cfg, ctx)
    ctx.robot, ctx.plant_robot = controller_robot, plant_robot
    q0, dq0 = _initial_state(cfg, ctx, plant_robot, controller_robot)
    wall = _wall(cfg, ctx)
    if q0 is not None:
        ctx.null_space = _null_space(cfg, ctx, controller_robot, q0)
    if cfg.simulation.singularity == "damped":
        ctx.singularity_damping = cfg.simulation.singularity_damping
    return PlantSetup(plant_robot, controller_robot, wall, q0, dq0), ctx


def _fmt(v: np.ndarray) -> str:
    return "(" + ", ".join(f"{x:.4f}" for x in v) + ")"


def _surface_name(cfg) -> str:
    """'wall', or the surface's kind ('sphere', 'cylinder', 'plane'), for messages."""
    surface = cfg.environment.surface
    return "wall" if surface is None else str(getattr(surface, "kind", "surface"))


def check_start(cfg, ctx: BuildContext, robot, wall, q0, position_profile) -> None:
    """The initial tool is at task.position's start and on the wall (not inside it), within
    ``initial_state.tolerance``: a moved wall or start must not silently begin deep in it."""
    tol = cfg.initial_state.tolerance
    x0 = robot.kinematics(q0, np.zeros(robot.nv)).position  # [m | rad], (n,)
    x_d0 = np.asarray(position_profile(0.0).position, float)
    gap = np.abs(robot.task_difference(x_d0, x0)) if x_d0.shape == x0.shape else None
    if gap is not None and gap.max() > tol:
        nl = len(robot.translational_rows)
        where = [f"{gap[:nl].max() * 1e3:.3g} mm"] if nl and gap[:nl].max() > tol else []
        if gap[nl:].size and gap[nl:].max() > tol:
            where.append(f"{gap[nl:].max() * 1e3:.3g} mrad")
        ctx.problems.append(
            (
                "initial_state",
                f"the initial tool {_fmt(x0)} is {' and '.join(where)} from task.position's "
                f"start {_fmt(x_d0)} [m | rad] (tolerance {tol:g}): move one of them",
            )
        )
    if wall is not None:
        p0 = robot.tool_pose(q0).position_tool_in_world
        depth = wall.penetration(p0)  # [m], > 0 inside
        if depth > tol:
            force = wall.stiffness(0.0) * depth
            ctx.problems.append(
                (
                    "initial_state",
                    f"the initial tool {_fmt(p0)} m starts {depth * 1e3:.3g} mm inside the "
                    f"{_surface_name(cfg)} "
                    f"(about {force:.3g} N at t = 0; tolerance {tol * 1e3:g} mm)",
                )
            )
        elif cfg.initial_state.on_wall is not False and depth < -tol:
            ctx.problems.append(
                (
                    "initial_state",
                    f"the initial tool {_fmt(p0)} m is {-depth * 1e3:.3g} mm off the "
                    f"{_surface_name(cfg)}"
                    + ("" if wall.turning else f" through {_fmt(wall.point)} m")
                    + f" (tolerance {tol * 1e3:g} mm); set "
                    "initial_state.on_wall: false for a start in free space",
                )
            )
    ctx.check()


def build_plant(
    cfg: ExperimentConfig, source: str | None = None, robot_cache: Any = None
) -> PlantSetup:
    """Only the physical side of a config (robots, initial state, wall): no controller is
    built, no base parameters identified. Raises :class:`ConfigError` on any problem.
    ``robot_cache``: as for :func:`setup`."""
    setup_, ctx = setup(cfg, source, robot_cache)
    ctx.check()
    return setup_
