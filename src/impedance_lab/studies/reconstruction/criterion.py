"""The criterion of the reconstruction study and the candidates it judges (see the package)."""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

from ...paper import TABLE1
from ..reconstruction_choices import axes as reconstruction_axes

__all__ = [
    "CROSS",
    "PARAMETERS",
    "POSITION_FACTOR",
    "RATES",
    "RATIO_BAND",
    "SCALING_RANGE",
    "Explanation",
    "RatePair",
    "paper_ratio",
]

#: The two sample periods of Table 1 [s].
RATES = (0.001, 0.002)
#: Half-width of the accepted band around Table 1's IAC/DAC SSE(f_e) ratio [-].
RATIO_BAND = 0.05
#: SSE(y) of each controller must stay within this factor of ours with the defaults [-].
POSITION_FACTOR = 1.3
#: Accepted SSE(f_e, 1 ms) / SSE(f_e, 2 ms) for each controller (1/T_s scaling: 2) [-].
SCALING_RANGE = (1.8, 2.2)
#: Swept key -> (label, unit): the axes of the table of reconstruction choices
#: (:data:`..reconstruction_choices.CHOICES`), which lists every choice and every axis.
PARAMETERS: dict[str, tuple[str, str]] = reconstruction_axes()
#: Joins the keys of a crossed explanation (``controller.integral_rule×controller.lambda2``).
CROSS = "×"


def paper_ratio(dt: float) -> float:
    """Table 1's IAC/DAC SSE(f_e) at T_s = ``dt`` [s] (0.813 at 1 ms, 0.821 at 2 ms) [-]."""
    return TABLE1[("iac", dt)]["sse_force"] / TABLE1[("dac", dt)]["sse_force"]


@dataclass(frozen=True)
class RatePair:
    """Both controllers at one sample period, for one explanation.

    Attributes:
        dt: T_s [s].
        ok: Every cell (both controllers, every seed) finished without diverging.
        ratio: IAC/DAC SSE(f_e), mean over seeds [-] (NaN if not ok).
        ci: Half-width of the ratio's 95 % confidence interval [-] (0 for one seed).
        seeds: Number of seeds averaged.
        sse_force: (DAC, IAC) SSE(f_e), mean over seeds [N²].
        sse_position: (DAC, IAC) SSE(y), mean over seeds [m²].
        reason: Why a cell did not finish (empty when ok).
    """

    dt: float
    ok: bool
    ratio: float
    ci: float
    seeds: int
    sse_force: tuple[float, float]
    sse_position: tuple[float, float]
    reason: str = ""


@dataclass(frozen=True)
class Explanation:
    """One candidate: one swept parameter at one value, at both rates.

    Attributes:
        parameter: The swept key (``"default"`` for ours; ``"noise_density"`` pairs σ at
            1 ms with σ/√2 at 2 ms; ``"lambda2_reading"`` a reading of λ₂'s unit); the keys
            of a crossed explanation joined by :data:`CROSS`, in the table's order.
        value: The swept value (at 1 ms), as in the sweep file (crossed: one per key, a list).
        x: Its plotted abscissa (a number, or a label for a categorical value).
        rates: One :class:`RatePair` per entry of :data:`RATES`.
        values: Per rate, the swept value that rate's cells use.
    """

    parameter: str
    value: Any
    x: float | str
    rates: tuple[RatePair, ...]
    values: tuple[Any, ...]

    def scaling(self, which: int) -> float:
        """SSE(f_e, 1 ms) / SSE(f_e, 2 ms) of the DAC (``which`` 0) or the IAC (1) [-]."""
        a, b = self.rates
        return a.sse_force[which] / b.sse_force[which]

    def failures(self, defaults: Explanation) -> list[str]:
        """The criteria this explanation misses (empty: it passes), each with its numbers."""
        out = []
        for pair in self.rates:
            if not pair.ok:
                out.append(f"{pair.dt * 1e3:g} ms: {pair.reason or 'did not finish'}")
        if out:
            return out
        for pair, ref in zip(self.rates, defaults.rates, strict=True):
            ms = f"{pair.dt * 1e3:g} ms"
            target = paper_ratio(pair.dt)
            if abs(pair.ratio - target) > RATIO_BAND:
                out.append(
                    f"ratio {pair.ratio:.3f} at {ms} (paper {target:.3f}, off by "
                    f"{abs(pair.ratio - target):.3f})"
                )
            for i, name in enumerate(("DAC", "IAC")):
                f = pair.sse_position[i] / ref.sse_position[i]
                if not 1.0 / POSITION_FACTOR <= f <= POSITION_FACTOR:
                    out.append(f"{name} SSE(y) ×{f:.2f} at {ms}")
        for i, name in enumerate(("DAC", "IAC")):
            s = self.scaling(i)
            if not SCALING_RANGE[0] <= s <= SCALING_RANGE[1]:
                out.append(f"{name} SSE(f_e) 1 ms/2 ms = {s:.2f}")
        return out

    def passes_at(self, j: int, defaults: Explanation) -> bool:
        """Whether the ratio and both SSE(y) meet the criterion at ``RATES[j]`` alone."""
        pair, ref = self.rates[j], defaults.rates[j]
        if not pair.ok or abs(pair.ratio - paper_ratio(pair.dt)) > RATIO_BAND:
            return False
        return all(
            1.0 / POSITION_FACTOR <= pair.sse_position[i] / ref.sse_position[i] <= POSITION_FACTOR
            for i in range(2)
        )

    def miss(self) -> float:
        """The larger distance of the two ratios from Table 1's [-] (inf if a cell failed)."""
        if not all(p.ok for p in self.rates):
            return math.inf
        return max(abs(p.ratio - paper_ratio(p.dt)) for p in self.rates)
