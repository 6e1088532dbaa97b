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

from pydantic import BaseModel, Field, create_model, field_validator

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
from .sections import (
    DisturbanceConfig,
    EnvironmentConfig,
    FeatureConfig,
    FrictionConfig,
    IKStart,
    InitialState,
    JointFrictionConfig,
    NonNegativeFloat,
    PayloadConfig,
    PositiveFloat,
    RetreatConfig,
    RobotConfig,
    Vector,
    WallConfig,
    _Strict,
)

__all__ = [
    "DisturbanceConfig",
    "EnvironmentConfig",
    "ExperimentConfig",
    "FeatureConfig",
    "FrictionConfig",
    "IKStart",
    "ImpedanceConfig",
    "InitialState",
    "JointFrictionConfig",
    "NonNegativeFloat",
    "NullSpaceConfig",
    "PayloadConfig",
    "PositiveFloat",
    "RetreatConfig",
    "RobotConfig",
    "SimulationConfig",
    "TaskConfig",
    "Vector",
    "WallConfig",
    "experiment_model",
]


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
        "bodies and soft contact (pip install 'impedance_lab[mujoco]'), on both engines [-]",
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
        environment = _with_list(_environment_model(), EnvironmentConfig, "sensor_faults", SENSORS)
        simulation = _with_list(SimulationConfig, SimulationConfig, "actuator_faults", ACTUATORS)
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
            task=(_task_model(), ...),
            simulation=(simulation, ...),
            controller=(
                CONTROLLERS.union(),
                Field(description=ExperimentConfig.model_fields["controller"].description),
            ),
        )
        _cache.clear()
        _cache[schema_version()] = model
    return model


def _described(static: type[BaseModel], name: str, annotation: Any, default: Any = None) -> Any:
    """Field ``name`` of a generated section: ``annotation``, with the static field's
    description (``...``: required)."""
    return (annotation, Field(default, description=static.model_fields[name].description))


def _environment_model() -> Any:
    """``environment`` with its plug-in sections (stiffness, surface, sensor, the
    disturbances' profiles) unions of the registered kinds."""
    sensor_default = SENSORS.default_kind or "gaussian"
    profile = typing.cast(Any, DISTURBANCE_PROFILES.union() | None)
    disturbance = create_model(
        "DisturbanceConfig",
        __base__=DisturbanceConfig,
        force=_described(DisturbanceConfig, "force", profile),
        torque=_described(DisturbanceConfig, "torque", profile),
    )
    return create_model(
        "EnvironmentConfig",
        __base__=EnvironmentConfig,
        stiffness=_described(
            EnvironmentConfig, "stiffness", typing.cast(Any, STIFFNESS_PROFILES.union() | None)
        ),
        disturbances=(
            list[disturbance],  # type: ignore[valid-type]
            Field(
                default_factory=list,
                description=EnvironmentConfig.model_fields["disturbances"].description,
            ),
        ),
        surface=_described(EnvironmentConfig, "surface", SURFACES.union() | None),
        sensor=(
            SENSORS.union(),
            Field(
                default_factory=lambda: SENSORS.entry_model(sensor_default)(kind=sensor_default),
                description=EnvironmentConfig.model_fields["sensor"].description,
            ),
        ),
    )


def _task_model() -> Any:
    """``task`` with its position and force profiles unions of the registered kinds."""
    return create_model(
        "TaskConfig",
        __base__=TaskConfig,
        position=_described(TaskConfig, "position", POSITION_PROFILES.union(), ...),
        force=_described(TaskConfig, "force", typing.cast(Any, FORCE_PROFILES.union() | None)),
    )
