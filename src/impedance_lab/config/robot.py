"""The ``robot`` section of a config: the plant's robot and the controller's model (payload,
locked joints, ``<mimic>`` joints), the arm's reach and the plant's joint friction.

Shapes that depend on the robot are checked here, each problem under its dotted key.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..plugins import BuildContext
from .schema import ExperimentConfig

__all__ = ["arm_reach", "joint_friction"]


def _robots(cfg: ExperimentConfig, ctx: BuildContext) -> tuple[Any, Any]:
    """The plant's robot and the controller's model: loaded (from the cache when given),
    joints locked, payload attached, and their shapes checked against each other and the task."""
    rc = cfg.robot
    if len(set(rc.task_axes)) != len(rc.task_axes):
        ctx.problems.append(("robot.task_axes", f"duplicate axes in {rc.task_axes}"))
    gravity_or_none = ctx.at("robot").vector("gravity", rc.gravity, 3, "x, y, z in m/s²")
    ctx.check()
    gravity = [float(g) for g in np.asarray(gravity_or_none)]  # [m/s²], (3,)

    plant_robot = _load(cfg, ctx, rc.urdf, gravity)
    controller_robot = (
        _load(cfg, ctx, rc.controller_urdf, gravity) if rc.controller_urdf else plant_robot.copy()
    )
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
        plant_robot = _with_payload(cfg, ctx, plant_robot)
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


def _load(cfg: ExperimentConfig, ctx: BuildContext, urdf: str | None, gravity: list[float]):
    """One robot model: from ``urdf``, or the stock robot when None (through the build's
    robot cache when it has one)."""
    from ..robot import RobotModel

    rc, cache = cfg.robot, ctx.robot_cache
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


def _with_payload(cfg: ExperimentConfig, ctx: BuildContext, plant_robot):
    """The plant robot with ``robot.payload`` (mass [kg] at a tool-frame offset [m], within the
    arm's reach) attached."""
    payload = cfg.robot.payload
    assert payload is not None
    offset = ctx.at("robot.payload").vector("offset", payload.offset, 3, "tool-frame x, y, z in m")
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
    return plant_robot.with_payload(payload.mass, offset)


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
