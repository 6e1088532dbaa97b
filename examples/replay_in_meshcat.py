"""
Export a 3-D replay
===================

Run a paper config, then export its 3-D replay (meshcat) as a self-contained HTML file that
opens offline, beside the run folder.

``python examples/replay_in_meshcat.py [--out DIR]`` writes ``DIR/`` (the run) and
``DIR.html`` (default ``DIR``: a new ``runs/example-iac-<time>``). For a live replay instead:
``impedance-lab view DIR`` (it plays once a browser opens the printed URL).
"""

import argparse

from impedance_lab.outputs import default_out_dir
from impedance_lab.runner import run_config
from impedance_lab.viz import export_html

parser = argparse.ArgumentParser(description="run paper/iac_2ms and export its replay")
parser.add_argument("--out", help="the run folder to write (default runs/example-iac-<time>)")
args = parser.parse_args()

overrides = ["task.duration=1.0", "task.position.duration=3.0", "task.force.duration=3.0"]
run = run_config("paper/iac_2ms", overrides, out_dir=args.out or default_out_dir("example-iac"))
print(run)
print("wrote", export_html(run.out_dir, f"{run.out_dir}.html"))
