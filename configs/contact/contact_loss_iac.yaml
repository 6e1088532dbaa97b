# Contact loss and regain, IAC at T_s = 1 ms, the paper's pure force integral (it winds up
# while f_e = 0; contact_loss_iac_antiwindup.yaml shows the remedy).
extends: [../paper/_iac.yaml, _contact_loss.yaml]
name: contact_loss_iac
simulation: {dt: 0.001}
