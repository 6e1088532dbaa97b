"""Analyses of a config's loop beyond one run: its stability (:mod:`.stability`, the numeric
core; :mod:`.runs`, a config's analysis; :mod:`.cli`, ``impedance-lab stability``).

Nothing here imports matplotlib or optuna at import time (the figures are drawn by
:mod:`.plots`, imported only when the command writes them).
"""

from .stability import (
    GROUPS,
    FrozenPoint,
    GrowthWindow,
    Mode,
    PeriodVerdict,
    StabilityError,
    StabilityReport,
    StablePeriod,
    analyse,
    growth_rate,
    jacobian,
    largest_stable_period,
    mode_of,
    participation,
    step_sizes,
)

__all__ = [
    "GROUPS",
    "FrozenPoint",
    "GrowthWindow",
    "Mode",
    "PeriodVerdict",
    "StabilityError",
    "StabilityReport",
    "StablePeriod",
    "analyse",
    "growth_rate",
    "jacobian",
    "largest_stable_period",
    "mode_of",
    "participation",
    "step_sizes",
]
