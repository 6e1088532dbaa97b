"""Plug-ins: controllers, stiffness profiles, position and force profiles, sensor models.

A plug-in is one class in one file. It carries

* ``Config``: its pydantic config model (a :class:`PluginConfig`: strict, unknown keys are
  errors, a unit in every field's description), without the ``kind`` key;
* ``from_config(config, ctx)``: a classmethod building the object from a validated config and
  a :class:`BuildContext` (robot, T_s, task duration, and shape checks with dotted keys).

It is registered under its ``kind`` through an entry point, the built-ins exactly as a
third-party package would register its own (``pyproject.toml``)::

    [project.entry-points."impedance_lab.controllers"]
    dac = "impedance_lab.controllers.dac:DirectAdaptiveController"

A config may also name a class by import path, ``kind: "my_pkg.my_module:MyController"``, or a
Python file beside the config, ``kind: "./my_controller.py:MyController"``. The schema's unions
(one member per kind, ``kind`` added by the registry), the "unknown kind … expected one of …"
message and ``impedance-lab list`` are all generated from the registries below.

Trust: naming a file or an import path in a config runs that code (it is imported while the
config is validated, before any other key is checked, so even a config that is then refused
has run it). Safe mode (:func:`set_safe_mode`, ``impedance-lab --safe``, or the environment
variable ``IMPEDANCE_LAB_SAFE=1``) refuses such kinds before importing anything: only
registered entry points (installed distributions) run.
"""

from __future__ import annotations

import importlib
import importlib.metadata as metadata
import importlib.util
import os
import re
from typing import Annotated, Any, Literal, Union

from pydantic import BaseModel, BeforeValidator, ConfigDict, Field

from .exceptions import ConfigError, PluginConflict, PluginError, Terminated
from .plugin_context import BuildContext, PluginConfig
from .plugin_listing import type_name as _type_name  # noqa: F401 - reference.py's
from .plugin_sources import import_by_path, source_tree_entry_points
from .plugin_sources import one_line as _one_line

__all__ = [
    "ACTUATORS",
    "CONTROLLERS",
    "DISTURBANCE_PROFILES",
    "FORCE_PROFILES",
    "ITEM_REGISTRIES",
    "LIST_REGISTRIES",
    "POSITION_PROFILES",
    "REGISTRIES",
    "SENSORS",
    "STIFFNESS_PROFILES",
    "SURFACES",
    "BuildContext",
    "PluginConfig",
    "Registry",
    "safe_mode",
    "set_safe_mode",
]

_KIND = re.compile(r"^[a-z][a-z0-9_]*$")
_version = 0  # bumped on every registration: invalidates generated schemas
_safe = False
SAFE_ENV = "IMPEDANCE_LAB_SAFE"


def set_safe_mode(on: bool) -> None:
    """Refuse (True) or allow (False) plug-ins named by file or import path in this process;
    ``IMPEDANCE_LAB_SAFE=1`` in the environment turns it on as well."""
    global _safe
    _safe = bool(on)


def safe_mode() -> bool:
    """True when only registered entry points may run (``--safe`` or ``IMPEDANCE_LAB_SAFE``)."""
    return _safe or os.environ.get(SAFE_ENV, "").strip().lower() not in ("", "0", "false", "no")


class Registry:
    """The plug-ins of one concept, by kind.

    Args:
        concept: Human name ("controller", "stiffness profile", ...).
        group: Entry-point group, e.g. ``impedance_lab.controllers``.
        base: Import path of the base class every plug-in must subclass.
        default_kind: Kind used when a config section gives none (None: ``kind`` is required).
    """

    def __init__(self, concept: str, group: str, base: str, default_kind: str | None = None):
        self.concept = concept
        self.group = group
        self._base_path = base
        self.default_kind = default_kind
        self._plugins: dict[str, Any] | None = None
        self._origin: dict[str, str] = {}
        self._entries: dict[str, type[BaseModel]] = {}

    # ---------------------------------------------------------------- discovery
    @property
    def base(self) -> type:
        module, name = self._base_path.split(":")
        return getattr(importlib.import_module(module), name)

    def _entry_points(self) -> list[tuple[str, str, str]]:
        """(name, value, distribution) of this group; from pyproject.toml in a bare checkout."""
        found = [
            (ep.name, ep.value, getattr(ep.dist, "name", "?"))
            for ep in metadata.entry_points(group=self.group)
        ]
        if not any(dist.replace("-", "_") == "impedance_lab" for *_, dist in found):
            found += source_tree_entry_points(self.group)
        return found

    def _load(self) -> dict[str, Any]:
        if self._plugins is None:
            claims: dict[str, dict[str, str]] = {}  # kind -> {value: distribution}
            for name, value, dist in self._entry_points():
                claims.setdefault(name, {}).setdefault(value, dist)  # same value twice: once
            for name, values in claims.items():
                if len(values) > 1:
                    raise PluginConflict(
                        self.concept, name, [f"{v} ({d})" for v, d in values.items()]
                    )
            plugins: dict[str, Any] = {}
            self._plugins = plugins
            for name, values in sorted(claims.items()):
                ((value, dist),) = values.items()
                module, _, attr = value.partition(":")
                try:
                    cls = getattr(importlib.import_module(module), attr)
                except Terminated:
                    self._plugins = None
                    raise  # the CLI's own exit on SIGTERM while the module imported
                except (Exception, SystemExit) as exc:
                    self._plugins = None
                    raise PluginError(
                        f"{self.concept} plug-in {name!r} = {value!r} ({dist}) does not import: "
                        f"{_one_line(exc)}"
                    ) from None
                problem = self._problem_with(cls)
                if problem:
                    self._plugins = None
                    raise PluginError(
                        f"{self.concept} plug-in {name!r} = {value!r} ({dist}) {problem}"
                    )
                self._store(name, cls, f"{value} ({dist})")
        return self._plugins

    def reload(self) -> None:
        """Forget what was loaded (entry points are read again on next use)."""
        global _version
        self._plugins = None
        self._origin.clear()
        self._entries.clear()
        _version += 1

    def _add(self, kind: str, cls: Any, origin: str, key: str) -> None:
        """Check ``cls`` is a plug-in of this concept, then store it (``key`` names the config
        key in the error)."""
        problem = self._problem_with(cls)
        if problem:
            raise ConfigError([(key, f"{origin}: {problem}")])
        self._store(kind, cls, origin)

    def _store(self, kind: str, cls: Any, origin: str) -> None:
        global _version
        plugins = self._plugins if self._plugins is not None else self._load()
        if kind in plugins and plugins[kind] is not cls:
            raise PluginConflict(self.concept, kind, [self._origin[kind], origin])
        plugins[kind] = cls
        self._origin[kind] = origin
        _version += 1

    def _problem_with(self, cls: Any) -> str:
        base = self.base
        if not (isinstance(cls, type) and issubclass(cls, base)):
            return f"is not a {base.__name__} subclass ({self.concept} plug-ins derive from {self._base_path})"
        abstract = getattr(cls, "__abstractmethods__", None)
        if abstract:
            return f"is abstract: implement {', '.join(sorted(abstract))}"
        config = getattr(cls, "Config", None)
        if not (isinstance(config, type) and issubclass(config, BaseModel)):
            return "has no Config model (a pydantic BaseModel class attribute)"
        return ""

    def register(self, kind: str, cls: type, origin: str = "") -> None:
        """Register ``cls`` under ``kind`` (a lower-case name) by hand, e.g. in a notebook."""
        if not _KIND.match(kind):
            raise ConfigError([("", f"{self.concept} kind {kind!r} must match {_KIND.pattern}")])
        self._add(kind, cls, origin or f"{cls.__module__}:{cls.__qualname__}", "")

    # ---------------------------------------------------------------- lookup
    def kinds(self) -> list[str]:
        """Registered kinds (entry points and import paths resolved so far), sorted."""
        return sorted(self._load())

    def builtin_kinds(self) -> list[str]:
        """Kinds that are names (not import paths)."""
        return [k for k in self.kinds() if ":" not in k]

    def origin(self, kind: str) -> str:
        """Where ``kind`` came from (entry point and distribution, or import path)."""
        self._load()
        return self._origin[kind]

    def get(self, kind: str, key: str = "kind") -> Any:
        """The class registered as ``kind``, importing it first when ``kind`` is a path.

        Raises:
            ConfigError: Unknown kind (listing the valid ones), or an import path that does not
                import or does not name a plug-in of this concept; ``key`` is the dotted key.
        """
        if ":" in kind and safe_mode():
            listed = ", ".join(repr(k) for k in self.builtin_kinds())
            raise ConfigError(
                [
                    (
                        key,
                        f"{_short(kind)} names code by file or import path, which safe mode "
                        f"(--safe, {SAFE_ENV}=1) does not run; registered {self.concept} kinds: "
                        f"{listed}",
                    )
                ]
            )
        return self._get(kind, key)

    def _get(self, kind: str, key: str = "kind") -> Any:
        plugins = self._load()
        if kind in plugins:
            return plugins[kind]
        if ":" in kind:
            return self._import(kind, key)
        raise ConfigError([(key, self.unknown_kind_message(kind))])

    def unknown_kind_message(self, kind: Any) -> str:
        """The one-line error for a kind that is not registered."""
        listed = ", ".join(repr(k) for k in self.builtin_kinds())
        return (
            f"unknown {self.concept} kind {_short(kind)}; expected one of {listed}, "
            "or an import path 'package.module:Class'"
        )

    def _import(self, path: str, key: str) -> Any:
        cls = import_by_path(path, self.concept, key)
        self._add(path, cls, path, key)
        return cls

    # ---------------------------------------------------------------- schema
    def entry_model(self, kind: str) -> type[BaseModel]:
        """The plug-in's Config with ``kind: Literal[kind]`` added (one member of the union)."""
        if kind not in self._entries:
            config = self._get(kind).Config
            namespace = {
                "__annotations__": {"kind": Literal[kind]},
                "kind": Field(description=f"{self.concept} kind"),
                "model_config": ConfigDict(
                    extra="forbid", frozen=True, allow_inf_nan=False, strict=True
                ),
                "__module__": config.__module__,
                "__doc__": config.__doc__,
            }
            self._entries[kind] = type(config.__name__, (config,), namespace)
        return self._entries[kind]

    def union(self) -> Any:
        """Annotated, discriminated union of every registered kind's entry model."""
        members = tuple(self.entry_model(k) for k in self.kinds())
        annotation: Any = members[0] if len(members) == 1 else Union[members]  # noqa: UP007
        default = self.default_kind

        def fill_default(value: Any) -> Any:
            if default is not None and isinstance(value, dict) and "kind" not in value:
                return {"kind": default, **value}
            return value

        return Annotated[annotation, Field(discriminator="kind"), BeforeValidator(fill_default)]

    def describe(self) -> list[dict]:
        """For listings: kind, origin, summary and each key's type, default and description
        (:func:`impedance_lab.plugin_listing.describe`)."""
        from .plugin_listing import describe

        return describe(self)


def _short(value: Any, limit: int = 60) -> str:
    text = repr(value)
    return text if len(text) <= limit else text[: limit - 3] + "..."


def schema_version() -> int:
    """Changes whenever a registry changes (generated schemas are cached on it)."""
    return _version


CONTROLLERS = Registry(
    "controller", "impedance_lab.controllers", "impedance_lab.controllers.controller:Controller"
)
STIFFNESS_PROFILES = Registry(
    "stiffness profile",
    "impedance_lab.stiffness_profiles",
    "impedance_lab.environment.stiffness.profile:StiffnessProfile",
)
POSITION_PROFILES = Registry(
    "position profile",
    "impedance_lab.position_profiles",
    "impedance_lab.trajectories.profile:PositionProfile",
)
FORCE_PROFILES = Registry(
    "force profile",
    "impedance_lab.force_profiles",
    "impedance_lab.trajectories.profile:ForceProfile",
)
DISTURBANCE_PROFILES = Registry(
    "disturbance profile",
    "impedance_lab.disturbance_profiles",
    "impedance_lab.environment.disturbances.profile:WrenchProfile",
)
SENSORS = Registry(
    "sensor model",
    "impedance_lab.sensors",
    "impedance_lab.environment.sensors.sensor:ForceSensorModel",
    default_kind="gaussian",
)

ACTUATORS = Registry(
    "actuator model", "impedance_lab.actuators", "impedance_lab.actuators.actuator:ActuatorModel"
)
SURFACES = Registry(
    "surface", "impedance_lab.surfaces", "impedance_lab.environment.contact_law:ContactLaw"
)

#: Registries whose config section is a list of plug-ins (applied in order).
LIST_REGISTRIES: dict[str, Registry] = {
    "environment.sensor_faults": SENSORS,
    "simulation.actuator_faults": ACTUATORS,
}

#: Every registry by the dotted config key of the section it fills.
REGISTRIES: dict[str, Registry] = {
    "controller": CONTROLLERS,
    "environment.stiffness": STIFFNESS_PROFILES,
    "environment.sensor": SENSORS,
    "task.position": POSITION_PROFILES,
    "task.force": FORCE_PROFILES,
    "environment.surface": SURFACES,
    "environment.disturbances.force": DISTURBANCE_PROFILES,
    "environment.disturbances.torque": DISTURBANCE_PROFILES,
}

#: Plug-in sections inside the items of a list of mappings: (list key, item key, registry).
ITEM_REGISTRIES: tuple[tuple[str, str, Registry], ...] = (
    ("environment.disturbances", "force", DISTURBANCE_PROFILES),
    ("environment.disturbances", "torque", DISTURBANCE_PROFILES),
)
