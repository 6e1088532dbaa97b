"""
Run a paper config and change a gain
====================================

Run the paper's IAC at T_s = 1 ms from Python, once with the paper's gains and once with a
stiffer K_D (a scalar: every task axis), print Table 1's numbers, and plot the runs' errors.

``python examples/run_paper_config.py``
"""

from impedance_lab.plotting import plot_comparison
from impedance_lab.runner import run_config

runs = {}
for overrides in ([], ["controller.K_D=3000"]):
    run = run_config("paper/iac_1ms", overrides)  # a shipped config by name
    print(run)  # one line: name, controller, status, steps, key metrics
    runs[" ".join(overrides) or "paper gains"] = run.result

# %%
# Both runs on one figure: the tangent position error [mm] and the force error [N].
import tempfile  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    fig = plot_comparison(runs, f"{tmp}/iac_gains.png")
