"""
The paper's reproduction
========================

``impedance-lab reproduce`` from Python: the six paper runs, Table 1 beside the paper's
numbers, and Figure 4 (T_s = 2 ms).

``python examples/reproduce_paper.py [--out DIR]`` (default ``DIR``: a new
``runs/reproduce-<time>``).
"""

import argparse

from impedance_lab.plotting import plot_figure4
from impedance_lab.runner import format_table1, reproduce, run_config

parser = argparse.ArgumentParser(description="Table 1 and Figure 4")
parser.add_argument("--out", help="folder to write (default runs/reproduce-<time>)")
args = parser.parse_args()

dest, rows = reproduce(args.out)
print(format_table1(rows))

# %%
# Figure 4: a) DAC and b) IAC position and force errors at T_s = 2 ms.
dac, iac = run_config("paper/dac_2ms").result, run_config("paper/iac_2ms").result
fig = plot_figure4(dac, iac, dest / "figure4-again.png")
