extends: _iac.yaml
name: iac_1ms
simulation:
  dt: 0.001
