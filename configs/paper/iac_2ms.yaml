# The paper's IAC (eqs. 15-23, gains of Section 5) at T_s = 2 ms.
extends: _iac.yaml
name: iac_2ms
simulation:
  dt: 0.002
