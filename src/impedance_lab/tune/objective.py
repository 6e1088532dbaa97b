"""A trial's objective values from its scenario rows, or the reason it is infeasible.

Each objective is Σ_m w_m · metric_m per scenario, then the ``max`` or ``mean`` over the
scenarios (every objective is minimized). A trial is infeasible when any scenario does not end
``ok``, when a metric it needs is not finite, when a ``constraints.max`` bound is exceeded or
a ``constraints.min`` bound not reached (e.g. ``stability_margin``, a metric computed on
request).
"""

from __future__ import annotations

import math
from typing import NamedTuple

from .schema import TuneSpec

__all__ = ["Judgement", "judge"]


class Judgement(NamedTuple):
    """What a trial achieved.

    Attributes:
        values: One value per objective (None when infeasible).
        reason: Why it is infeasible ("" when feasible).
    """

    values: tuple[float, ...] | None
    reason: str


def judge(spec: TuneSpec, rows: list[dict]) -> Judgement:
    """The objective values of one trial's rows (one row per scenario, in scenario order)."""
    for row in rows:
        if row.get("status") != "ok":
            t = row.get("t_end")
            when = f" at t = {t:.4f} s" if isinstance(t, float) and math.isfinite(t) else ""
            return Judgement(
                None, f"scenario {row['scenario']}: {row.get('status')}{when}: {row.get('reason')}"
            )
    for name, bound in spec.constraints.max.items():
        for row in rows:
            value = row.get(name)
            if not isinstance(value, (int, float)) or not value <= bound:
                return Judgement(
                    None, f"scenario {row['scenario']}: {name} = {value} exceeds {bound:g}"
                )
    for name, bound in spec.constraints.min.items():
        for row in rows:
            value = row.get(name)
            if not isinstance(value, (int, float)) or not value >= bound:
                return Judgement(
                    None, f"scenario {row['scenario']}: {name} = {value} is below {bound:g}"
                )
    values = []
    for obj in spec.objectives():
        per_scenario = []
        for row in rows:
            total = 0.0
            for name, weight in obj.weights().items():
                value = row.get(name)
                if value is None:  # e.g. a force metric of a free-space run
                    return Judgement(
                        None,
                        f"scenario {row['scenario']}: {name} is not among this run's metrics "
                        "(free space has no force metrics; a deflection only those of the "
                        "task's axes)",
                    )
                if not isinstance(value, (int, float)) or not math.isfinite(value):
                    return Judgement(
                        None, f"scenario {row['scenario']}: {name} is {value} (not finite)"
                    )
                total += weight * float(value)
            per_scenario.append(total)
        values.append(
            max(per_scenario) if obj.aggregate == "max" else sum(per_scenario) / len(per_scenario)
        )
    return Judgement(tuple(values), "")
