# The DAC (eqs. 8-14) on the double pendulum pressing on its wall (T_s = 1 ms).
extends: _base.yaml
name: double_pendulum_dac
controller: {kind: dac, K1: [100.0, 100.0], Lambda: 30.0}
