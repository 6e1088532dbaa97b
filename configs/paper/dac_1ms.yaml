extends: _dac.yaml
name: dac_1ms
simulation:
  dt: 0.001
