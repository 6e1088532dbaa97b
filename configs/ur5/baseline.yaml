extends: _base.yaml
name: ur5_table_baseline
controller: {kind: baseline, Kp: 900.0, Kv: 60.0}
