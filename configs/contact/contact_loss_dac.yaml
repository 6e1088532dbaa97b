# Contact loss and regain, DAC at T_s = 1 ms (see _contact_loss.yaml).
extends: [../paper/_dac.yaml, _contact_loss.yaml]
name: contact_loss_dac
simulation: {dt: 0.001}
