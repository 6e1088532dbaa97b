"""Run one paper config from Python, change a gain, and print the Table 1 numbers.

python examples/run_paper_config.py
"""

from pathlib import Path

from impedance_lab.runner import run_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs" / "paper"

for overrides in ([], ["controller.K_D=[3000, 3000]"]):
    run = run_config(CONFIGS / "iac_1ms.yaml", overrides)
    m = run.metrics
    print(
        f"IAC {overrides or '(paper gains)'}: SSE(y) = {m.sse_position:.3e} m², "
        f"SSE(f_e) = {m.sse_force:.2f} N², max |y error| = {m.max_abs_position_error_mm:.3f} mm"
    )
