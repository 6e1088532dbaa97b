extends: _iac.yaml
name: iac_4ms
simulation:
  dt: 0.004
