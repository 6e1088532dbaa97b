# Exact-model inverse dynamics on the Jaco2 pressing on a table (6-D task, T_s = 1 ms).
extends: _base.yaml
name: kinova_table_baseline
controller: {kind: baseline, Kp: 900.0, Kv: 60.0}
