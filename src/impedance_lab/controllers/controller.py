"""The inner-loop controller concept: one abstract base, one file per concrete controller."""

from __future__ import annotations

import abc
from typing import TYPE_CHECKING, Any, ClassVar

import numpy as np
from pydantic import BaseModel

from ..contract import Contract, any_value, norms, vector
from ..plugins import BuildContext, PluginConfig
from ..robot.model import RobotModel
from ..signals import Sample, Target
from ..state import Stateful

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["Controller", "compiled_null_space", "per_axis"]


class Controller(Stateful, abc.ABC):
    """An inner-loop controller: turns a measured sample and the outer loop's target into τ.

    Subclasses implement :meth:`compute` (and :meth:`reset` when they have state). They see the
    measurements and their own robot model only (which may differ from the simulated plant).

    A controller with memory between periods exposes it as a state vector
    (:class:`~impedance_lab.state.Stateful`: ``state_names()``, ``state()``, ``set_state(z)``,
    by listing its ``state_fields()``); one that declares none has no state (the default), and
    the period map (:mod:`impedance_lab.simulation.period_map`) says so.

    A controller is a plug-in: its file also holds ``Config``, its pydantic config model (a
    :class:`~impedance_lab.plugins.PluginConfig`, a unit in each field's description), and
    :meth:`from_config`, its builder; it is registered under its ``kind`` by an entry point in
    the group ``impedance_lab.controllers``, or named in YAML by import path
    (``kind: "my_pkg.my_module:MyController"``).

    Args:
        robot: The model the controller believes (kinematics, and dynamics if it uses them).
        dt: Control period T_s [s]; adaptation laws and integrals are sampled by forward Euler
            at T_s unless a law's ``integral_rule`` / ``adaptation_rule`` says otherwise
            (:mod:`.rules`).
    """

    #: Short name used in tables and logs.
    name: ClassVar[str] = "controller"
    #: The config model of this controller's YAML section (without ``kind``).
    Config: ClassVar[type[BaseModel]] = PluginConfig
    #: Its hooks and what each returns (read by the plug-in guard).
    contract: ClassVar[Contract] = Contract(
        "robot.nv",
        {"compute": vector("τ [N·m]"), "reset": any_value(), "info": any_value(),
         "state_norms": norms()},
        hint="the sample and target a controller receives are read-only, on both engines: "
        "copy an array first, e.g. np.array(sample.q), to change it",
    )  # fmt: skip

    def __init__(self, robot: RobotModel, dt: float) -> None:
        self.robot = robot
        self.dt = float(dt)

    @classmethod
    def from_config(cls, config: Any, ctx: BuildContext) -> Controller:
        """Build from a validated config: by default ``cls(robot, dt, **keys)``.

        Override it to check shapes against the robot (``ctx.per_axis``, ``ctx.vector``,
        then ``ctx.check()``) or to convert values.
        """
        return cls(ctx.robot, ctx.dt, **config.model_dump(exclude={"kind"}))

    def reset(self, sample: Sample, target: Target) -> None:
        """Prepare for a new run starting at ``sample``; stateless controllers need nothing."""

    @abc.abstractmethod
    def compute(self, sample: Sample, target: Target) -> np.ndarray:
        """Joint torque τ [N·m], shape (nv,), to hold over the next period."""

    def to_compiled(self, ctx: CompileContext) -> Any:
        """This controller as the compiled loop's C++ ``Controller``.

        A built-in law returns its C++ class (``ctx.engine.controllers.DAC`` …) built from its
        options. This default hosts :meth:`compute` itself in the compiled loop (a subclass
        of the bound C++ ``Controller``, :mod:`.hosted`): the plant, sampling, sensor, outer
        loop and actuators run in C++ and call this Python controller once per period.
        """
        from .hosted import hosted

        return hosted(self, ctx)

    def describe(self) -> str:
        """One line for logs: the class's name and its short ``name``."""
        return f"{type(self).__name__} ({self.name})"

    def info(self) -> dict:
        """Facts about the built controller for the run's outputs (e.g. a loop bandwidth)."""
        return {}

    def state_norms(self) -> dict[str, float]:
        """Norms of the adaptive states, for logging (empty when there are none)."""
        return {}


def per_axis(value, n: int) -> np.ndarray:
    """``value`` (a scalar or one per axis) as a float vector of length ``n``."""
    return np.broadcast_to(np.asarray(value, float), (n,)).copy()


def compiled_null_space(ctx: CompileContext, task: Any, nv: int) -> Any:
    """The compiled ``NullSpace`` of a :class:`~impedance_lab.signals.NullSpaceTask` (inactive
    for None): posture q₀ [rad] (a configuration, (nq,)), K_n [N·m/rad], D_n [N·m·s/rad],
    each (nv,)."""
    out = ctx.engine.controllers.NullSpace()
    if task is not None:
        out.active = True
        out.posture = np.asarray(task.posture, float).copy()
        out.stiffness = per_axis(task.stiffness, nv)
        out.damping = per_axis(task.damping, nv)
    return out
