"""Compare DAC, IAC and the exact-model baseline on one plot.

python examples/compare_controllers.py   # writes compare.png
"""

from pathlib import Path

from impedance_lab.plotting import plot_comparison
from impedance_lab.runner import run_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs" / "paper"
results = {}
for name in ("dac_1ms", "iac_1ms", "baseline_1ms"):
    run = run_config(CONFIGS / f"{name}.yaml")
    results[name] = run.result
    print(
        f"{name:13s} SSE(y) = {run.metrics.sse_position:.3e} m²  SSE(f_e) = {run.metrics.sse_force:.2f} N²"
    )
plot_comparison(results, "compare.png")
print("wrote compare.png")
