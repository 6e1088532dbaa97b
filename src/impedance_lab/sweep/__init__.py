"""Sweeps and robustness maps on Dask's distributed scheduler.

    from impedance_lab.sweep import run_sweep
    result = run_sweep("sample_rate_stability", out="runs/srs", workers=2)

See :mod:`.spec` (the sweep file and its cells), :mod:`.engine` (running on Dask, resumably),
:mod:`.table` (results.parquet / results.csv), :func:`load_results` (a sweep read back as
a pyarrow Table) and :mod:`.plot` (heatmaps and line plots).
"""

from .engine import SweepResult, run_sweep
from .results import load_results
from .spec import Cell, SweepError, SweepSpec, expand_cells, load_sweep

__all__ = [
    "Cell",
    "SweepError",
    "SweepResult",
    "SweepSpec",
    "expand_cells",
    "load_results",
    "load_sweep",
    "run_sweep",
]
