"""The discretization rules of the controllers' discrete integrals and adaptation laws.

A law written in continuous time, d/dt I = u − leak·I (the IAC's ∫Δf of eq. 20, a classic's
force integral, the DAC's gains of eqs. 11–14 with leak α_i, the IAC's p̂ of eq. 23 with no
leak), is sampled every T_s. The paper does not say how; each law takes a ``*_rule`` key:

* ``forward`` (every default, the project's reading so far): I_k = Σ_{j<k} T_s u_j, i.e.
  I_{k+1} = (1 − T_s·leak) I_k + T_s u_k, applied **after** τ_k — explicit Euler; the value
  used at sample k holds the samples before k only (it lags by one sample).
* ``backward``: I_k = Σ_{j≤k} T_s u_j, i.e. I_k = (I_{k−1} + T_s u_k) / (1 + T_s·leak), applied
  **before** τ_k — implicit Euler; sample k's own term is in the value used at sample k.
* ``trapezoid``: I_k = Σ_{j<k} T_s (u_j + u_{j+1})/2, i.e. for k ≥ 1
  I_k = ((1 − T_s·leak/2) I_{k−1} + T_s (u_{k−1} + u_k)/2) / (1 + T_s·leak/2), applied
  **before** τ_k (I_0 = its initial value) — the trapezoidal rule; half of sample k's term is
  in the value used at sample k.

(With leak = 0 the three are exactly the sums.) Which estimate τ_k uses therefore follows from
the rule, and there is no separate order key: applying the forward (explicit) update before τ_k
instead of after would give Σ_{j≤k} — backward's sum exactly for a law without a leak (the
IAC's p̂, every ∫Δf), and within T_s·α ≈ 2·10⁻⁶ of it per step for the DAC's gains.

Held samples (the IAC's ``integral_hold_below``) freeze I; the trapezoid then restarts (no
interval spans a held sample).
"""

from __future__ import annotations

from typing import Literal

import numpy as np

from ..state import StateField

__all__ = [
    "ADAPTATION_RULE_DESCRIPTION",
    "INTEGRAL_RULE_DESCRIPTION",
    "RULES",
    "DiscreteIntegral",
    "Rule",
]

#: A discretization rule (see the module docstring).
Rule = Literal["forward", "backward", "trapezoid"]
#: Every rule, default first.
RULES: tuple[str, ...] = ("forward", "backward", "trapezoid")

#: The ``integral_rule`` key's description: the formula of each rule, for the config reference.
INTEGRAL_RULE_DESCRIPTION = (
    "how ∫Δf is summed at T_s, value used at sample k: forward I_k = Σ_{j<k} T_s Δf_j "
    "(updated after τ_k; the paper's reading so far), backward I_k = Σ_{j≤k} T_s Δf_j "
    "(updated before τ_k, sample k included), trapezoid I_k = Σ_{j<k} T_s (Δf_j + Δf_{j+1})/2 "
    "(updated before τ_k, half of sample k); a leak is treated by the same rule [-]"
)
#: The ``adaptation_rule`` key's description.
ADAPTATION_RULE_DESCRIPTION = (
    "how the adaptation law dX/dt = r(X, u) is integrated at T_s, estimate used at sample k: "
    "forward X_k = X_{k−1} + T_s r(X_{k−1}, u_{k−1}) (explicit Euler, updated after τ_k), "
    "backward X_k = X_{k−1} + T_s r(X_k, u_k) (implicit Euler, updated before τ_k, sample k "
    "included), trapezoid X_k = X_{k−1} + T_s (r_{k−1} + r_k)/2 (updated before τ_k) [-]"
)


class DiscreteIntegral:
    """∫u dt (with an optional leak, d/dt I = u − leak·I) summed by a :data:`Rule`.

    Call :meth:`before` with sample k's u before τ_k and :meth:`after` after it; :attr:`value`
    between them is the value the law uses at sample k (the module docstring's I_k).

    Args:
        rule: ``forward``, ``backward`` or ``trapezoid``.
        dt: T_s [s].
        size: Length of u.
        leak: leak [1/s] (0: a pure integral).
    """

    def __init__(self, rule: str, dt: float, size: int, leak: float = 0.0) -> None:
        if rule not in RULES:
            raise ValueError(f"unknown rule {rule!r}; expected one of {', '.join(RULES)}")
        self.rule, self.dt, self.size, self.leak = rule, float(dt), int(size), float(leak)
        self._half_dt = 0.5 * self.dt
        self._keep = 1.0 - self.dt * self.leak  # forward: 1 − T_s·leak
        self._implicit = 1.0 / (1.0 + self.dt * self.leak)  # backward: 1/(1 + T_s·leak)
        self._half_keep = 1.0 - self._half_dt * self.leak  # trapezoid: (1 − T_s·leak/2)
        self._half_implicit = 1.0 / (1.0 + self._half_dt * self.leak)  # / (1 + T_s·leak/2)
        self.reset()

    def reset(self) -> None:
        """I = 0 and no previous sample (a new run)."""
        self.value = np.zeros(self.size)
        self._prev: np.ndarray | None = None

    def state_fields(self, label: str, group: str = "integrals") -> tuple[StateField, ...]:
        """Its memory as state fields: I (``label``, (size,)) and, for the trapezoid, the
        previous sample's u (``label_prev``, empty after a held sample)."""
        fields = [StateField(label, (self.size,), group)]
        if self.rule == "trapezoid":
            prev = f"{label}_prev"
            fields.append(StateField(prev, (self.size,), group, flag=prev))
        return tuple(fields)

    def state_values(self) -> list:
        """I and (trapezoid) the previous u, for :meth:`state_fields`."""
        return [self.value] if self.rule != "trapezoid" else [self.value, self._prev]

    def put_state_values(self, values: list) -> None:
        """Set I and (trapezoid) the previous u from :meth:`state_values`' layout."""
        self.value = values[0]
        if self.rule == "trapezoid":
            self._prev = values[1]

    def before(self, u: np.ndarray, held: bool = False) -> None:
        """Sample k's contribution for the rules that include it in I_k (backward, trapezoid)."""
        if self.rule == "forward":
            return
        if held:
            self._prev = None
            return
        if self.rule == "backward":
            if self.leak == 0.0:
                self.value = self.value + self.dt * u
            else:
                self.value = self._implicit * (self.value + self.dt * u)
            return
        if self._prev is not None:
            if self.leak == 0.0:
                self.value = self.value + self._half_dt * (self._prev + u)
            else:
                self.value = self._half_implicit * (
                    self._half_keep * self.value + self._half_dt * (self._prev + u)
                )
        self._prev = np.array(u, dtype=float)

    def after(self, u: np.ndarray, held: bool = False) -> None:
        """Sample k's contribution for the forward rule (giving I_{k+1})."""
        if self.rule != "forward" or held:
            return
        if self.leak == 0.0:
            self.value = self.value + self.dt * u
        else:
            self.value = self._keep * self.value + self.dt * u


class ForceIntegralState:
    """The state interface of a law whose only memory is one :class:`DiscreteIntegral` of its
    force error, ``self._integral`` (parallel, hybrid, Seraji–Colbert): ∫Δf [N·s]
    (``force_integral``) and, for the trapezoid, its previous Δf [N]."""

    _integral: DiscreteIntegral

    def state_fields(self) -> tuple[StateField, ...]:
        """∫Δf [N·s] (``force_integral``) and, for the trapezoid, its previous Δf [N]."""
        return self._integral.state_fields("force_integral")

    def state_values(self) -> list:
        return self._integral.state_values()

    def put_state_values(self, values: list) -> None:
        self._integral.put_state_values(values)

    @property
    def force_integral(self) -> np.ndarray:
        """The integral of the (selected) force error as used at the current sample [N·s]."""
        return self._integral.value
