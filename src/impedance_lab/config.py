"""YAML experiments: loading (with ``extends:``), overrides, validation, and building a run.

A config file is a mapping; ``extends: other.yaml`` (or a list) deep-merges this file over the
named ones (paths relative to this file). ``--set a.b=VALUE`` overrides parse VALUE as YAML.
Validation is pydantic v2 with unknown keys forbidden; every problem is reported with its
dotted key and what was expected, as a :class:`~impedance_lab.exceptions.ConfigError`.
Shapes that depend on the robot (one value per task axis, per joint, per parameter) are
checked when the experiment is built, still before the simulation starts.

Relative paths (URDF files) are resolved against the directory of the file that set them.
"""

from __future__ import annotations

import copy
import typing
from pathlib import Path
from typing import Annotated, Any, Literal, NamedTuple

import numpy as np
import pinocchio as pin
import yaml
from pydantic import BaseModel, ConfigDict, Field, ValidationError, field_validator

from .exceptions import ConfigError, ImpedanceLabError

__all__ = [
    "ExperimentConfig",
    "PlantSetup",
    "apply_overrides",
    "build_experiment",
    "build_plant",
    "load_config",
    "load_raw",
    "validate_config",
]

Vector = list[float]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False)


# --------------------------------------------------------------------------- robot
class IKStart(_Strict):
    """Initial joints from the tool position: closed form for planar 2R, else numerical."""

    position: Vector = Field(description="Tool target in task coordinates [m | rad].")
    elbow: Literal[1, -1] = Field(1, description="Planar 2R branch: sign of q2.")
    seed: Vector | None = Field(None, description="Numerical IK seed [rad] (non-2R arms).")


class InitialState(_Strict):
    """Initial state of the plant."""

    q: Vector | None = Field(None, description="Joint positions [rad].")
    ik: IKStart | None = None
    dq: Vector | None = Field(None, description="Joint velocities [rad/s]; default zero.")


class PayloadConfig(_Strict):
    """A point mass rigidly attached to the tool of the simulated robot."""

    mass: NonNegativeFloat = Field(description="[kg]")
    offset: Vector = Field([0.0, 0.0, 0.0], description="Offset in the tool frame [m].")


class RobotConfig(_Strict):
    """The simulated robot and the one the controller believes."""

    urdf: str | None = Field(None, description="URDF path, relative to the config file.")
    stock: str | None = Field(None, description="example-robot-data robot name, e.g. ur5.")
    tool_frame: str = "tool"
    task_axes: list[Literal["x", "y", "z", "rx", "ry", "rz"]] = ["x", "y"]
    gravity: Vector = Field([0.0, -9.81, 0.0], description="World gravity [m/s²].")
    payload: PayloadConfig | None = Field(None, description="Unknown to the controller.")
    orientation_reference: Literal["initial", "identity"] | list[float] = Field(
        "initial",
        description="Where rotational task coordinates are 0: the initial tool orientation, "
        "the world axes, or roll-pitch-yaw [rad].",
    )
    controller_urdf: str | None = Field(
        None, description="URDF the controller believes; default: the plant's."
    )

    def model_post_init(self, __context: Any) -> None:
        if (self.urdf is None) == (self.stock is None):
            raise ValueError("give exactly one of robot.urdf or robot.stock")


# --------------------------------------------------------------------------- environment
class ConstantStiffnessConfig(_Strict):
    kind: Literal["constant"]
    value: NonNegativeFloat = Field(description="K_e [N/m].")


class PaperStiffnessConfig(_Strict):
    """Eq. 24."""

    kind: Literal["paper"]
    base: NonNegativeFloat = 10000.0
    amplitude: float = 1000.0
    switch_time: NonNegativeFloat = 2.0
    decay_rate: NonNegativeFloat = 0.25


class TableStiffnessConfig(_Strict):
    kind: Literal["table"]
    times: list[float] = Field(min_length=1, description="Strictly increasing [s].")
    values: list[NonNegativeFloat] = Field(min_length=1, description="[N/m].")

    def model_post_init(self, __context: Any) -> None:
        if len(self.times) != len(self.values):
            raise ValueError(
                f"times and values must have the same length ({len(self.times)} vs {len(self.values)})"
            )
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("times must be strictly increasing")


StiffnessConfig = Annotated[
    ConstantStiffnessConfig | PaperStiffnessConfig | TableStiffnessConfig,
    Field(discriminator="kind"),
]


class WallConfig(_Strict):
    point: Vector = Field(description="A point of the wall [m], 3 numbers.")
    normal: Vector = Field(description="Outward normal (towards the robot), 3 numbers.")


class SensorConfig(_Strict):
    noise_std: NonNegativeFloat = Field(0.0, description="[N] per axis.")
    seed: int = 0


class EnvironmentConfig(_Strict):
    wall: WallConfig
    stiffness: StiffnessConfig
    damping: NonNegativeFloat = Field(description="B_e [N·s/m].")
    sensor: SensorConfig = SensorConfig()


# --------------------------------------------------------------------------- task
class CycloidalPositionConfig(_Strict):
    kind: Literal["cycloidal"]
    start: Vector = Field(description="Task coordinates [m | rad].")
    goal: Vector
    duration: PositiveFloat | None = Field(None, description="[s]; default task.duration.")


class ConstantPositionConfig(_Strict):
    kind: Literal["constant"]
    position: Vector


class CycloidalForceConfig(_Strict):
    kind: Literal["cycloidal"]
    magnitude: float = Field(description="F [N].")
    duration: PositiveFloat | None = None


class ConstantForceConfig(_Strict):
    kind: Literal["constant"]
    value: float = Field(description="[N].")


class TaskConfig(_Strict):
    duration: PositiveFloat = Field(description="T [s].")
    position: Annotated[
        CycloidalPositionConfig | ConstantPositionConfig, Field(discriminator="kind")
    ]
    force: Annotated[CycloidalForceConfig | ConstantForceConfig, Field(discriminator="kind")]


class ImpedanceConfig(_Strict):
    """Target impedance of eqs. 4–7 (diagonal), one value per task axis."""

    M_d: list[PositiveFloat] = Field(description="[kg]")
    K_d: list[NonNegativeFloat] = Field(description="[N/m]")
    B_d: Literal["critical"] | list[NonNegativeFloat] = Field(
        "critical", description="[N·s/m] or 'critical' = 2 sqrt(M_d K_d)."
    )


# --------------------------------------------------------------------------- controllers
class DACConfig(_Strict):
    """Direct adaptive controller (eqs. 8–14)."""

    kind: Literal["dac"]
    K1: list[PositiveFloat] = Field(description="diag K1 [N·s/m]")
    Lambda: PositiveFloat = Field(description="Λ [1/s]")
    alpha0: NonNegativeFloat | list[NonNegativeFloat] = 0.001
    alpha1: NonNegativeFloat | list[NonNegativeFloat] = 0.0
    beta: PositiveFloat | list[PositiveFloat] = 1.0


class IACConfig(_Strict):
    """Passivity-based adaptive controller (eqs. 15–23)."""

    kind: Literal["iac"]
    K_D: list[PositiveFloat] = Field(description="diag K_D [N·s/m]")
    gamma: PositiveFloat | list[PositiveFloat] = Field(description="diag Γ")
    parameters: Literal["paper", "base"] = "paper"
    p0: list[float] | None = Field(None, description="p̂(0); or use p0_scale.")
    p0_scale: float | list[float] | None = Field(None, description="p̂(0) = scale · p_true.")
    lambda1: PositiveFloat = Field(description="λ1 [1/s]")
    lambda2: NonNegativeFloat = Field(description="λ2 [m/(N·s)]")
    adapt: bool = True

    def model_post_init(self, __context: Any) -> None:
        if (self.p0 is None) == (self.p0_scale is None):
            raise ValueError("give exactly one of p0 or p0_scale")


class BaselineConfig(_Strict):
    """Exact-model inverse dynamics tracking ẍ_t (non-adaptive)."""

    kind: Literal["baseline"]
    Kp: PositiveFloat | list[PositiveFloat] = Field(900.0, description="[1/s²]")
    Kv: PositiveFloat | list[PositiveFloat] = Field(60.0, description="[1/s]")


ControllerConfig = Annotated[DACConfig | IACConfig | BaselineConfig, Field(discriminator="kind")]


class SimulationConfig(_Strict):
    dt: PositiveFloat = Field(description="Control period T_s [s].")
    substeps: Annotated[int, Field(ge=1, le=1000)] = 1
    max_joint_speed: PositiveFloat = Field(50.0, description="[rad/s]")
    max_torque: PositiveFloat = Field(1.0e5, description="[N·m]")
    min_singular_value: NonNegativeFloat = Field(1.0e-3, description="of J [m/rad]; 0 = off")


class ExperimentConfig(_Strict):
    """A whole experiment."""

    name: str = "run"
    description: str = ""
    robot: RobotConfig
    initial_state: InitialState
    environment: EnvironmentConfig
    task: TaskConfig
    impedance: ImpedanceConfig
    controller: ControllerConfig
    simulation: SimulationConfig

    @field_validator("name")
    @classmethod
    def _name_is_a_file_name(cls, v: str) -> str:
        if not v or "/" in v or v.startswith("."):
            raise ValueError("must be a plain name (no '/', not starting with '.')")
        return v


# --------------------------------------------------------------------------- loading
def _deep_merge(base: dict, over: dict) -> dict:
    out = copy.deepcopy(base)
    for key, value in over.items():
        if isinstance(value, dict) and isinstance(out.get(key), dict):
            out[key] = _deep_merge(out[key], value)
        else:
            out[key] = copy.deepcopy(value)
    return out


def _read_yaml(path: Path) -> dict:
    if not path.exists():
        raise ConfigError([("", f"config file {path} does not exist")])
    if not path.is_file():
        raise ConfigError([("", f"{path} is a folder, not a YAML config file")])
    try:
        data = yaml.safe_load(path.read_text())
    except yaml.YAMLError as exc:
        mark = getattr(exc, "problem_mark", None)
        where = f" at line {mark.line + 1}, column {mark.column + 1}" if mark else ""
        problem = getattr(exc, "problem", None) or str(exc)
        raise ConfigError([("", f"YAML syntax error{where}: {problem}")], str(path)) from None
    if data is None:
        data = {}
    if not isinstance(data, dict):
        raise ConfigError(
            [("", f"top level must be a mapping, got {type(data).__name__}")], str(path)
        )
    return data


def _absolutize(data: dict, base_dir: Path) -> dict:
    """Record where relative paths of this file are resolved from."""
    robot = data.get("robot")
    if isinstance(robot, dict):
        robot = dict(robot)
        for key in ("urdf", "controller_urdf"):
            value = robot.get(key)
            if isinstance(value, str) and not Path(value).is_absolute():
                robot[key] = str((base_dir / value).resolve())
        data = {**data, "robot": robot}
    return data


def load_raw(path: str | Path, _seen: tuple[Path, ...] = ()) -> dict:
    """The merged mapping of ``path`` and everything it ``extends``, paths made absolute.

    Raises:
        ConfigError: A missing file, a YAML syntax error, or an ``extends`` cycle.
    """
    path = Path(path).resolve()
    if path in _seen:
        chain = " -> ".join(p.name for p in (*_seen, path))
        raise ConfigError([("extends", f"cycle: {chain}")], str(path))
    data = _absolutize(_read_yaml(path), path.parent)
    parents = data.pop("extends", [])
    if isinstance(parents, str):
        parents = [parents]
    if not isinstance(parents, list) or not all(isinstance(p, str) for p in parents):
        raise ConfigError([("extends", "expected a file name or a list of file names")], str(path))
    merged: dict = {}
    for parent in parents:
        parent_path = path.parent / parent
        if not parent_path.is_file():
            raise ConfigError([("extends", f"{parent_path} does not exist")], str(path))
        merged = _deep_merge(merged, load_raw(parent_path, (*_seen, path)))
    return _deep_merge(merged, data)


def _parse_override(item: str) -> tuple[list[str], Any]:
    if "=" not in item:
        raise ConfigError(
            [("--set", f"{item!r}: expected KEY=VALUE, e.g. controller.K1=[4000,4000]")]
        )
    key, raw = item.split("=", 1)
    parts = key.strip().split(".")
    if not all(parts):
        raise ConfigError([("--set", f"{key!r} is not a dotted key")])
    try:
        value = yaml.safe_load(raw)
    except yaml.YAMLError:
        raise ConfigError([(key, f"value {raw!r} is not valid YAML")]) from None
    return parts, value


def apply_overrides(raw: dict, overrides: list[str], cwd: Path | None = None) -> dict:
    """Apply ``KEY=VALUE`` overrides (VALUE parsed as YAML) to a raw mapping."""
    out = copy.deepcopy(raw)
    for item in overrides:
        parts, value = _parse_override(item)
        node = out
        for i, part in enumerate(parts[:-1]):
            nxt = node.get(part)
            if nxt is None:
                nxt = node[part] = {}
            if not isinstance(nxt, dict):
                where = ".".join(parts[: i + 1])
                raise ConfigError(
                    [(where, f"is a value, not a section; cannot set {'.'.join(parts)}")]
                )
            node = nxt
        if (
            parts[0] == "robot"
            and parts[-1] in ("urdf", "controller_urdf")
            and isinstance(value, str)
        ):
            value = str(((cwd or Path.cwd()) / value).resolve())
        node[parts[-1]] = value
    return out


def _models_in(annotation) -> list[type[BaseModel]]:
    """Every pydantic model class inside an annotation (through Optional, unions, Annotated)."""
    if isinstance(annotation, type) and issubclass(annotation, BaseModel):
        return [annotation]
    out: list[type[BaseModel]] = []
    for arg in typing.get_args(annotation):
        out.extend(_models_in(arg))
    return out


def _model_at(loc: tuple) -> type[BaseModel] | None:
    """The config section reached by an error location (for listing its valid keys).

    Discriminated unions put the member's tag in the location ('controller', 'dac', ...):
    the tag picks the member with that ``kind``.
    """
    current: type[BaseModel] = ExperimentConfig
    parts = list(loc)
    while parts:
        part = parts.pop(0)
        field = current.model_fields.get(part) if isinstance(part, str) else None
        if field is None:
            return None
        members = _models_in(field.annotation)
        if not members:
            return None
        if len(members) > 1:
            tag = parts.pop(0) if parts else None
            members = [
                m for m in members if tag in typing.get_args(m.model_fields["kind"].annotation)
            ]
            if not members:
                return None
        current = members[0]
    return current


def _format_errors(exc: ValidationError, raw: dict) -> list[tuple[str, str]]:
    problems = []
    for err in exc.errors(include_url=False):
        loc = tuple(err["loc"])
        # Drop discriminator tags and union member names from the dotted path.
        key = _dotted(loc)
        kind = err["type"]
        if kind == "extra_forbidden":
            parent = _model_at(loc[:-1])
            valid = sorted(parent.model_fields) if parent is not None else []
            msg = "unknown key" + (f"; valid keys here: {', '.join(valid)}" if valid else "")
        elif kind == "missing":
            msg = "missing required key"
        elif kind == "union_tag_invalid":
            ctx = err.get("ctx", {})
            msg = f"unknown kind {ctx.get('tag')!r}; expected one of {ctx.get('expected_tags')}"
        elif kind == "union_tag_not_found":
            msg = f"needs a 'kind' key, one of {err['ctx'].get('discriminator')}"
        else:
            msg = f"{err['msg']} (got {err['input']!r})" if "input" in err else err["msg"]
            if msg.startswith("Value error, "):
                msg = msg[len("Value error, ") :]
        problems.append((key, msg))
    # A value failing every branch of a union gives one error per branch: merge them.
    merged: dict[str, list[str]] = {}
    for key, msg in problems:
        merged.setdefault(key, [])
        if msg not in merged[key]:
            merged[key].append(msg)
    return [(key, " or ".join(msgs)) for key, msgs in merged.items()]


def _dotted(loc: tuple) -> str:
    """Dotted key of an error location, without union tags and type names."""
    shown: list[str] = []
    current: type[BaseModel] | None = ExperimentConfig
    parts = list(loc)
    while parts:
        part = parts.pop(0)
        if isinstance(part, int):
            shown.append(f"[{part}]")
            continue
        shown.append(part)
        field = current.model_fields.get(part) if current is not None else None
        if field is None:
            current = None
            continue
        members = _models_in(field.annotation)
        if len(members) > 1 and parts and isinstance(parts[0], str):
            tag = parts.pop(0)  # discriminator tag or type name, not a key
            members = [
                m
                for m in members
                if "kind" in m.model_fields
                and tag in typing.get_args(m.model_fields["kind"].annotation)
            ]
        current = members[0] if members else None
        if current is None and parts and isinstance(parts[0], str) and not parts[0].isidentifier():
            parts.pop(0)  # e.g. 'list[float]' or 'literal['critical']' union branch names
    return ".".join(shown).replace(".[", "[")


def validate_config(raw: dict, source: str | None = None) -> ExperimentConfig:
    """Validate a raw mapping; raises :class:`ConfigError` listing every problem."""
    try:
        return ExperimentConfig.model_validate(raw)
    except ValidationError as exc:
        raise ConfigError(_format_errors(exc, raw), source) from None


def load_config(path: str | Path, overrides: list[str] | None = None) -> ExperimentConfig:
    """Load, merge ``extends``, apply overrides and validate a YAML experiment."""
    raw = load_raw(path)
    if overrides:
        raw = apply_overrides(raw, overrides)
    return validate_config(raw, str(path))


def config_to_yaml(cfg: ExperimentConfig) -> str:
    """The resolved configuration as YAML (what ``config.yaml`` of a run holds)."""
    data = cfg.model_dump(mode="json")
    return yaml.safe_dump(data, sort_keys=False)


# --------------------------------------------------------------------------- building
def _vec(problems, key: str, value, size: int, what: str) -> np.ndarray | None:
    arr = np.asarray(value, dtype=float)
    if arr.ndim == 0:
        arr = np.full(size, float(arr))
    if arr.shape != (size,):
        problems.append((key, f"expected {size} numbers ({what}), got {len(np.atleast_1d(arr))}"))
        return None
    if not np.all(np.isfinite(arr)):
        problems.append((key, "values must be finite"))
        return None
    return arr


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


def _build_plant_setup(cfg: ExperimentConfig, source: str | None, problems: list) -> PlantSetup:
    """Robots, initial state and wall; appends shape/value problems to ``problems``.

    Raises ConfigError at once only where later steps cannot go on without the value.
    """
    from .environment import ConstantStiffness, PaperStiffness, TabulatedStiffness, Wall
    from .robot import RobotModel, planar_2link_ik, solve_ik
    from .robot.ik import UnreachableTarget

    def fail():
        raise ConfigError(problems, source)

    rc = cfg.robot
    if len(set(rc.task_axes)) != len(rc.task_axes):
        problems.append(("robot.task_axes", f"duplicate axes in {rc.task_axes}"))
    gravity = _vec(problems, "robot.gravity", rc.gravity, 3, "x, y, z in m/s²")
    if problems:
        fail()

    def load(urdf: str | None):
        if rc.stock is not None and urdf is None:
            return RobotModel.from_example_robot_data(
                rc.stock, rc.tool_frame, rc.task_axes, gravity
            )
        return RobotModel.from_urdf(urdf, rc.tool_frame, rc.task_axes, gravity)

    plant_robot = load(rc.urdf)
    controller_robot = load(rc.controller_urdf) if rc.controller_urdf else plant_robot.copy()
    if rc.payload is not None and rc.payload.mass > 0:
        offset = _vec(
            problems, "robot.payload.offset", rc.payload.offset, 3, "tool-frame x, y, z in m"
        )
        if problems:
            fail()
        plant_robot = plant_robot.with_payload(rc.payload.mass, offset)
    n, nv = plant_robot.n_task, plant_robot.nv
    if n != nv:
        problems.append(
            (
                "robot.task_axes",
                f"{n} task axes {rc.task_axes} for {nv} joints: the controllers need a square "
                f"(non-redundant) task, choose {nv} axes among x y z rx ry rz",
            )
        )
        fail()
    axes = ", ".join(plant_robot.task_axes)
    per_axis = f"one per task axis {axes}"

    # Initial state.
    ist = cfg.initial_state
    if (ist.q is None) == (ist.ik is None):
        problems.append(
            ("initial_state", "give exactly one of initial_state.q or initial_state.ik")
        )
        fail()
    # Rotational task coordinates are measured from a reference orientation.
    ref = rc.orientation_reference
    seed = None
    if ist.ik is not None:
        seed = _vec(
            problems,
            "initial_state.ik.seed",
            ist.ik.seed if ist.ik.seed is not None else np.zeros(nv),
            nv,
            "joint positions in rad",
        )
    if ref == "identity":
        R_ref = np.eye(3)
    elif ref == "initial":
        q_ref = ist.q if ist.q is not None else seed
        R_ref = None
        if q_ref is not None and len(q_ref) == plant_robot.nq:
            R_ref = plant_robot.tool_pose(q_ref).rotation_tool_in_world
    else:
        rpy = _vec(problems, "robot.orientation_reference", ref, 3, "roll, pitch, yaw in rad")
        R_ref = pin.rpy.rpyToMatrix(*rpy) if rpy is not None else None
    if R_ref is not None:
        plant_robot.set_rotation_reference(R_ref)
        controller_robot.set_rotation_reference(R_ref)

    if ist.q is not None:
        q0 = _vec(problems, "initial_state.q", ist.q, plant_robot.nq, "joint positions in rad")
    else:
        target = _vec(problems, "initial_state.ik.position", ist.ik.position, n, per_axis)
        q0 = None
        if target is not None and seed is not None:
            try:
                if nv == 2 and plant_robot.task_axes == ("x", "y") and ist.ik.seed is None:
                    q0 = planar_2link_ik(plant_robot, target, ist.ik.elbow).q
                else:
                    q0 = solve_ik(plant_robot, target, seed).q
            except (UnreachableTarget, ImpedanceLabError) as exc:
                problems.append(("initial_state.ik.position", str(exc)))
    dq0 = _vec(
        problems, "initial_state.dq", ist.dq if ist.dq is not None else np.zeros(nv), nv, "rad/s"
    )

    # Environment.
    ec = cfg.environment
    point = _vec(problems, "environment.wall.point", ec.wall.point, 3, "x, y, z in m")
    normal = _vec(problems, "environment.wall.normal", ec.wall.normal, 3, "x, y, z")
    if normal is not None and np.linalg.norm(normal) == 0:
        problems.append(("environment.wall.normal", "must be non-zero"))
        normal = None
    sc = ec.stiffness
    if sc.kind == "constant":
        stiffness = ConstantStiffness(sc.value)
    elif sc.kind == "paper":
        stiffness = PaperStiffness(sc.base, sc.amplitude, sc.switch_time, sc.decay_rate)
    else:
        stiffness = TabulatedStiffness(sc.times, sc.values)
    wall = (
        Wall(point, normal, stiffness, ec.damping)
        if point is not None and normal is not None
        else None
    )
    return PlantSetup(plant_robot, controller_robot, wall, q0, dq0)


def build_plant(cfg: ExperimentConfig, source: str | None = None) -> PlantSetup:
    """Only the physical side of a config (robots, initial state, wall): no controller is
    built, no base parameters identified. Raises :class:`ConfigError` on any problem."""
    problems: list[tuple[str, str]] = []
    setup = _build_plant_setup(cfg, source, problems)
    if problems:
        raise ConfigError(problems, source)
    return setup


def build_experiment(cfg: ExperimentConfig, source: str | None = None):
    """Build the :class:`~impedance_lab.simulation.Experiment` of a validated config.

    Robot-dependent shapes are checked here, before anything runs.

    Raises:
        ConfigError: A shape or value that does not fit the robot (dotted key named).
        URDFError, FrameNotFound, RobotNotFound: From loading the robot.
    """
    from .controllers import (
        DirectAdaptiveController,
        InverseDynamicsController,
        PassivityAdaptiveController,
    )
    from .environment import ForceSensor
    from .outer_loop import HybridImpedance, critical_damping, selection_from_normal
    from .robot import BaseParameterization, PaperParameterization
    from .simulation import DivergenceLimits, Experiment, Plant
    from .trajectories import ConstantForce, ConstantPosition, CycloidalForce, CycloidalPosition

    problems: list[tuple[str, str]] = []

    def fail():
        raise ConfigError(problems, source)

    plant_robot, controller_robot, wall, q0, dq0 = _build_plant_setup(cfg, source, problems)
    n = plant_robot.n_task
    per_axis = f"one per task axis {', '.join(plant_robot.task_axes)}"
    ec = cfg.environment

    # Task.
    tc = cfg.task
    pc = tc.position
    if pc.kind == "cycloidal":
        start = _vec(problems, "task.position.start", pc.start, n, per_axis)
        goal = _vec(problems, "task.position.goal", pc.goal, n, per_axis)
        position_profile = (
            CycloidalPosition(start, goal, pc.duration or tc.duration)
            if start is not None and goal is not None
            else None
        )
    else:
        pos = _vec(problems, "task.position.position", pc.position, n, per_axis)
        position_profile = ConstantPosition(pos) if pos is not None else None
    fc = tc.force
    force_profile = (
        CycloidalForce(fc.magnitude, fc.duration or tc.duration)
        if fc.kind == "cycloidal"
        else ConstantForce(fc.value)
    )

    # Impedance.
    ic = cfg.impedance
    M_d = _vec(problems, "impedance.M_d", ic.M_d, n, per_axis)
    K_d = _vec(problems, "impedance.K_d", ic.K_d, n, per_axis)
    if ic.B_d == "critical":
        B_d = critical_damping(M_d, K_d) if M_d is not None and K_d is not None else None
    else:
        B_d = _vec(problems, "impedance.B_d", ic.B_d, n, per_axis)

    # Simulation.
    sim = cfg.simulation
    steps = tc.duration / sim.dt
    if abs(steps - round(steps)) > 1e-6 * max(1.0, steps):
        problems.append(
            (
                "simulation.dt",
                f"{sim.dt} s does not divide task.duration {tc.duration} s into whole steps",
            )
        )
    if problems:
        fail()

    try:
        S, push = selection_from_normal(controller_robot, wall.normal)
    except ValueError as exc:
        problems.append(("environment.wall.normal", str(exc)))
        fail()
    outer = HybridImpedance(M_d, B_d, K_d, S, sim.dt, controller_robot.task_difference)

    # Controller.
    cc = cfg.controller
    if cc.kind == "dac":
        K1 = _vec(problems, "controller.K1", cc.K1, n, per_axis)
        for key in ("alpha0", "alpha1", "beta"):
            _vec(
                problems,
                f"controller.{key}",
                getattr(cc, key),
                4,
                "one value, or one per gain f_a, A, B, K_a",
            )
        if problems:
            fail()
        controller = DirectAdaptiveController(
            controller_robot, sim.dt, K1, cc.Lambda, cc.alpha0, cc.alpha1, cc.beta
        )
    elif cc.kind == "iac":
        try:
            param = (
                PaperParameterization(controller_robot)
                if cc.parameters == "paper"
                else BaseParameterization(controller_robot)
            )
        except ImpedanceLabError as exc:
            problems.append(
                ("controller.parameters", f"{exc} (use parameters: base for other arms)")
            )
            fail()
        m = param.size
        what = f"one per parameter: {'; '.join(param.names)}"
        K_D = _vec(problems, "controller.K_D", cc.K_D, n, per_axis)
        gamma = _vec(problems, "controller.gamma", cc.gamma, m, what)
        if cc.p0 is not None:
            p0 = _vec(problems, "controller.p0", cc.p0, m, what)
        else:
            scale = _vec(problems, "controller.p0_scale", cc.p0_scale, m, what)
            p0 = scale * param.true_parameters() if scale is not None else None
        if problems:
            fail()
        controller = PassivityAdaptiveController(
            controller_robot, sim.dt, param, K_D, gamma, p0, cc.lambda1, cc.lambda2, cc.adapt
        )
    else:
        Kp = _vec(problems, "controller.Kp", cc.Kp, n, per_axis)
        Kv = _vec(problems, "controller.Kv", cc.Kv, n, per_axis)
        if problems:
            fail()
        controller = InverseDynamicsController(controller_robot, sim.dt, Kp, Kv)

    limits = DivergenceLimits(sim.max_joint_speed, sim.max_torque, sim.min_singular_value)
    return Experiment(
        plant=Plant(plant_robot, wall, sim.substeps),
        controller_robot=controller_robot,
        controller=controller,
        outer_loop=outer,
        position_profile=position_profile,
        force_profile=force_profile,
        push_direction=push,
        sensor=ForceSensor(ec.sensor.noise_std, ec.sensor.seed),
        q0=q0,
        dq0=dq0,
        dt=sim.dt,
        duration=tc.duration,
        limits=limits,
        name=cfg.name,
    )
