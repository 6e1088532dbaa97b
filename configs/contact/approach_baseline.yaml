# Approach and impact: the paper's arm starts 20 mm from the wall (baseline, T_s = 1 ms).
extends: [../paper/baseline_1ms.yaml, _approach.yaml]
name: approach_baseline
simulation: {dt: 0.001}
