"""The one-period map on the compiled engine (``period_map(exp, engine="compiled")``).

The same map as :class:`~.period_map.PeriodMap` (same names, groups and state layout: every
C++ part writes its state in the order of its Python twin's ``state_fields()``), stepped by the
compiled loop's ``Stepper`` (``_core/src/loop.cpp``): ``step_from`` sets every C++ part from z
and runs the compiled loop's period k (measure, control, advance). It agrees with the Python
map to 1e-9 (the engines' usual agreement), not bit for bit.

A part whose compiled twin has no state of the Python twin's size (a user's stage compiled
without one, say) is refused when the map is built, naming the part.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..exceptions import NotCompilable
from ..plugin_guard import LOOP_CLOCK
from ..state import check_state_size
from .compiled import prepare
from .experiment import Experiment
from .period_map import PeriodMap, StateSamples, near_changes

__all__ = ["CompiledPeriodMap"]


class CompiledPeriodMap(PeriodMap):
    """:class:`~.period_map.PeriodMap` stepped by the compiled engine.

    Raises:
        NotCompilable: A part of the experiment does not compile, or its compiled twin keeps
            a state of another size than its Python twin (naming the part).
    """

    engine = "compiled"

    def __init__(self, exp: Experiment) -> None:
        super().__init__(exp)  # the names, groups and the initial state, from the Python twins
        prepared = prepare(exp)
        if isinstance(prepared, str):
            raise NotCompilable("period map (compiled)", prepared)
        loop_module = prepared.ctx.engine.loop
        if not hasattr(loop_module, "Stepper"):
            raise NotCompilable("period map (compiled)", "this build of the engine has no Stepper")
        self._prepared = prepared
        self._stepper = loop_module.Stepper(prepared.loop, False)
        self._bounded = loop_module.Stepper(prepared.loop, True)
        python = [layout.size for _, layout in self._layouts]
        compiled = [int(s) for s in self._stepper.sizes()]
        parts = [("plant", exp.plant)] + self._parts
        for (prefix, part), want, got in zip(parts, python, compiled, strict=True):
            if want != got:
                raise NotCompilable(
                    f"period map (compiled): {prefix} ({type(part).__name__})",
                    f"its compiled twin keeps {got} state entries, its Python twin {want}",
                )
        with LOOP_CLOCK.running(by_time=True):  # period 0's resets, as the Python map
            self._stepper.step(0, self._initial)

    def step_from(self, z: np.ndarray, t: float) -> np.ndarray:
        """z' after one period from ``z`` at the period start nearest ``t`` [s] (compiled)."""
        k = self._k(t, self.steps - 1, "t")
        z = np.ascontiguousarray(check_state_size("period map", z, self.size))
        with LOOP_CLOCK.running(by_time=True):
            return np.array(self._stepper.step(k, z), dtype=float)

    def states_at(self, times: Sequence[float]) -> StateSamples:
        """As :meth:`PeriodMap.states_at`, the run on the compiled engine (contact from the
        Python plant's contact law at each recorded state)."""
        ks = sorted({self._k(t, self.steps, "times") for t in np.atleast_1d(times)})
        stepper = self._bounded
        stepper.set_state(np.ascontiguousarray(self._initial))
        wanted, last = set(ks), min(self.steps, ks[-1] + 1) if ks else -1
        rows: dict[int, np.ndarray] = {}
        contact: list[bool] = []
        with LOOP_CLOCK.running(by_time=True):
            for k in range(last + 1):
                z = np.array(stepper.state(), dtype=float)
                if k in wanted:
                    rows[k] = z
                contact.append(self.contact_at(z, k * self.dt))
                if k == last or not stepper.period(k):
                    break
        return near_changes(ks, rows, contact, self.dt, self.size)
