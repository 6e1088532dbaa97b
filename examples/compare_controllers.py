"""
Compare controllers on one plot
===============================

The paper's DAC and IAC, the exact-model baseline and two classics on the paper's task,
their errors on one figure.

``python examples/compare_controllers.py [--out DIR]`` writes ``DIR/compare.png`` (default
``DIR``: a new ``runs/compare-<time>`` folder, so a rerun never refuses).
"""

import argparse

from impedance_lab.outputs import default_out_dir
from impedance_lab.plotting import plot_comparison
from impedance_lab.runner import run_config

parser = argparse.ArgumentParser(description="DAC, IAC, baseline, hybrid, admittance")
parser.add_argument("--out", help="folder to create for compare.png (default runs/compare-<time>)")
args = parser.parse_args()

# The first 1.5 s of the paper's 3 s task (the profiles keep their 3 s duration).
FIRST_HALF = ["task.duration=1.5", "task.position.duration=3.0", "task.force.duration=3.0"]
results = {}
for name in (
    "paper/dac_1ms",
    "paper/iac_1ms",
    "paper/baseline_1ms",
    "zoo/hybrid",
    "zoo/admittance",
):
    run = run_config(name, FIRST_HALF)  # shipped configs by name, from any folder
    results[name] = run.result
    m = run.metrics
    print(f"{name:20s} SSE(y) = {m.sse_position:.3e} m²  SSE(f_e) = {m.sse_force:.2f} N²")

# %%
# One figure, written into a new folder (or the one given), never over an earlier one.
from pathlib import Path  # noqa: E402

out = default_out_dir("compare") if args.out is None else Path(args.out)
out.mkdir(parents=True, exist_ok=True)
if (out / "compare.png").exists():
    raise SystemExit(
        f"{out / 'compare.png'} exists: give another --out (outputs are never overwritten)"
    )
fig = plot_comparison(results, out / "compare.png")
print(f"wrote {out / 'compare.png'}")
