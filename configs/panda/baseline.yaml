# Exact-model inverse dynamics with the dynamically consistent null-space projector (Khatib).
extends: _base.yaml
name: panda_table_baseline
controller: {kind: baseline}
