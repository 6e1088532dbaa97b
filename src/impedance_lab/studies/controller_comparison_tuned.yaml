# The comparative study with tuned gains: every controller at the gains `impedance-lab tune` found
# (configs/zoo/tuned, from the study tuned_comparison, seed 0) on the three tasks of
# controller_comparison at six sample periods:
# - paper: the paper's task (starts on the wall);
# - approach: the arm starts 20 mm from the wall (free-space approach, impact, then the task);
# - payload: the paper's task with 2 kg at the tool that no controller knows.
description: Every tuned controller x task x T_s
configs: [zoo/tuned/dac, zoo/tuned/iac, zoo/tuned/baseline, zoo/tuned/impedance, zoo/tuned/admittance, zoo/tuned/parallel, zoo/tuned/hybrid, zoo/tuned/seraji_colbert]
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
