# The paper's robustness claim ("the IAC is more robust to T_s") as a map: every controller at
# 13 sample periods from 0.5 to 6 ms, on the paper's wall (eq. 24) scaled by 0.5, 1, 2 and 4.
description: Largest stable T_s of DAC, IAC and the exact-model baseline vs wall stiffness
configs: [paper/dac_1ms, paper/iac_1ms, paper/baseline_1ms]
grid:
  simulation.dt: [0.0005, 0.0006, 0.00075, 0.001, 0.0012, 0.0015, 0.002, 0.0024, 0.0025, 0.003, 0.004, 0.005, 0.006]
  environment.stiffness.scale: [0.5, 1, 2, 4]
