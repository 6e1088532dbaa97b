# Not in the paper: exact-model inverse dynamics tracking the same target, to show what
# adaptation buys (and costs).
extends: _base.yaml
name: baseline_1ms
controller:
  kind: baseline
  Kp: 900.0                              # [1/s^2]: critically damped with Kv, bandwidth 30 rad/s like Lambda
  Kv: 60.0                               # [1/s]
