"""A joint-space PD on a constant target, a test-local controller plug-in (by file).

    τ = K_p (x_d − q) − K_d q̇

with q [m] the slider's joint coordinate, x_d [m] a constant target, K_p [N/m], K_d [N·s/m];
τ [N] is computed from the sampled state and held over T_s by the loop (zero-order hold). It
reads neither the outer loop's target nor the force, and keeps no memory: it declares an empty
state (``state_fields() == ()``), so the period map has no controller entries.
"""

from pydantic import Field

from impedance_lab.controllers import Controller
from impedance_lab.plugins import PluginConfig


class SliderPDConfig(PluginConfig):
    """Gains and target of the PD."""

    Kp: float = Field(gt=0, description="position gain [N/m]")
    Kd: float = Field(ge=0, description="velocity gain [N·s/m]")
    x_d: float = Field(description="constant target [m]")


class SliderPD(Controller):
    """τ = K_p (x_d − q) − K_d q̇ [N], stateless."""

    name = "slider_pd"
    Config = SliderPDConfig

    def __init__(self, robot, dt, Kp, Kd, x_d):
        super().__init__(robot, dt)
        self.Kp, self.Kd, self.x_d = float(Kp), float(Kd), float(x_d)

    def compute(self, sample, target):
        return self.Kp * (self.x_d - sample.q) - self.Kd * sample.dq

    def state_fields(self):
        return ()

    def state_values(self):
        return []

    def put_state_values(self, values):
        pass
