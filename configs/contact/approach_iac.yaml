# Approach and impact: the paper's arm starts 20 mm from the wall (iac, T_s = 1 ms).
extends: [../paper/_iac.yaml, _approach.yaml]
name: approach_iac
simulation: {dt: 0.001}
