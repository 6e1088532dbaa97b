"""The stiffness-profile concept: K_e(t) [N/m] of the wall (eq. 3)."""

from __future__ import annotations

import abc
from typing import Any, ClassVar

from pydantic import BaseModel

from ...plugins import BuildContext, PluginConfig

__all__ = ["StiffnessProfile"]


class StiffnessProfile(abc.ABC):
    """Environment stiffness K_e(t) [N/m].

    A plug-in subclass sets ``Config`` (its keys) and implements :meth:`__call__`; the default
    :meth:`from_config` passes the config's keys to the constructor.
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> StiffnessProfile:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    @abc.abstractmethod
    def __call__(self, t: float) -> float:
        """K_e at time ``t`` [s], in N/m."""
