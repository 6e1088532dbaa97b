# The paper's IAC (eqs. 15-23, gains of Section 5) at T_s = 1 ms.
extends: _iac.yaml
name: iac_1ms
simulation:
  dt: 0.001
