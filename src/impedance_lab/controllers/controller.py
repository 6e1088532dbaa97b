"""The inner-loop controller concept: one abstract base, one file per concrete controller."""

from __future__ import annotations

import abc
from typing import ClassVar

import numpy as np

from ..robot.model import RobotModel
from ..signals import Sample, Target

__all__ = ["Controller"]


class Controller(abc.ABC):
    """An inner-loop controller: turns a measured sample and the outer loop's target into τ.

    Subclasses implement :meth:`compute` (and :meth:`reset` when they have state). They see the
    measurements and their own robot model only (which may differ from the simulated plant).

    Args:
        robot: The model the controller believes (kinematics, and dynamics if it uses them).
        dt: Control period T_s [s]; adaptation laws are integrated by forward Euler at T_s.
    """

    #: Short name used in tables, file names and the ``kind`` key of configs.
    name: ClassVar[str] = "controller"

    def __init__(self, robot: RobotModel, dt: float) -> None:
        self.robot = robot
        self.dt = float(dt)

    def reset(self, sample: Sample, target: Target) -> None:  # noqa: B027 - optional hook
        """Prepare for a new run starting at ``sample``; stateless controllers need nothing."""

    @abc.abstractmethod
    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        """Joint torque τ [N·m], shape (nv,), to hold over the next period."""

    def state_norms(self) -> dict[str, float]:
        """Norms of the adaptive states, for logging (empty when there are none)."""
        return {}
