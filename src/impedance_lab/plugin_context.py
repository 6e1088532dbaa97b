"""What a plug-in's builder works with: :class:`PluginConfig`, the base of its config model,
and :class:`BuildContext`, the robot, periods and dotted-key problem list it is built under.

Both are re-exported by :mod:`impedance_lab.plugins`, where plug-ins import them from.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Any

import numpy as np
from pydantic import BaseModel, ConfigDict

from .exceptions import ConfigError

__all__ = ["BuildContext", "PluginConfig"]


class PluginConfig(BaseModel):
    """Base of every plug-in's config model: strict types (no ``true`` for a number),
    unknown keys forbidden, no inf/NaN, immutable."""

    model_config = ConfigDict(extra="forbid", frozen=True, allow_inf_nan=False, strict=True)


@dataclass
class BuildContext:
    """What a plug-in's builder gets, besides its own config.

    Attributes:
        section: Dotted key of the plug-in's config section, e.g. ``controller``.
        robot: The model the controller believes (task axes, kinematics, dynamics).
        plant_robot: The simulated robot.
        dt: Control period T_s [s].
        duration: Task duration T [s].
        problems: ``(dotted_key, message)`` collected so far (shared by all sections).
        source: The config file, for messages.
        null_space: The posture task of a redundant arm (None when the task is square).
        singularity_damping: λ of damped least squares [m]; 0 unless
            ``simulation.singularity: damped``.
        robot_cache: A :class:`~impedance_lab.robot.cache.RobotCache` the robots and base
            parameterizations come from, or None (nothing cached; the default).
    """

    section: str
    robot: Any
    plant_robot: Any
    dt: float
    duration: float
    problems: list[tuple[str, str]] = field(default_factory=list)
    source: str | None = None
    null_space: Any = None
    singularity_damping: float = 0.0
    robot_cache: Any = None

    def at(self, section: str) -> BuildContext:
        """The same context for another section (problems stay shared)."""
        return BuildContext(
            section,
            self.robot,
            self.plant_robot,
            self.dt,
            self.duration,
            self.problems,
            self.source,
            self.null_space,
            self.singularity_damping,
            self.robot_cache,
        )

    def require_square(self, what: str) -> None:
        """Record a problem when the task has fewer axes than the arm has joints."""
        if self.robot.n_task != self.robot.nv:
            self.problem(
                "",
                f"{what} needs as many task axes as joints ({self.robot.n_task} axes, "
                f"{self.robot.nv} joints); for a redundant arm use dac, iac or baseline",
            )

    def key(self, name: str) -> str:
        """Dotted key of ``name`` in this section."""
        return f"{self.section}.{name}" if name else self.section

    def problem(self, name: str, message: str) -> None:
        """Record a problem with key ``name`` of this section."""
        self.problems.append((self.key(name), message))

    def vector(self, name: str, value: Any, size: int, what: str) -> np.ndarray | None:
        """``value`` as a finite (size,) array (a scalar is broadcast), else a problem: None."""
        arr = np.asarray(value, dtype=float)
        if arr.ndim == 0:
            arr = np.full(size, float(arr))
        if arr.shape != (size,):
            got = len(np.atleast_1d(arr)) if arr.ndim <= 1 else f"shape {arr.shape}"
            self.problem(name, f"expected {size} numbers ({what}), got {got}")
            return None
        if not np.all(np.isfinite(arr)):
            self.problem(name, "values must be finite")
            return None
        return arr

    def per_axis(self, name: str, value: Any) -> np.ndarray | None:
        """One value per task axis of the controller's robot (see :meth:`vector`)."""
        axes = ", ".join(self.robot.task_axes)
        return self.vector(name, value, self.robot.n_task, f"one per task axis {axes}")

    def check(self) -> None:
        """Raise :class:`ConfigError` with every problem collected so far, if any."""
        if self.problems:
            raise ConfigError(self.problems, self.source)
