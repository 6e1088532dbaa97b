# Contact loss and regain, IAC with conditional integration: ∫Δf is held while the measured
# force is below 0.5 N (no contact), so it does not wind up while the wall is away.
extends: contact_loss_iac.yaml
name: contact_loss_iac_antiwindup
controller: {integral_hold_below: 0.5}   # [N]
