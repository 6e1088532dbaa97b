"""The force-sensor concept: turns the true contact force into the controller's reading."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ...contract import Contract, any_value, vector
from ...plugins import BuildContext, PluginConfig
from ...state import Stateful, StatefulChain

if TYPE_CHECKING:
    from ...simulation.context import CompileContext

__all__ = ["ForceSensorModel", "SensorChain"]


class ForceSensorModel(Stateful, abc.ABC):
    """A wrist force sensor: ``measure(true force [N]) -> reading [N]``, once per sample.

    A plug-in subclass sets ``Config`` and implements :meth:`measure` (and :meth:`reset` when
    it has state, e.g. a random generator or a delay line). A stage with memory between
    samples (a filter, a delay line, a held reading) exposes it as a state vector
    (:class:`~impedance_lab.state.Stateful`); a random generator's draws are not state: they
    are the period's input (:meth:`seek` puts a stage at sample k's draws).
    """

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        3,
        {"measure": vector("a force reading [N]"), "reset": any_value(), "describe": any_value()},
    )
    #: The attribute (and config key) holding a whole-period delay [periods] that this stage
    #: imposes, or None: the builder refuses a delay that is not shorter than the run.
    delay_key: ClassVar[str | None] = None

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ForceSensorModel:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    def reset(self) -> None:
        """Restart for a new run (the same readings again for the same forces)."""

    def seek(self, k: int) -> None:
        """Make the next :meth:`measure` use the random draws of sample ``k`` of a run
        (stages without randomness need nothing)."""

    @abc.abstractmethod
    def measure(self, force: np.ndarray) -> np.ndarray:
        """The reading of the true force ``force`` [N] (world axes, shape (3,))."""

    def describe(self) -> str:
        """One line for the run's outputs: the kind and its settings."""
        settings = ", ".join(f"{k}={v}" for k, v in vars(self).items() if not k.startswith("_"))
        return f"{type(self).__name__}({settings})"


class SensorChain(StatefulChain, ForceSensorModel):
    """A sensor model followed by faults, each reading the previous one's output.

    Args:
        stages: Sensor models applied in order (e.g. Gaussian noise, then delay, then dropouts).
    """

    def __init__(self, stages) -> None:
        self.stages = list(stages)

    def reset(self) -> None:
        for stage in self.stages:
            stage.reset()

    def seek(self, k: int) -> None:
        for stage in self.stages:
            stage.seek(k)

    def measure(self, force: np.ndarray) -> np.ndarray:
        for stage in self.stages:
            force = stage.measure(force)
        return force

    def describe(self) -> str:
        return " -> ".join(stage.describe() for stage in self.stages)

    def to_compiled(self, ctx: CompileContext) -> list:
        """The compiled stages, in order (each stage's own ``to_compiled``)."""
        return [ctx.compile(stage, "stage") for stage in self.stages]
