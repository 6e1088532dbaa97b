# example-robot-data's double_pendulum_simple (two joints about x, moving in the y-z plane,
# 0.1 m + 0.2 m links, 0.5 kg in all), hanging and pressing on a soft wall y = 0.2 m while
# sliding up along it. Only YAML: the URDF comes from example-robot-data.
name: double_pendulum
robot:
  stock: double_pendulum_simple
  tool_frame: link3                    # the tip of link 2
  task_axes: [y, z]
  gravity: [0.0, 0.0, -9.81]
initial_state:
  ik:
    position: [0.2, -0.15]
    seed: [2.5, 0.5]                   # hanging branch
environment:
  wall: {point: [0.0, 0.2, 0.0], normal: [0.0, -1.0, 0.0]}
  stiffness: {kind: constant, value: 2000.0}
  damping: 1.0
task:
  duration: 2.0
  position: {kind: cycloidal, start: [0.2, -0.15], goal: [0.2, 0.05]}
  force: {kind: cycloidal, magnitude: 2.0}
impedance:
  M_d: [0.5, 0.5]
  K_d: [50.0, 50.0]
  B_d: critical
simulation:
  dt: 0.001
