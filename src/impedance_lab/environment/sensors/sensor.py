"""The force-sensor concept: turns the true contact force into the controller's reading."""

from __future__ import annotations

import abc
from typing import Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ...plugins import BuildContext, PluginConfig

__all__ = ["ForceSensorModel"]


class ForceSensorModel(abc.ABC):
    """A wrist force sensor: ``measure(true force [N]) -> reading [N]``, once per sample.

    A plug-in subclass sets ``Config`` and implements :meth:`measure` (and :meth:`reset` when
    it has state, e.g. a random generator or a delay line).
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ForceSensorModel:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    def reset(self) -> None:  # noqa: B027 - optional hook
        """Restart for a new run (the same readings again for the same forces)."""

    @abc.abstractmethod
    def measure(self, force: np.ndarray) -> np.ndarray:
        """The reading of the true force ``force`` [N] (world axes, shape (3,))."""
