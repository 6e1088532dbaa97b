"""
Export a 3-D replay
===================

Run a paper config, then export its 3-D replay (meshcat) as a self-contained HTML file that
opens offline, beside the run folder. The page shows the run's name, the time and a legend
over the view; the camera frames the whole arm over the run.

``python examples/replay_in_meshcat.py [--out DIR]`` writes ``DIR/`` (the run), ``DIR.html``
(the replay) and ``DIR.png`` (a still of the page at t = 0.8 s, taken by headless Chromium
where it is installed; default ``DIR``: a new ``runs/example-iac-<time>``). For a live replay
instead: ``impedance-lab view DIR`` (it plays once a browser opens the printed URL).
"""

import argparse

from impedance_lab.exceptions import ViewerError
from impedance_lab.outputs import default_out_dir
from impedance_lab.runner import run_config
from impedance_lab.viz import export_html
from impedance_lab.viz.snapshot import screenshot_html

parser = argparse.ArgumentParser(description="run paper/iac_2ms and export its replay")
parser.add_argument("--out", help="the run folder to write (default runs/example-iac-<time>)")
args = parser.parse_args()

overrides = ["task.duration=1.0", "task.position.duration=3.0", "task.force.duration=3.0"]
run = run_config("paper/iac_2ms", overrides, out_dir=args.out or default_out_dir("example-iac"))
print(run)
print("wrote", export_html(run.out_dir, f"{run.out_dir}.html"))

# %%
# A picture of the page: the same export paused at t = 0.8 s (in contact), rendered by
# headless Chromium. Without Chromium the example says so and shows no picture.
still = export_html(run.out_dir, f"{run.out_dir}-still.html", at=0.8, autoplay=False)
try:
    png = screenshot_html(still, f"{run.out_dir}.png")
except ViewerError as exc:
    print(f"no picture of the page: {exc}")
else:
    import matplotlib.image
    from matplotlib.figure import Figure

    picture = Figure(figsize=(9, 7))
    ax = picture.add_axes((0, 0, 1, 1))
    ax.imshow(matplotlib.image.imread(png))
    ax.set_axis_off()
    print("wrote", png)
