extends: _dac.yaml
name: dac_2ms
simulation:
  dt: 0.002
