extends: _dac.yaml
name: dac_4ms
simulation:
  dt: 0.004
