"""The typed results of the stability analysis (:mod:`.stability`): a mode, a frozen-time
linearization, a growth window and the report of one run, each a frozen dataclass with the
unit of every field, and their plain-JSON forms."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..exceptions import ImpedanceLabError

__all__ = [
    "GROUPS",
    "NEUTRAL_RATE",
    "RELATIVE_STEP",
    "FrozenPoint",
    "GrowthWindow",
    "Mode",
    "StabilityError",
    "StabilityReport",
]


class StabilityError(ImpedanceLabError):
    """A stability analysis that cannot be done as asked (a time outside the run, a bad list
    of periods, a config without the state the analysis needs): one line, exit 2."""


#: The state groups of the period map (``PeriodMap.groups`` takes each entry's from these).
GROUPS = ("plant", "outer_loop", "adaptation", "integrals", "filters", "delays")

#: ν [1/s]: an eigenvalue with |λ − 1| ≤ ν T_s is neutral (see the module's docstring).
NEUTRAL_RATE = 0.01

#: ε^(1/3): the relative step of the central differences (see the module's docstring).
RELATIVE_STEP = float(np.finfo(float).eps) ** (1.0 / 3.0)


@dataclass(frozen=True)
class Mode:
    """One eigenvalue of a frozen-time Jacobian and what it means.

    Attributes:
        eigenvalue: λ, a complex number [-] (per period).
        modulus: |λ| [-]; above 1 the mode grows.
        frequency_hz: |Im log λ| / (2π T_s) [Hz]; 1 / (2 T_s) for a real negative λ.
        damping_ratio: ζ = −Re s / |s| of s = log λ / T_s [-]; negative when it grows, NaN for
            λ = 1 exactly.
        growth_per_second: Re s = log |λ| / T_s [1/s].
        participation: State group -> its share of the mode (participation factors, sum 1) [-].
        states: The entries with the largest participation, at most five, largest first.
    """

    eigenvalue: complex
    modulus: float
    frequency_hz: float
    damping_ratio: float
    growth_per_second: float
    participation: dict[str, float]
    states: tuple[str, ...]

    def as_dict(self) -> dict:
        """Plain JSON (the eigenvalue as [re, im]; NaN as None)."""
        return {
            "eigenvalue": [self.eigenvalue.real, self.eigenvalue.imag],
            "modulus": self.modulus,
            "frequency_hz": self.frequency_hz,
            "damping_ratio": _finite(self.damping_ratio),
            "growth_per_second": _finite(self.growth_per_second),
            "participation": dict(self.participation),
            "states": list(self.states),
        }


@dataclass(frozen=True)
class FrozenPoint:
    """The frozen-time linearization at one analysed time.

    Attributes:
        time: t_k, the start of the period [s].
        rho: Spectral radius max |λ| over the modes that are not neutral [-].
        eigenvalues: Every λ of J(t_k), complex, largest modulus first, (n,) [-].
        dominant: The mode of largest modulus that is not neutral.
        in_contact: The tool is in contact at t_k.
        near_change: Contact changes within one period of t_k.
        jacobian: J(t_k), (n, n) [-] (mixed units: ∂z'_i/∂z_j).
        neutral: How many eigenvalues are neutral (|λ − 1| ≤ ν T_s), left out of ρ [-].
    """

    time: float
    rho: float
    eigenvalues: np.ndarray
    dominant: Mode
    in_contact: bool
    near_change: bool
    jacobian: np.ndarray = field(repr=False)
    neutral: int = 0

    @property
    def marked(self) -> bool:
        """Linearized in its own contact mode: out of contact or near a contact change."""
        return (not self.in_contact) or self.near_change


@dataclass(frozen=True)
class GrowthWindow:
    """The finite-time growth rate over W consecutive periods.

    Attributes:
        start: Time of the window's first period [s].
        periods: W, the periods in the window [-].
        rate: log ρ(Π) / (W T_s) of the product Π of the W Jacobians [1/s] (neutral
            eigenvalues left out); below :data:`NEUTRAL_RATE` is stable.
        factor_per_period: exp(rate · T_s) [-], comparable with ρ.
        marked: Some period of the window is out of contact or near a contact change.
    """

    start: float
    periods: int
    rate: float
    factor_per_period: float
    marked: bool


@dataclass(frozen=True)
class StabilityReport:
    """The analysis of one run.

    Attributes:
        dt: T_s [s].
        engine: The engine whose period map was linearized (``python`` or ``compiled``).
        names: The state entries, (n,).
        groups: Each entry's group, (n,).
        points: One frozen linearization per analysed time, in time order.
        windows: The growth windows (one per analysed time, when asked for).
        steps: The central-difference steps h_i, (n,) [units of each entry].
        unreached: Asked times the run did not reach (it stopped, diverged, first) [s].
    """

    dt: float
    engine: str
    names: tuple[str, ...]
    groups: tuple[str, ...]
    points: tuple[FrozenPoint, ...]
    windows: tuple[GrowthWindow, ...]
    steps: np.ndarray = field(repr=False)
    unreached: tuple[float, ...] = ()

    @property
    def worst(self) -> FrozenPoint:
        """The analysed time of largest ρ."""
        return max(self.points, key=lambda p: p.rho)

    @property
    def max_rho(self) -> float:
        """max ρ over the analysed times [-]."""
        return self.worst.rho

    @property
    def margin(self) -> float:
        """The stability margin 1 − max ρ [-]: positive when every frozen mode decays."""
        return 1.0 - self.max_rho

    @property
    def max_growth_rate(self) -> float:
        """Largest finite-time growth rate over the windows [1/s] (NaN without windows)."""
        return max((w.rate for w in self.windows), default=float("nan"))

    def as_dict(self) -> dict:
        """stability.json's analysis part (plain JSON; NaN as None)."""
        worst = self.worst
        return {
            "dt": self.dt,
            "engine": self.engine,
            "size": len(self.names),
            "names": list(self.names),
            "groups": list(self.groups),
            "neutral_rule": (
                f"|lambda - 1| <= {NEUTRAL_RATE:g} 1/s * T_s: neutral (an integrator's "
                "direction), left out of rho and the margin"
            ),
            "step_rule": (
                f"central differences, h_i = eps^(1/3) * max(|z_i|, s_i) = "
                f"{RELATIVE_STEP:.3g} * max(|z_i|, s_i), s_i the largest |z_i| over the "
                "analysed states (1 when below 1e-9 throughout: zero up to rounding)"
            ),
            "steps": self.steps.tolist(),
            "stability_margin": self.margin,
            "max_rho": self.max_rho,
            "worst_time": worst.time,
            "worst_marked": worst.marked,
            "max_growth_rate": _finite(self.max_growth_rate),
            "unreached": list(self.unreached),
            "times": [
                {
                    "time": p.time,
                    "rho": p.rho,
                    "in_contact": p.in_contact,
                    "near_change": p.near_change,
                    "marked": p.marked,
                    "neutral": p.neutral,
                    "dominant": p.dominant.as_dict(),
                }
                for p in self.points
            ],
            "worst_eigenvalues": [[complex(v).real, complex(v).imag] for v in worst.eigenvalues],
            "windows": [
                {
                    "start": w.start,
                    "periods": w.periods,
                    "rate": w.rate,
                    "factor_per_period": w.factor_per_period,
                    "marked": w.marked,
                }
                for w in self.windows
            ],
        }


def _finite(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None
