"""
Joint states and torques
========================

Plot the joint positions, velocities and torques of a run with
:func:`impedance_lab.plotting.plot_joints`: here the UR5 pressing on a table while it slides
(6 joints, a 6-D task), its first second.

``python examples/joint_states.py``
"""

from impedance_lab.plotting import plot_joints, plot_run
from impedance_lab.runner import run_config

first_second = ["task.duration=1.0", "task.position.duration=3.0", "task.force.duration=3.0"]
run = run_config("ur5/iac", first_second)  # the first second of the 3 s task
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
