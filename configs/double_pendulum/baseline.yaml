# Exact-model inverse dynamics on the double pendulum pressing on its wall (T_s = 1 ms).
extends: _base.yaml
name: double_pendulum_baseline
controller: {kind: baseline, Kp: 900.0, Kv: 60.0}
