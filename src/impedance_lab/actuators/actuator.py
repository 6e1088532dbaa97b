"""The actuator concept: turns the controller's torque command into the torque applied."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ..contract import Contract, any_value, vector
from ..plugins import BuildContext, PluginConfig
from ..state import Stateful, StatefulChain

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["ActuatorChain", "ActuatorModel"]


class ActuatorModel(Stateful, abc.ABC):
    """``apply(commanded τ [N·m]) -> applied τ [N·m]``, once per control period.

    A plug-in (entry-point group ``impedance_lab.actuators``, config list
    ``simulation.actuator_faults``): set ``Config``, implement :meth:`apply` (and
    :meth:`reset` when it has state). The controller never sees it: it models the plant.
    A stage with memory between periods (a delay line, the last applied torque) exposes it as
    a state vector (:class:`~impedance_lab.state.Stateful`), of :attr:`state_width` (nv)
    columns where it holds torques.
    """

    #: nv, the width of a held torque in the state (set by the period map; None: unknown).
    state_width: int | None = None

    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        "plant_robot.nv",
        {"apply": vector("applied τ [N·m]"), "reset": any_value(), "describe": any_value()},
    )
    #: The attribute (and config key) holding a whole-period delay [periods] that this stage
    #: imposes, or None: the builder refuses a delay that is not shorter than the run.
    delay_key: ClassVar[str | None] = None

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> ActuatorModel:
        """Build from a validated config (``kind`` excluded from the keyword arguments)."""
        return cls(**config.model_dump(exclude={"kind"}))

    def reset(self) -> None:
        """Restart for a new run."""

    @abc.abstractmethod
    def apply(self, tau: np.ndarray) -> np.ndarray:
        """The torque applied for the commanded ``tau`` [N·m], shape (nv,)."""

    def describe(self) -> str:
        """One line for the run's outputs."""
        settings = ", ".join(f"{k}={v}" for k, v in vars(self).items() if not k.startswith("_"))
        return f"{type(self).__name__}({settings})"


class ActuatorChain(StatefulChain, ActuatorModel):
    """Actuator models applied in order (e.g. delay, then rate limit, then saturation)."""

    def __init__(self, stages) -> None:
        self.stages = list(stages)

    def reset(self) -> None:
        for stage in self.stages:
            stage.reset()

    def apply(self, tau: np.ndarray) -> np.ndarray:
        for stage in self.stages:
            tau = stage.apply(tau)
        return tau

    def describe(self) -> str:
        return " -> ".join(stage.describe() for stage in self.stages)

    def to_compiled(self, ctx: CompileContext) -> list:
        """The compiled stages, in order (each stage's own ``to_compiled``)."""
        return [ctx.compile(stage, "stage") for stage in self.stages]
