# Passivity-based adaptive controller (eqs. 15-23), gains of Section 5.
extends: _base.yaml
controller:
  kind: iac
  parameters: paper                      # Spong's 5-parameter set (reconstruction of the order)
  K_D: [1500.0, 1500.0]
  gamma: [0.02, 0.02, 0.02, 0.002, 0.002]
  p0: [3.0, 1.6, 0.4, 70.0, 12.0]
  lambda1: 30.0
  lambda2: 0.15
