"""Reading a finished sweep back: ``load_results(DIR)`` returns its results table."""

from __future__ import annotations

from pathlib import Path
from typing import Any

from ..exceptions import ImpedanceLabError

__all__ = ["load_results"]


def load_results(sweep_dir: str | Path) -> Any:
    """The results of a sweep folder as a ``pyarrow.Table`` (one row per cell).

    The columns are those of ``results.parquet`` (see :mod:`impedance_lab.sweep.table`):
    ``config``, each swept key verbatim, ``repeat``, ``status``, ``reason``, ``t_end``, every
    metric of ``metrics.json`` in its SI unit, ``wall_s`` [s] and ``worker``. Where pandas is
    installed, ``load_results(DIR).to_pandas()`` gives a DataFrame.

    Args:
        sweep_dir: A folder written by ``impedance-lab sweep`` (or ``run_sweep``).

    Raises:
        ImpedanceLabError: The folder does not exist or holds no ``results.parquet``.
    """
    import pyarrow.parquet as pq

    folder = Path(sweep_dir)
    path = folder / "results.parquet"
    if not folder.is_dir():
        raise ImpedanceLabError(f"{folder} is not a folder (give a folder written by 'sweep')")
    if not path.is_file():
        raise ImpedanceLabError(
            f"{folder} is not a finished sweep folder: missing results.parquet "
            "(write one with 'impedance-lab sweep SWEEP --out DIR')"
        )
    return pq.read_table(path)
