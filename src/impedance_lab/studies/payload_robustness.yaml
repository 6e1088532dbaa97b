# An unknown payload at the tool (the plant carries it, the controllers believe the bare arm),
# 0 to 5 kg, on the paper's task at T_s = 1 ms with the paper's gains.
description: Max position and force errors vs an unknown payload
configs: [paper/dac_1ms, paper/iac_1ms, paper/baseline_1ms]
grid:
  robot.payload.mass: [0.0, 0.5, 1.0, 1.5, 2.0, 2.5, 3.0, 3.5, 4.0, 4.5, 5.0]
