extends: _base.yaml
name: ur5_table_dac
controller:
  kind: dac
  K1: [2000.0, 2000.0, 2000.0, 5.0, 5.0, 5.0]
  Lambda: 30.0
