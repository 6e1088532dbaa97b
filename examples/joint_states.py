"""
Joint states and torques
========================

Plot the joint positions, velocities and torques of a run with
:func:`impedance_lab.plotting.plot_joints`: here the UR5 pressing on a table while it slides
(6 joints, a 6-D task), shortened to 1 s.

``python examples/joint_states.py``
"""

from impedance_lab.plotting import plot_joints, plot_run
from impedance_lab.runner import run_config

run = run_config("ur5/iac", ["task.duration=1.0"])
print(run)
print(run.result)  # one line too: controller, status, samples, duration, sizes

# %%
# q [rad], q̇ [rad/s] and the commanded torques τ [N·m], one line per joint.
fig = plot_joints(run.result)

# %%
# The task-space view of the same run: tangent error, force against desired, force error.
import tempfile  # noqa: E402

with tempfile.TemporaryDirectory() as tmp:
    task_fig = plot_run(run.result, f"{tmp}/plot.png")
