# IAC on the Panda's base parameters (identified from Pinocchio's regressor), 20 % low at start;
# q̇_r = J⁺ᴹ ẋ_r + N q̇_n with the exact q̈_r.
extends: _base.yaml
name: panda_table_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 1.0
  K_D: [1500.0, 1500.0, 1500.0, 5.0, 5.0, 5.0]
  lambda1: 30.0
  lambda2: 0.15
