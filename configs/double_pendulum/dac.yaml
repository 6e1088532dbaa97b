extends: _base.yaml
name: double_pendulum_dac
controller: {kind: dac, K1: [100.0, 100.0], Lambda: 30.0}
