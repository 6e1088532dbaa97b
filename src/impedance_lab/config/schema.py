"""The shared schema of an experiment YAML (pydantic v2, strict, unknown keys forbidden).

The sections that plug-ins fill (``controller``, ``task.position``, ``task.force``,
``environment.stiffness``, ``environment.sensor``) are typed ``Any`` in the static classes
below; :func:`experiment_model` generates the model actually used for validation, with each of
those sections a discriminated union of the registered kinds (one member per plug-in, from
:mod:`impedance_lab.plugins`). The generated classes subclass the static ones, so
``isinstance(cfg, ExperimentConfig)`` holds for every validated config.
"""

from __future__ import annotations

import typing
from typing import Annotated, Any, Literal

from pydantic import BaseModel, ConfigDict, Field, create_model, field_validator

from ..plugins import (
    ACTUATORS,
    CONTROLLERS,
    DISTURBANCE_PROFILES,
    FORCE_PROFILES,
    POSITION_PROFILES,
    SENSORS,
    STIFFNESS_PROFILES,
    SURFACES,
    schema_version,
)
from .mujoco import MujocoConfig

__all__ = [
    "DisturbanceConfig",
    "EnvironmentConfig",
    "ExperimentConfig",
    "IKStart",
    "ImpedanceConfig",
    "InitialState",
    "PayloadConfig",
    "RobotConfig",
    "SimulationConfig",
    "TaskConfig",
    "WallConfig",
    "experiment_model",
]

Vector = list[float]
PositiveFloat = Annotated[float, Field(gt=0)]
NonNegativeFloat = Annotated[float, Field(ge=0)]


class _Strict(BaseModel):
    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


# --------------------------------------------------------------------------- robot
class IKStart(_Strict):
    """Initial joints from the tool position: closed form for planar 2R, else numerical."""

    position: Vector = Field(description="tool target in task coordinates [m | rad]")
    elbow: Literal[1, -1] = Field(1, description="planar 2R branch: sign of q2 [-]")
    seed: Vector | None = Field(
        None,
        description="numerical IK seed, non-2R arms, one angle per joint (a continuous joint's θ) [rad]",
    )


class InitialState(_Strict):
    """Initial state of the plant: give q or ik."""

    q: Vector | None = Field(
        None,
        description="joint positions, one per joint (a continuous joint's angle θ, not its cos/sin) [rad | m]",
    )
    ik: IKStart | None = None
    dq: Vector | None = Field(None, description="joint velocities; default zero [rad/s]")
    on_wall: bool | None = Field(
        None,
        description="the tool starts on the wall (or environment.surface); false allows a "
        "free-space start (never inside it); default true with a wall or a surface, and never "
        "true without one [-]",
    )
    tolerance: PositiveFloat = Field(
        1.0e-3,
        description="how far the initial tool may be from task.position's start and from the "
        "wall surface [m | rad]",
    )


class PayloadConfig(_Strict):
    """A point mass rigidly attached to the tool of the simulated robot."""

    mass: NonNegativeFloat = Field(description="[kg]")
    offset: Vector = Field([0.0, 0.0, 0.0], description="offset in the tool frame [m]")


class JointFrictionConfig(_Strict):
    """Friction in the plant's joints (unknown to the controllers)."""

    viscous: float | list[float] = Field(0.0, description="b, scalar or per joint [N·m·s/rad]")
    coulomb: float | list[float] = Field(0.0, description="τ_c, scalar or per joint [N·m]")
    slip_speed: PositiveFloat = Field(0.01, description="ω_s of the Coulomb regularization [rad/s]")


class RobotConfig(_Strict):
    """The simulated robot and the one the controller believes."""

    urdf: str | None = Field(
        None,
        description="URDF path, relative to the config file; else a shipped URDF's file name "
        "(puma560_planar.urdf, planar3.urdf)",
    )
    stock: str | None = Field(None, description="example-robot-data robot name, e.g. ur5")
    tool_frame: str = Field("tool", description="end-effector frame name")
    task_axes: list[Literal["x", "y", "z", "rx", "ry", "rz"]] = Field(
        ["x", "y"], description="task coordinates among x y z [m] and rx ry rz [rad]"
    )
    gravity: Vector = Field([0.0, -9.81, 0.0], description="world gravity [m/s²]")
    payload: PayloadConfig | None = Field(None, description="unknown to the controller")
    orientation_reference: Literal["initial", "identity"] | list[float] = Field(
        "initial",
        description="where rotational task coordinates are 0: the initial tool orientation, "
        "the world axes, or roll-pitch-yaw [rad]",
    )
    controller_urdf: str | None = Field(
        None, description="URDF the controller believes; default: the plant's"
    )
    joint_friction: JointFrictionConfig | None = Field(
        None,
        description="viscous and Coulomb joint friction of the plant only; when given it "
        "replaces the URDF's `<dynamics>` values on every joint (urdf_dynamics then has no effect)",
    )
    urdf_dynamics: Literal["apply", "ignore"] = Field(
        "apply",
        description="the plant URDF's `<dynamics damping friction>` per joint: apply them as the "
        "plant's joint friction (viscous b = damping [N·m·s/rad | N·s/m], Coulomb τ_c = friction "
        "[N·m | N], regularized with ω_s = 0.01 rad/s as joint_friction is; the controllers do "
        "not know it), or ignore them (a frictionless plant). robot.joint_friction, when given, "
        "wins on every joint",
    )
    locked_joints: dict[str, float] = Field(
        default_factory=dict,
        description="joints held fixed (e.g. a gripper's fingers), name -> position [rad | m]",
    )
    mimic: Literal["refuse", "independent"] = Field(
        "refuse",
        description="a URDF <mimic> joint that is not locked: refuse the config, or simulate it "
        "as an independent joint (its coupling to the leader ignored, by both engines)",
    )

    def model_post_init(self, __context: Any) -> None:
        if (self.urdf is None) == (self.stock is None):
            raise ValueError("give exactly one of robot.urdf or robot.stock")


# --------------------------------------------------------------------------- environment
class RetreatConfig(_Strict):
    """How far the surface has moved back along −n over time (linear in between, held outside)."""

    times: list[float] = Field(min_length=2, description="strictly increasing [s]")
    values: list[float] = Field(min_length=2, description="retreat r(t), + away from the robot [m]")

    def model_post_init(self, __context: Any) -> None:
        if len(self.times) != len(self.values):
            raise ValueError(
                f"times and values need equal lengths ({len(self.times)} vs {len(self.values)})"
            )
        if any(b <= a for a, b in zip(self.times, self.times[1:], strict=False)):
            raise ValueError("times must be strictly increasing")


class FeatureConfig(_Strict):
    """A band of the surface that is deeper (a step) or absent (a gap, depth null)."""

    along: Vector = Field(description="tangent direction of the band, 3 numbers [-]")
    start: float = Field(description="band start along it, from wall.point [m]")
    end: float = Field(description="band end [m]")
    depth: NonNegativeFloat | None = Field(None, description="how much deeper; null: a gap [m]")

    def model_post_init(self, __context: Any) -> None:
        if not self.end > self.start:
            raise ValueError(f"end ({self.end}) must be greater than start ({self.start})")


class WallConfig(_Strict):
    """A plane wall (eq. 3), possibly moving and stepped."""

    point: Vector = Field(description="a point of the wall, 3 numbers [m]")
    normal: Vector = Field(description="outward normal (towards the robot), 3 numbers [-]")
    retreat: RetreatConfig | None = Field(None, description="the surface moving away and back")
    features: list[FeatureConfig] = Field(default_factory=list, description="steps and gaps")


class FrictionConfig(_Strict):
    """Coulomb friction on the wall, regularized near zero slip."""

    mu: NonNegativeFloat = Field(description="Coulomb coefficient μ [-]")
    slip_speed: PositiveFloat = Field(1.0e-3, description="v_s of the regularization [m/s]")


class DisturbanceConfig(_Strict):
    """An external wrench on a frame of the plant, in world axes (the sensor does not see it)."""

    kind: Literal["wrench"] = Field(description="the disturbance's kind [-]")
    frame: str = Field(description="a frame of the plant's URDF; the force acts at its origin")
    force: Any = Field(None, description="a disturbance-profile plug-in, world axes; none: 0 [N]")
    torque: Any = Field(
        None, description="a disturbance-profile plug-in, world axes; none: 0 [N·m]"
    )


class EnvironmentConfig(_Strict):
    """The wall or a curved surface (neither: free space), its stiffness profile K_e(t), the
    force sensor and the external disturbances on the plant."""

    wall: WallConfig | None = Field(
        None, description="the plane wall of eq. 3; null (and no surface): free space"
    )
    surface: Any = Field(
        None,
        description="a surface plug-in (plane, sphere, cylinder): contact along the local "
        "normal; instead of wall",
    )
    stiffness: Any = Field(
        None,
        description="a stiffness-profile plug-in: kind and its keys; with a wall or surface only",
    )
    damping: NonNegativeFloat | None = Field(
        None, description="B_e, with a wall or surface only [N·s/m]"
    )
    friction: FrictionConfig | None = Field(
        None, description="Coulomb friction, with a wall or surface only; default none"
    )
    disturbances: list[DisturbanceConfig] = Field(
        default_factory=list, description="wrenches on the plant only, summed; default none"
    )
    sensor: Any = Field(None, description="a sensor-model plug-in; default exact readings")
    sensor_faults: Any = Field(
        None, description="sensor-model plug-ins applied after the sensor, in order"
    )

    @field_validator("disturbances", mode="before")
    @classmethod
    def _no_disturbances(cls, value: Any) -> Any:
        """``disturbances: null`` is the empty list (as ``wall: null`` is no wall)."""
        return [] if value is None else value

    def model_post_init(self, __context: Any) -> None:
        if self.wall is not None and self.surface is not None:
            raise ValueError(
                "give environment.wall or environment.surface, not both (surface kind "
                "plane is the same wall; the wall's retreat and features are plane-only: "
                "use environment.wall for them)"
            )


# --------------------------------------------------------------------------- task
class NullSpaceConfig(_Strict):
    """The joint posture a redundant arm holds in the null space of its task."""

    posture: Vector | None = Field(
        None, description="q₀, one angle per joint; default the initial joints [rad]"
    )
    stiffness: PositiveFloat | list[PositiveFloat] = Field(
        20.0, description="K_n, scalar or per joint [N·m/rad]"
    )
    damping: PositiveFloat | list[PositiveFloat] = Field(
        5.0, description="D_n, scalar or per joint [N·m·s/rad]"
    )


class TaskConfig(_Strict):
    """The desired motion and force."""

    duration: PositiveFloat = Field(description="T [s]")
    null_space: NullSpaceConfig | None = Field(
        None, description="posture task when the arm has more joints than task axes"
    )
    position: Any = Field(description="a position-profile plug-in: kind and its keys")
    force: Any = Field(
        None, description="a force-profile plug-in: kind and its keys; with a wall only"
    )


class ImpedanceConfig(_Strict):
    """Target impedance of eqs. 4–7 (diagonal): one value per task axis, or one number for
    every axis."""

    M_d: PositiveFloat | list[PositiveFloat] = Field(description="[kg | kg·m²]")
    K_d: NonNegativeFloat | list[NonNegativeFloat] = Field(description="[N/m | N·m/rad]")
    B_d: Literal["critical"] | NonNegativeFloat | list[NonNegativeFloat] = Field(
        "critical", description="[N·s/m] or 'critical' = 2 sqrt(M_d K_d)"
    )


class SimulationConfig(_Strict):
    """Timing and the bounds that stop a diverging run."""

    dt: PositiveFloat = Field(description="control period T_s [s]")
    substeps: Annotated[int, Field(ge=1, le=1000)] = Field(
        1, description="RK4 steps per control period [-]"
    )
    max_joint_speed: PositiveFloat = Field(50.0, description="divergence bound [rad/s]")
    max_torque: PositiveFloat = Field(1.0e5, description="divergence bound [N·m]")
    min_singular_value: NonNegativeFloat = Field(
        1.0e-3, description="smallest singular value of J allowed, 0 = off [m/rad]"
    )
    joint_limits: Literal["stop", "ignore"] = Field(
        "stop", description="stop the run when a joint crosses its URDF limit, or ignore [-]"
    )
    singularity: Literal["stop", "damped"] = Field(
        "stop",
        description="near a singular task Jacobian: stop (min_singular_value), or use damped "
        "least squares (redundant arms) [-]",
    )
    singularity_damping: PositiveFloat = Field(
        0.01, description="λ of damped least squares, with singularity: damped [m]"
    )
    engine: Literal["compiled", "python"] = Field(
        "compiled",
        description="compiled: the C++ loop, whenever every part of the run has a to_compiled "
        "(else the Python loop runs, and metrics.json says why); python: the readable "
        "reference loop; both give the same results to 1e-9 [-]",
    )
    plant: Literal["pinocchio", "mujoco"] = Field(
        "pinocchio",
        description="pinocchio: rigid bodies by RK4 with eq. 3's wall; mujoco: MuJoCo's "
        "bodies and soft contact (pip install 'impedance_lab[mujoco]'), Python loop only [-]",
    )
    mujoco: MujocoConfig = Field(
        default_factory=lambda: MujocoConfig.model_validate({}),
        description="MuJoCo's contact and integrator",
    )
    max_steps: Annotated[int, Field(ge=1)] = Field(
        10_000_000, description="a run of more control periods is refused before it starts [-]"
    )
    actuator_faults: Any = Field(
        None, description="actuator-model plug-ins between the controller and the plant, in order"
    )


class ExperimentConfig(_Strict):
    """A whole experiment (validate with :func:`impedance_lab.config.validate_config`)."""

    name: str = Field("run", description="label of the run and its folder")
    description: str = ""
    robot: RobotConfig
    initial_state: InitialState
    environment: EnvironmentConfig = Field(
        default_factory=lambda: EnvironmentConfig.model_validate({}),
        description="the wall or surface, sensor and disturbances; left out: free space with "
        "an exact sensor",
    )
    task: TaskConfig
    impedance: ImpedanceConfig
    controller: Any = Field(description="a controller plug-in: kind and its keys")
    simulation: SimulationConfig

    @field_validator("environment", mode="before")
    @classmethod
    def _free_space(cls, value: Any) -> Any:
        """``environment: null`` is the empty section: free space, the exact sensor."""
        return {} if value is None else value

    @field_validator("name")
    @classmethod
    def _name_is_a_file_name(cls, v: str) -> str:
        if not v or len(v) > 100 or v.startswith(".") or any(c in v for c in "/\\"):
            raise ValueError(
                "must be a plain name of 1–100 characters (no '/', '\\', no leading '.')"
            )
        if not v.isprintable():
            raise ValueError("must be printable (no NUL, newline or other control character)")
        return v


_cache: dict[int, type[ExperimentConfig]] = {}


def _with_list(base: type[BaseModel], static: type[BaseModel], name: str, registry) -> Any:
    """``base`` with field ``name`` a list of ``registry``'s plug-ins (default empty)."""
    annotation = typing.cast(Any, list[registry.union()])  # type: ignore[misc]
    described: Any = Field(default_factory=list, description=static.model_fields[name].description)
    fields: dict[str, Any] = {name: (annotation, described)}
    return create_model(static.__name__, __base__=base, **fields)


def experiment_model() -> type[ExperimentConfig]:
    """The validation model for the plug-ins registered now (cached until a registry changes)."""
    version = schema_version()
    model = _cache.get(version)
    if model is None:
        sensor_default = SENSORS.default_kind or "gaussian"
        profile = typing.cast(Any, DISTURBANCE_PROFILES.union() | None)
        disturbance = create_model(
            "DisturbanceConfig",
            __base__=DisturbanceConfig,
            force=(
                profile,
                Field(None, description=DisturbanceConfig.model_fields["force"].description),
            ),
            torque=(
                profile,
                Field(None, description=DisturbanceConfig.model_fields["torque"].description),
            ),
        )
        environment = create_model(
            "EnvironmentConfig",
            __base__=EnvironmentConfig,
            stiffness=(
                typing.cast(Any, STIFFNESS_PROFILES.union() | None),
                Field(None, description=EnvironmentConfig.model_fields["stiffness"].description),
            ),
            disturbances=(
                list[disturbance],  # type: ignore[valid-type]
                Field(
                    default_factory=list,
                    description=EnvironmentConfig.model_fields["disturbances"].description,
                ),
            ),
            surface=(
                SURFACES.union() | None,
                Field(None, description=EnvironmentConfig.model_fields["surface"].description),
            ),
            sensor=(
                SENSORS.union(),
                Field(
                    default_factory=lambda: SENSORS.entry_model(sensor_default)(
                        kind=sensor_default
                    ),
                    description=EnvironmentConfig.model_fields["sensor"].description,
                ),
            ),
        )
        environment = _with_list(environment, EnvironmentConfig, "sensor_faults", SENSORS)
        simulation = _with_list(SimulationConfig, SimulationConfig, "actuator_faults", ACTUATORS)
        task = create_model(
            "TaskConfig",
            __base__=TaskConfig,
            position=(
                POSITION_PROFILES.union(),
                Field(description=TaskConfig.model_fields["position"].description),
            ),
            force=(
                typing.cast(Any, FORCE_PROFILES.union() | None),
                Field(None, description=TaskConfig.model_fields["force"].description),
            ),
        )
        model = create_model(
            "ExperimentConfig",
            __base__=ExperimentConfig,
            environment=(
                environment,
                Field(
                    default_factory=environment,
                    description=ExperimentConfig.model_fields["environment"].description,
                ),
            ),
            task=(task, ...),
            simulation=(simulation, ...),
            controller=(
                CONTROLLERS.union(),
                Field(description=ExperimentConfig.model_fields["controller"].description),
            ),
        )
        _cache.clear()
        _cache[schema_version()] = model
    return model
