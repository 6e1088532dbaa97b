# The DAC (eqs. 8-14) on the UR5 pressing on a table, holding its orientation (T_s = 1 ms).
extends: _base.yaml
name: ur5_table_dac
controller:
  kind: dac
  K1: [2000.0, 2000.0, 2000.0, 5.0, 5.0, 5.0]
  Lambda: 30.0
