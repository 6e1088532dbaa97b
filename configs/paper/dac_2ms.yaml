# The paper's DAC (eqs. 8-14, gains of Section 5) at T_s = 2 ms.
extends: _dac.yaml
name: dac_2ms
simulation:
  dt: 0.002
