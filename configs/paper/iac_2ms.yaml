extends: _iac.yaml
name: iac_2ms
simulation:
  dt: 0.002
