"""Compare the paper's DAC and IAC, the exact-model baseline and two classics on one plot.

python examples/compare_controllers.py   # writes compare.png (refuses to overwrite it)
"""

from pathlib import Path

from impedance_lab.plotting import plot_comparison
from impedance_lab.runner import run_config

out = Path("compare.png")
if out.exists():
    raise SystemExit(f"{out} exists: move it away first (outputs are never overwritten)")
results = {}
for name in (
    "paper/dac_1ms",
    "paper/iac_1ms",
    "paper/baseline_1ms",
    "zoo/hybrid",
    "zoo/admittance",
):
    run = run_config(name)  # shipped configs by name, from any folder
    results[name] = run.result
    m = run.metrics
    print(f"{name:20s} SSE(y) = {m.sse_position:.3e} m²  SSE(f_e) = {m.sse_force:.2f} N²")
plot_comparison(results, out)
print(f"wrote {out}")
