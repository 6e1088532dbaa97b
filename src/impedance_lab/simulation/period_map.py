"""The loop's one-period map z_{k+1} = Φ(z_k, t_k), on the full state of every part.

The closed loop of :mod:`.simulator` is a sampled-data system: the plant's (q, q̇) integrated
over T_s under a held torque, and the discrete states of the controller, the outer loop and
the sensor and actuator stages updated once a period. :func:`period_map` exposes that map:

* :attr:`PeriodMap.names` / :attr:`PeriodMap.groups`: one name and one group
  (:data:`GROUPS`) per entry of the state vector z, part by part, in this order::

      plant.q[i]  plant.v[j]        q: Pinocchio's configuration (nq entries, a continuous
                                    joint as cos θ, sin θ), v = q̇ (nv entries)  [rad, m, /s]
      controller.<name>             the controller's own (``state_fields``): DAC f_a, A, B,
                                    K_a; IAC p_hat, force_integral; a classic's
                                    force_integral; the admittance's x_a, dx_a, q_r; ...
      outer_loop.x_t[i]  .dx_t[i]   the hybrid impedance target (eqs. 4–7)
      sensor<i>.<name>              each sensor stage with memory (low-pass y, u; delay
                                    line; dropout's held reading), i its place in the chain
      actuator<i>.<name>            each actuator stage with memory (delay line; the rate
                                    limit's last torque)

  Memory that is empty before a first sample (a trapezoid's previous sample, a filter not yet
  primed, a delay line) has a flag entry ``<name>.set`` (1 held, 0 empty).
* :meth:`PeriodMap.step_from` sets every part from z and runs exactly one period of the loop
  from t_k (measure, outer loop, controller, actuators, plant RK4 over T_s with τ held),
  through the loop's own steps (``_Run.measure``, ``control``, ``advance``): z' is, bit for
  bit, the next state of a run that reached z at t_k. The divergence bounds are not checked
  (a map is evaluated off the run too); a torque that is not finite gives a NaN plant state.
* :meth:`PeriodMap.states_at` runs the experiment once from its initial state, with its own
  bounds, and records z at the start of the periods asked for.

Noise is an input of the period, not state: a Gaussian sensor stage adds, in ``step_from``
at t_k, the draw the run makes at sample k, and a dropout stage uses the run's draw of sample
k (each stage's ``seek``), so ``step_from`` along a noisy run reproduces it exactly.

At t = 0 the loop's own first period resets the outer loop (x_t = x, ẋ_t = ẋ of the sample)
and the controller (:meth:`~impedance_lab.controllers.controller.Controller.reset`), so
``step_from(z, 0)`` overwrites those entries of z; linearize at t > 0.

A user's controller or stage that declares no state has none here (:attr:`PeriodMap.stateless`
names each such user part): its memory, if it keeps any, is not reset by ``step_from``.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..actuators.actuator import ActuatorChain
from ..environment.sensors.sensor import SensorChain
from ..exceptions import ConfigError, StateSizeError
from ..plugin_guard import LOOP_CLOCK, is_user_class
from ..state import GROUPS, StateField, StateLayout, check_state_size
from .experiment import Experiment
from .simulator import _Run
from .stop import Stop

__all__ = ["GROUPS", "PeriodMap", "StateSamples", "near_changes", "period_map"]

ENGINES = ("python", "compiled")


@dataclass(frozen=True)
class StateSamples:
    """States recorded along one run (:meth:`PeriodMap.states_at`).

    Attributes:
        times: The period start times t_k = k T_s actually used [s], shape (m,).
        z: The full state at the start of each of those periods, shape (m, n).
        in_contact: The tool in contact at t_k (the contact law's penetration δ > 0), (m,).
        near_change: Contact changes within one period of t_k (before or after), (m,).
    """

    times: np.ndarray
    z: np.ndarray
    in_contact: np.ndarray
    near_change: np.ndarray


def stages_of(chain: Any) -> list:
    """The stages of a sensor or actuator chain (one stage on its own; none for None)."""
    if chain is None:
        return []
    if isinstance(chain, SensorChain | ActuatorChain):
        return list(chain.stages)
    return [chain]


class _PlantState:
    """The plant's part of z: y = (q, q̇) of the run (Pinocchio's q, nq entries; q̇, nv)."""

    def __init__(self, run: _Run) -> None:
        self.run = run
        robot = run.plant.robot
        self.layout = StateLayout(
            (StateField("q", (robot.nq,), "plant"), StateField("v", (robot.nv,), "plant"))
        )

    def state(self) -> np.ndarray:
        return np.array(self.run.y, dtype=float)

    def set_state(self, z: np.ndarray) -> None:
        self.run.y = np.array(z, dtype=float)


def parts_of(exp: Experiment) -> list[tuple[str, Any]]:
    """The stateful parts of ``exp`` with their prefixes in z, in z's order (the plant aside)."""
    parts: list[tuple[str, Any]] = [("controller", exp.controller), ("outer_loop", exp.outer_loop)]
    parts += [(f"sensor{i}", s) for i, s in enumerate(stages_of(exp.sensor))]
    parts += [(f"actuator{i}", a) for i, a in enumerate(stages_of(exp.actuator))]
    return parts


class _MapRun(_Run):
    """The Python loop's run, kept for single periods: a stop keeps no rows (none are logged)."""

    def stop(self, stop: Stop, last: int) -> bool:
        self.stopped = stop
        return False


class PeriodMap:
    """The one-period map of one experiment's loop (see the module docstring).

    Attributes:
        names: One per entry of z (``plant.q[0]``, ``controller.p_hat[3]``, ...).
        groups: One of :data:`GROUPS` per entry.
        dt: T_s [s].
        size: n = len(names).
        engine: ``python`` (this class) or ``compiled``.
        stateless: The user's parts (controller, stages) that declare no state.
    """

    engine = "python"

    def __init__(self, exp: Experiment) -> None:
        self.experiment = exp
        self.dt, self.steps, self.duration = float(exp.dt), exp.steps, float(exp.duration)
        nv = exp.plant.robot.nv
        for stage in stages_of(exp.actuator):
            if hasattr(stage, "state_width"):
                stage.state_width = nv  # the width of a held torque
        self._parts = parts_of(exp)
        self._run = self._new_run(exp, free=True)
        plant = _PlantState(self._run)
        self._layouts = [("plant", plant.layout)] + [
            (prefix, part.state_layout()) for prefix, part in self._parts
        ]
        names: list[str] = []
        groups: list[str] = []
        self._slices: list[slice] = []
        for prefix, layout in self._layouts:
            self._slices.append(slice(len(names), len(names) + layout.size))
            names += [f"{prefix}.{name}" for name in layout.names]
            groups += layout.groups
        self.names, self.groups, self.size = tuple(names), tuple(groups), len(names)
        self.stateless = tuple(
            f"{prefix} ({type(part).__name__})"
            for prefix, part in self._parts
            if is_user_class(type(part)) and part.state_layout().size == 0
        )
        self._initial = self._state_of(self._run)
        # Period 0 once (its resets fix what a part keeps from the run's start and is not
        # state, e.g. the admittance's inner gains), then back to the initial state.
        with LOOP_CLOCK.running():
            self._period(self._run, 0, 0.0)

    # ------------------------------------------------------------------ the state vector
    @staticmethod
    def _new_run(exp: Experiment, free: bool) -> _MapRun:
        run = _MapRun(exp, None)
        if free:  # a map is evaluated off the run too: no divergence bound stops a period
            run.limits = dataclasses.replace(
                exp.limits, max_joint_speed=np.inf, max_torque=np.inf, min_singular_value=0.0
            )
            run.check_limits = False
        return run

    def _state_of(self, run: _Run) -> np.ndarray:
        z = np.empty(self.size)
        z[self._slices[0]] = run.y
        for (_, part), sl in zip(self._parts, self._slices[1:], strict=True):
            z[sl] = part.state()
        return z

    def _set(self, run: _Run, z) -> None:
        z = check_state_size("period map", z, self.size)
        run.y = np.array(z[self._slices[0]])
        for (prefix, part), sl in zip(self._parts, self._slices[1:], strict=True):
            try:
                part.set_state(z[sl])
            except StateSizeError as exc:  # a part's own layout changed: name it in z's terms
                name = f"{prefix} ({type(part).__name__}) state vector"
                raise StateSizeError(name, exc.expected, exc.got) from None

    def _k(self, t: float, last: int, what: str) -> int:
        t = float(t)
        k = round(t / self.dt) if np.isfinite(t) else -1
        if k < 0 or k > last:
            raise ConfigError(
                [(what, f"t = {t:g} s is outside the run: 0 ≤ t ≤ {last * self.dt:g} s")]
            )
        return k

    @staticmethod
    def _period(run: _Run, k: int, t: float) -> bool:
        """The loop's period k from the run's current state (``simulate``'s body without the
        log's row); False when it stopped (the stop in ``run.stopped``)."""
        LOOP_CLOCK.k, LOOP_CLOCK.t = k, t
        if not run.measure(k, t):
            return False
        run.control(k, t)
        return run.advance(k, t)

    # ------------------------------------------------------------------ the protocol
    def step_from(self, z: np.ndarray, t: float) -> np.ndarray:
        """z' after one period from state ``z`` at the period start nearest ``t`` [s].

        Raises:
            StateSizeError: ``z`` is not of :attr:`size` entries.
            ConfigError: ``t`` is outside [0, duration − T_s] (naming ``t``).
        """
        k = self._k(t, self.steps - 1, "t")
        t = k * self.dt  # exactly the loop's t_k
        run = self._run
        self._set(run, z)
        self.experiment.sensor.seek(k)
        run.stopped = Stop()
        with LOOP_CLOCK.running():
            ok = self._period(run, k, t)
        if not ok and not np.isfinite(run.tau).all():
            run.y = np.full_like(run.y, np.nan)  # the torque failed: no next state
        return self._state_of(run)

    def contact_at(self, z: np.ndarray, t: float) -> bool:
        """True when the tool is in contact (penetration δ > 0) in state ``z`` at ``t`` [s]."""
        z = check_state_size("period map", z, self.size)
        plant, nq = self.experiment.plant, self.experiment.plant.robot.nq
        y = z[self._slices[0]]
        return bool(plant.contact(float(t), y[:nq], y[nq:]).penetration > 0.0)

    def states_at(self, times: Sequence[float]) -> StateSamples:
        """One run of the experiment from its initial state (its own divergence bounds),
        recording z at the start of the periods nearest ``times`` [s]; a run that stops early
        records the periods it reached only.

        Raises:
            ConfigError: A time outside [0, duration] (naming it).
        """
        ks = sorted({self._k(t, self.steps, "times") for t in np.atleast_1d(times)})
        run = self._new_run(self.experiment, free=False)
        self._set(run, self._initial)
        wanted, last = set(ks), min(self.steps, ks[-1] + 1) if ks else -1
        rows: dict[int, np.ndarray] = {}
        contact: list[bool] = []
        with LOOP_CLOCK.running():
            for k in range(last + 1):
                t = k * self.dt
                if k in wanted:
                    rows[k] = self._state_of(run)
                LOOP_CLOCK.k, LOOP_CLOCK.t = k, t
                if not run.measure(k, t):
                    break
                contact.append(bool(run.contact.penetration > 0.0))
                if k == last:
                    break
                run.control(k, t)
                if not run.advance(k, t):
                    break
        return near_changes(ks, rows, contact, self.dt, self.size)


def near_changes(ks, rows: dict, contact: list[bool], dt: float, size: int) -> StateSamples:
    """The :class:`StateSamples` of the periods ``ks`` reached (``rows``), with contact at
    every period run (``contact``, from k = 0) and its changes within one period."""
    got = [k for k in ks if k in rows and k < len(contact)]
    inside = np.array(contact, dtype=bool)
    near = []
    for k in got:
        before = k > 0 and inside[k - 1] != inside[k]
        after = k + 1 < len(inside) and inside[k + 1] != inside[k]
        near.append(bool(before or after))
    return StateSamples(
        times=np.array(got, dtype=float) * dt,
        z=np.array([rows[k] for k in got]).reshape(len(got), size),
        in_contact=inside[got] if got else np.zeros(0, bool),
        near_change=np.array(near, dtype=bool),
    )


def period_map(experiment: Experiment, engine: str = "python") -> PeriodMap:
    """The one-period map of ``experiment``'s loop on ``engine`` (``python`` | ``compiled``).

    Raises:
        ConfigError: An unknown engine.
        NotCompilable: ``compiled`` with a part that has no compiled state (naming it).
    """
    if engine == "python":
        return PeriodMap(experiment)
    if engine == "compiled":
        from .period_map_compiled import CompiledPeriodMap

        return CompiledPeriodMap(experiment)
    raise ConfigError([("engine", f"expected one of {', '.join(ENGINES)}, got {engine!r}")])
