# Direct adaptive controller (eqs. 8-14), gains of Section 5.
extends: _base.yaml
controller:
  kind: dac
  K1: [3500.0, 3500.0]
  Lambda: 30.0
  alpha0: 0.001                          # alpha_i0, i = 1..4 (paper)
  alpha1: 0.0                            # alpha_i1 (reconstruction: not stated)
  beta: 1.0                              # beta_i (paper)
