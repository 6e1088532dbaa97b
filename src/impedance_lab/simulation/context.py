"""What a part's ``to_compiled(ctx)`` gets: the :class:`CompileContext` of one experiment.

Every part of an experiment that the compiled engine can run says how it compiles with
``to_compiled(ctx: CompileContext)``: it returns its C++ object (built from
``ctx.engine``'s bound classes and their option structs) or, for a profile of time, its table
at ``ctx.sample_times`` and ``ctx.stage_times``. This module is the whole of what such a
method may use; :mod:`.compiled` builds the context and composes what the parts return.
"""

from __future__ import annotations

from collections.abc import Callable
from types import ModuleType
from typing import Any

import numpy as np

from ..exceptions import EngineInputError, NotCompilable
from ..robot.model import RobotModel
from .experiment import Experiment

__all__ = ["NO_TO_COMPILED", "CompileContext", "compile_part"]

NO_TO_COMPILED = "this part has no `to_compiled`"


class CompileContext:
    """What a part's ``to_compiled(ctx)`` may use to build its C++ object.

    Attributes:
        engine: The extension module (``engine.controllers``, ``engine.stages``,
            ``engine.loop``, ``engine.robot``).
        experiment: The experiment being compiled.
        dt: Control period T_s [s].
        steps: N periods (N + 1 samples).
        samples: N + 1.
        sample_times: t_k = k T_s [s], shape (N + 1,).
        stage_times: The RK4 stage times t_i, t_i + h/2, t_i + h of every substep [s],
            shape (N·substeps, 3).
    """

    def __init__(self, engine: ModuleType, exp: Experiment) -> None:
        self.engine = engine
        self.experiment = exp
        self.dt = float(exp.dt)
        self.steps = exp.steps
        self.samples = self.steps + 1
        N, substeps = self.steps, exp.plant.substeps
        #: The experiment's group cache (see :meth:`cached`), or None.
        self.cache = exp.compile_cache
        times = self.cached("times", lambda: _times(self.dt, N, substeps))
        self.sample_times, self.stage_times = times
        self._robots: dict[int, Any] = {}  # by id() of the model
        self._after: list[Callable[[], None]] = []

    def cached(self, key: Any, make: Callable[[], Any]) -> Any:
        """``make()``, once per experiment group when the experiment has a compile cache
        (only for values the loop copies and that depend on the parts a group shares: its
        robots, profiles, plant and periods); every call otherwise."""
        if self.cache is None:
            return make()
        if key not in self.cache:
            self.cache[key] = make()
        return self.cache[key]

    def robot_spec(self, model: RobotModel) -> Any:
        """``model.compiled_spec(engine)``, the model field by field (once per group's model)."""
        return self.cached_for(model, "spec", lambda: model.compiled_spec(self.engine))

    def cached_for(self, part: Any, what: str, make: Callable[[], Any]) -> Any:
        """:meth:`cached` by a part a group shares (a robot model, a stiffness profile): the
        entry holds the part, so its ``id`` is not reused by another part while it lives."""
        return self.cached((what, id(part)), lambda: (part, make()))[1]

    def new_robot(self, model: RobotModel) -> Any:
        """A new compiled ``Robot`` of ``model``: in a group, a copy of the group's robot of
        that model (Pinocchio's model copied in C++, its data fresh: the same robot as one
        rebuilt from its spec, without building it again); else built from
        :meth:`robot_spec`."""
        robot_class = self.engine.robot.Robot
        if self.cache is None or not hasattr(robot_class, "copy"):
            return robot_class(self.robot_spec(model))
        template = self.cached_for(model, "robot", lambda: robot_class(self.robot_spec(model)))
        return template.copy()

    def robot(self, model: RobotModel) -> Any:
        """The compiled ``Robot`` of ``model`` (one per model object in this experiment)."""
        key = id(model)
        if key not in self._robots:
            self._robots[key] = compile_part(model, self, "robot")
        return self._robots[key]

    def after_run(self, callback: Callable[[], None]) -> None:
        """Call ``callback()`` once the compiled run has ended (e.g. to read back a count)."""
        self._after.append(callback)

    def run_finished(self) -> None:
        """Call the :meth:`after_run` callbacks, in order (the compiled run has ended)."""
        for callback in self._after:
            callback()

    def finite(self, values, shape: tuple, what: str) -> np.ndarray:
        """``values`` as a C-contiguous float array of ``shape``, all finite.

        Raises:
            EngineInputError: The shape differs or a value is not finite (names ``what``).
        """
        out = np.asarray(values, dtype=float)
        if out.shape != tuple(shape):
            raise EngineInputError(f"{what} tabulated to shape {out.shape}, expected {shape}")
        if not np.all(np.isfinite(out)):
            k = int(np.argmax(~np.isfinite(out).reshape(len(out), -1).all(axis=1)))
            raise EngineInputError(f"{what} is not finite at tabulated row {k}")
        return np.ascontiguousarray(out)

    def compile(self, part: Any, what: str) -> Any:
        """``part.to_compiled(self)``; :class:`NotCompilable` naming ``what`` without one."""
        return compile_part(part, self, what)


def _times(dt: float, N: int, substeps: int) -> tuple[np.ndarray, np.ndarray]:
    """Times exactly as the Python loop computes them: t_k = k·T_s, t_i = t_k + i·h [s]."""
    sample_times = np.arange(N + 1) * dt
    h = dt / substeps
    t_i = (sample_times[:N, None] + np.arange(substeps) * h).ravel()
    return sample_times, np.stack([t_i, t_i + 0.5 * h, t_i + h], axis=1)


def compile_part(part: Any, ctx: CompileContext, what: str) -> Any:
    """``part.to_compiled(ctx)``, or :class:`NotCompilable` when the part has none."""
    to_compiled = getattr(part, "to_compiled", None)
    if to_compiled is None:
        raise NotCompilable(f"{what} {type(part).__name__}", NO_TO_COMPILED)
    return to_compiled(ctx)
