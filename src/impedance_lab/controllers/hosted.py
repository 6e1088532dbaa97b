"""A Python controller inside the compiled loop: its ``compute`` hosted by a nanobind trampoline.

:meth:`Controller.to_compiled <impedance_lab.controllers.controller.Controller.to_compiled>`
returns a :func:`hosted` object: a subclass of the bound C++ ``Controller`` whose methods the
compiled loop calls (holding the interpreter lock) at every period, with the plant, sampling,
sensor, outer loop and actuators all in C++. The controller sees the same
:class:`~impedance_lab.signals.Sample` and :class:`~impedance_lab.signals.Target` as on the
Python engine, with the same :class:`~impedance_lab.robot.model.TaskKinematics`; the arrays
are fresh copies each period, so a controller may keep them, and read-only, as on the Python
engine: writing into one raises the same error on both engines.
"""

from __future__ import annotations

from functools import cache
from typing import TYPE_CHECKING, Any

import numpy as np

from ..plugin_guard import LOOP_CLOCK
from ..robot.model import TaskKinematics
from ..signals import Sample, Target

if TYPE_CHECKING:
    from ..simulation.context import CompileContext

__all__ = ["hosted"]


@cache
def _host_class(engine: Any) -> type:
    base = engine.controllers.Controller

    class Hosted(base):  # type: ignore[misc, valid-type]
        """Calls a Python controller's reset, compute, state_norms and state from the compiled
        loop."""

        def __init__(self, controller: Any, robot: Any, dt: float) -> None:
            super().__init__(robot, dt)
            self.controller = controller

        def _views(self, s: Any, t: Any) -> tuple[Sample, Target]:
            q, dq = np.array(s.q), np.array(s.dq)
            J, dJ, J6 = np.array(s.J), np.array(s.dJ), np.array(s.J6)
            kin = TaskKinematics(
                np.array(s.x),
                np.array(s.dx),
                J,
                dJ,
                dJ @ dq,
                np.array(s.tool_position),
                np.array(s.tool_rotation),
                J6[:3] @ dq,
                J6,
            )
            sample = Sample(s.t, q, dq, kin.position, kin.velocity, np.array(s.force), kin)
            target = Target(
                np.array(t.x),
                np.array(t.dx),
                np.array(t.ddx),
                np.array(t.x_d),
                np.array(t.dx_d),
                np.array(t.ddx_d),
                np.array(t.f_d),
                np.array(t.selection),
            )
            for a in (*kin, sample.q, sample.dq, sample.force, *target):
                a.setflags(write=False)  # read-only, as on the Python engine
            return sample, target

        def reset(self, s: Any, t: Any) -> None:
            LOOP_CLOCK.k, LOOP_CLOCK.t = 0, s.t  # the period the compiled loop is at
            self.controller.reset(*self._views(s, t))

        def compute(self, s: Any, t: Any) -> np.ndarray:
            LOOP_CLOCK.k, LOOP_CLOCK.t = round(s.t / self.dt), s.t  # the compiled loop's period
            tau = self.controller.compute(*self._views(s, t))
            return np.ascontiguousarray(tau, dtype=float)

        def states(self) -> np.ndarray:
            return np.array(list(self.controller.state_norms().values()), dtype=float)

        def state(self) -> np.ndarray:  # the Python controller's own state vector
            return np.ascontiguousarray(self.controller.state(), dtype=float)

        def set_state(self, z: Any) -> None:
            self.controller.set_state(np.array(z, dtype=float))

    return Hosted


def hosted(controller: Any, ctx: CompileContext) -> Any:
    """``controller`` (any :class:`~impedance_lab.controllers.controller.Controller`) as a
    compiled-loop controller that calls its Python ``compute``."""
    return _host_class(ctx.engine)(controller, ctx.robot(controller.robot), ctx.dt)
