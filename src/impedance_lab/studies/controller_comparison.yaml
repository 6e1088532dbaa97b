# The comparative study, widened: every controller (the paper's DAC and IAC, the exact-model
# baseline and the five classics of configs/zoo) on three tasks at six sample periods:
# - paper: the paper's task (starts on the wall);
# - approach: the arm starts 20 mm from the wall (free-space approach, impact, then the task);
# - payload: the paper's task with 2 kg at the tool that no controller knows.
description: Every controller x task x T_s
configs: [paper/dac_1ms, paper/iac_1ms, paper/baseline_1ms, zoo/impedance, zoo/admittance, zoo/parallel, zoo/hybrid, zoo/seraji_colbert]
zip:
  description: [paper, approach, payload]
  initial_state:
  - {q: [-1.5707963267948966, 1.5707963267948966], dq: [0.0, 0.0]}
  - {ik: {position: [0.412, -0.432], elbow: 1}, on_wall: false}
  - {q: [-1.5707963267948966, 1.5707963267948966], dq: [0.0, 0.0]}
  task.position.start: [[0.432, -0.432], [0.412, -0.432], [0.432, -0.432]]
  task.position.goal: [[0.432, 0.432], [0.412, 0.432], [0.432, 0.432]]
  robot.payload: [null, null, {mass: 2.0, offset: [0.0, 0.0, 0.0]}]
grid:
  simulation.dt: [0.001, 0.002, 0.003, 0.004, 0.005, 0.006]
