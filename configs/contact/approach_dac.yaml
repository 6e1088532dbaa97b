# Approach and impact: the paper's arm starts 20 mm from the wall (dac, T_s = 1 ms).
extends: [../paper/_dac.yaml, _approach.yaml]
name: approach_dac
simulation: {dt: 0.001}
