# The paper's experiment at T_s = 1 ms with the one-file controller of custom_controller.py.
# `kind` names the class by file (relative to this YAML) or by import path (my_pkg.mod:Class).
extends: paper/_base   # a shipped config by name, from any folder
name: task_pd_1ms
controller:
  kind: ./custom_controller.py:TaskPD
  Kp: 250000.0   # [N/m]
  Kv: 1000.0     # [N s/m]
