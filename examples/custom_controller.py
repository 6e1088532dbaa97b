"""
A new controller in one file
============================

A new inner controller in one file, chosen from YAML: ``custom_controller.yaml`` beside it
says ``kind: ./custom_controller.py:TaskPD``. A task-space PD with gravity compensation and
force feedforward:

    τ = Jᵀ [K_p (x_t − x) + K_v (ẋ_t − ẋ) + f_e] + g(q)

It follows the force target only through position, so K_p must be far stiffer than the wall
(K_e ≈ 10⁴ N/m): with K_p = 2.5·10⁵ N/m it matches the adaptive controllers' SSE(f_e); at
4·10⁴ N/m the contact chatters (try it with ``--set controller.Kp=4e4``).

``impedance-lab run examples/custom_controller.yaml`` or ``python examples/custom_controller.py``
(the same from Python). A custom controller runs on the compiled engine: its Python
``compute`` is hosted in the compiled loop (see "Adding a plug-in").
"""

import tempfile
from pathlib import Path

from pydantic import Field

from impedance_lab.controllers import Controller
from impedance_lab.plugins import PluginConfig


class TaskPDConfig(PluginConfig):
    """Gains of the task-space PD."""

    Kp: float = Field(2.5e5, gt=0, description="position gain [N/m]")
    Kv: float = Field(1.0e3, gt=0, description="velocity gain [N·s/m]")


class TaskPD(Controller):
    """τ = Jᵀ(K_p e + K_v ė + f_e) + g(q): no model of inertia, exact gravity."""

    name = "task_pd"
    Config = TaskPDConfig  # the default from_config calls TaskPD(robot, dt, Kp=…, Kv=…)

    def __init__(self, robot, dt, Kp=2.5e5, Kv=1.0e3):
        super().__init__(robot, dt)
        self.Kp, self.Kv = Kp, Kv  # [N/m], [N·s/m]

    def compute(self, sample, target):
        f = self.Kp * (target.x - sample.x) + self.Kv * (target.dx - sample.dx) + sample.force
        return sample.kinematics.jacobian.T @ f + self.robot.gravity_torque(sample.q)


if __name__ == "__main__":
    from impedance_lab.plotting import plot_run
    from impedance_lab.runner import run_config

    here = Path(__file__).resolve().parent if "__file__" in globals() else Path.cwd()
    run = run_config(here / "custom_controller.yaml")
    print(run)
    print(f"engine: {run.result.meta.get('engine', '?')}")
    with tempfile.TemporaryDirectory() as tmp:
        fig = plot_run(run.result, Path(tmp) / "task_pd.png")
