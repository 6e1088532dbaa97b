# The IAC (eqs. 15-23) on the double pendulum's 6 base parameters, pressing on its wall.
extends: _base.yaml
name: double_pendulum_iac
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 1.0                          # base parameters here are ~1e-3: adapt slowly
  K_D: [100.0, 100.0]
  lambda1: 30.0
  lambda2: 0.15
