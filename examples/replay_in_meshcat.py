"""Run a paper config, then export its 3-D replay as a self-contained HTML file.

python examples/replay_in_meshcat.py   # writes runs/example-iac/ and iac.html
"""

from pathlib import Path

from impedance_lab.outputs import default_out_dir
from impedance_lab.runner import run_config
from impedance_lab.viz import export_html

CONFIGS = Path(__file__).resolve().parents[1] / "configs" / "paper"
run = run_config(CONFIGS / "iac_2ms.yaml", out_dir=default_out_dir("example-iac"))
print("run written to", run.out_dir)
print("wrote", export_html(run.out_dir, f"{run.out_dir}.html"))
# For a live replay instead: from impedance_lab.viz import replay; replay(run.out_dir, loop=True)
