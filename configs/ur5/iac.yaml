# IAC on the UR5's 36 base parameters (identified from Pinocchio's regressor), 20 % low at start.
extends: _base.yaml
name: ur5_table_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 1.0
  K_D: [1500.0, 1500.0, 1500.0, 5.0, 5.0, 5.0]
  lambda1: 30.0
  lambda2: 0.15
