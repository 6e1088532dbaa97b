"""Write a new inner controller in ~30 lines and run it on the paper's experiment.

A task-space PD with gravity compensation and force feedforward:
    τ = Jᵀ [K_p (x_t − x) + K_v (ẋ_t − ẋ) + f_e] + g(q)

It follows the force target only through position, so K_p must be far stiffer than the wall
(K_e ≈ 10⁴ N/m): with K_p = 2.5·10⁵ N/m it matches the adaptive controllers' SSE(f_e); at
4·10⁴ N/m the contact chatters (try it).

    python examples/custom_controller.py
"""

from pathlib import Path

import numpy as np

from impedance_lab.config import build_experiment, load_config
from impedance_lab.controllers import Controller
from impedance_lab.metrics import compute_metrics


class TaskPD(Controller):
    """τ = Jᵀ(K_p e + K_v ė + f_e) + g(q): no model of inertia, exact gravity."""

    name = "task_pd"

    def __init__(self, robot, dt, Kp=2.5e5, Kv=1.0e3):
        super().__init__(robot, dt)
        self.Kp, self.Kv = Kp, Kv  # [N/m], [N·s/m]

    def compute(self, sample, target):
        f = self.Kp * (target.x - sample.x) + self.Kv * (target.dx - sample.dx) + sample.force
        return sample.kinematics.jacobian.T @ f + self.robot.gravity_torque(sample.q)


config = Path(__file__).resolve().parents[1] / "configs" / "paper" / "dac_1ms.yaml"
exp = build_experiment(load_config(config))
exp.controller = TaskPD(exp.controller_robot, exp.dt)  # swap the inner loop
m = compute_metrics(exp.run())
print(
    f"{m.controller}: {m.status}, SSE(y) = {m.sse_position:.3e} m², SSE(f_e) = {m.sse_force:.2f} N², "
    f"max |y error| = {m.max_abs_position_error_mm:.3f} mm"
)
assert np.isfinite(m.sse_force)
