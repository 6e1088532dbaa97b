# Exact-model inverse dynamics on the planar 3-link arm (task x, y, theta_z; T_s = 1 ms).
extends: _base.yaml
name: planar3_baseline
controller: {kind: baseline, Kp: 900.0, Kv: 60.0}
