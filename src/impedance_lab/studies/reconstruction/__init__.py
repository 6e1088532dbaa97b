"""The reconstruction study: does any unstated choice bring back Table 1's IAC force advantage?

Table 1 gives the IAC an SSE(f_e) 0.81 (1 ms) and 0.82 (2 ms) of the DAC's; with our
reconstruction both controllers give the same. The ``reconstruction_sensitivity*`` sweeps vary
one reconstructed quantity at a time at T_s = 1 and 2 ms, and the discretization rules
crossed with λ₂, λ₁ and Γ; this package pairs their cells into IAC/DAC ratios, applies the
criterion, draws the figure and writes the docs' text (:mod:`.text`). An explanation counts only if, at
**both** rates (:data:`RATES`):

1. the IAC/DAC SSE(f_e) ratio is within ±:data:`RATIO_BAND` of Table 1's
   (45.61/56.11 = 0.813 at 1 ms, 22.71/27.65 = 0.821 at 2 ms);
2. SSE(y) of each controller is within ×:data:`POSITION_FACTOR` of ours with the defaults
   (no force bought with position);
3. SSE(f_e) keeps its 1/T_s scaling: SSE(f_e, 1 ms) / SSE(f_e, 2 ms) within
   :data:`SCALING_RANGE` for each controller (Table 1: 2.03 DAC, 2.01 IAC; ours 2.00).

Cells with sensor noise are repeated over seeds; their ratio is the mean over seeds of the
per-seed ratio (both controllers see the same noise sequence for a given seed), with a 95 %
Student-t confidence interval; the criterion is applied to the mean.

Run everything (resumable, the compiled engine, Dask), print the conclusion table and write the
figure::

    python -m impedance_lab.studies.reconstruction --out runs/recon [--workers 2] \\
        [--figure src/impedance_lab/studies/figures/reconstruction_sensitivity.png --force] \\
        [--docs docs/_study]

The tables ``OUT/conclusion.md`` and ``OUT/all.md`` are rewritten from the results (as a
resumed sweep rewrites its results table); the figure is never overwritten without ``--force``
(a free name beside it is used instead). ``--docs DIR`` rewrites the docs' includes
``reconstruction_*.inc`` there (criterion, size, table, verdict, the fit of F): every number
and verdict that docs/studies.md and docs/reproduction.md give about this study.

Modules: :mod:`.criterion` (the criterion, :class:`RatePair`, :class:`Explanation`),
:mod:`.collect` (cells to explanations), :mod:`.tables` (the conclusion table),
:mod:`.figure`, :mod:`.text`, :mod:`.cli`.
"""

from __future__ import annotations

from .cli import main
from .collect import (
    DEFAULT_STUDY,
    READINGS,
    STUDIES,
    _pair,  # noqa: F401  (tests)
    collect,
    read_study_rows,
    run_studies,
    run_subset,
    swept,
)
from .criterion import (
    CROSS,
    PARAMETERS,
    POSITION_FACTOR,
    RATES,
    RATIO_BAND,
    SCALING_RANGE,
    Explanation,
    RatePair,
    paper_ratio,
)
from .figure import plot
from .tables import TableRow, cell_label, conclusion, markdown_table, parse_table, selector
from .tables import value_text as _value_text  # noqa: F401  (tests)

_swept = swept

__all__ = [
    "CROSS",
    "DEFAULT_STUDY",
    "PARAMETERS",
    "POSITION_FACTOR",
    "RATES",
    "RATIO_BAND",
    "READINGS",
    "SCALING_RANGE",
    "STUDIES",
    "Explanation",
    "RatePair",
    "TableRow",
    "cell_label",
    "collect",
    "conclusion",
    "main",
    "markdown_table",
    "paper_ratio",
    "parse_table",
    "plot",
    "read_study_rows",
    "run_studies",
    "run_subset",
    "selector",
]
