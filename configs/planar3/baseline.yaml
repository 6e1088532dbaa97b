extends: _base.yaml
name: planar3_baseline
controller: {kind: baseline, Kp: 900.0, Kv: 60.0}
