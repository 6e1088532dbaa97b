# IAC on the base parameters identified from Pinocchio's regressor, starting 20 % low.
extends: _base.yaml
name: planar3_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 0.01
  K_D: [1000.0, 1000.0, 6.0]
  lambda1: 30.0
  lambda2: 0.15
