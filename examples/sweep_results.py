"""
A sweep read back into pandas
=============================

Run a small sweep on Dask (the paper's DAC and IAC at three sample periods, on one local
worker), then read its results back with :func:`impedance_lab.sweep.load_results`: a
``pyarrow.Table``, and a pandas DataFrame where pandas is installed.

``python examples/sweep_results.py [--out DIR]`` (default ``DIR``: a new
``runs/sweep-example-<time>``).

Every step sits under ``if __name__ == "__main__":``. Dask starts its worker processes by
*spawning* them, and a spawned process imports the main script again: unguarded, each worker
would start the sweep once more. ``run_sweep`` and ``run_tune`` refuse such a script in one
line before anything starts.
"""

import argparse
from pathlib import Path

from matplotlib.figure import Figure

from impedance_lab.outputs import default_out_dir
from impedance_lab.sweep import load_results, run_sweep

if __name__ == "__main__":
    parser = argparse.ArgumentParser(description="a 6-cell sweep, read back")
    parser.add_argument("--out", help="the sweep's folder (default runs/sweep-example-<time>)")
    args = parser.parse_args()
    out = default_out_dir("sweep-example") if args.out is None else Path(args.out)
    out.mkdir(parents=True, exist_ok=True)

# %%
# The sweep file: two shipped configs × three sample periods, each run shortened to 1 s.
if __name__ == "__main__":
    _ = (out / "sweep.in.yaml").write_text(
        "configs: [paper/dac_1ms, paper/iac_1ms]\n"
        "set: [task.duration=1.0]\n"
        "grid:\n"
        "  simulation.dt: [0.001, 0.002, 0.004]\n"
    )
    result = run_sweep(out / "sweep.in.yaml", out / "results", workers=1, progress=False)
    print(f"{result.total} cells, {result.diverged} not ok")

# %%
# Read it back: one row per cell, every metric of metrics.json in its SI unit.
if __name__ == "__main__":
    table = load_results(out / "results")
    print(table.num_rows, "rows;", ", ".join(table.column_names[:8]), "…")
    try:
        frame = table.to_pandas()
    except ImportError:  # pandas is optional
        frame = None
    if frame is not None:
        print(frame[["config", "simulation.dt", "status", "sse_force", "max_abs_force_error"]])

# %%
# The largest force error against T_s, per controller (× = did not finish ok).
if __name__ == "__main__":
    fig = Figure(figsize=(6, 3.5))
    ax = fig.subplots()
    rows = table.to_pylist()
    for config in sorted({r["config"] for r in rows}):
        mine = sorted((r for r in rows if r["config"] == config), key=lambda r: r["simulation.dt"])
        ok = [r for r in mine if r["status"] == "ok"]
        ax.plot(
            [r["simulation.dt"] * 1e3 for r in ok],
            [r["max_abs_force_error"] for r in ok],
            "o-",
            label=config,
        )
        bad = [r for r in mine if r["status"] != "ok"]
        ax.plot([r["simulation.dt"] * 1e3 for r in bad], [0.0] * len(bad), "rx", ms=10)
    ax.set_xlabel("T_s [ms]")
    ax.set_ylabel("max |f_d − f_e| [N]")
    ax.legend()
    ax.grid(True, alpha=0.3)
    fig.tight_layout()
