# A UR5 (example-robot-data) holding its pose in free space while a sinusoidal push acts at its
# tool: the impedance benchmark of a task-space controller under an external disturbance.
# The push (world x, -49.03325 N = -5 kgf amplitude, 0.477465 Hz = 3 rad/s, from t = 0.01 s)
# acts on the plant only: the force sensor reads zero, the controller feels it only through
# the motion it causes. metrics.json reports the deflection |x_d - x| per task axis.
name: push_ur5
robot:
  stock: ur5
  tool_frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
  gravity: [0.0, 0.0, -9.81]
  orientation_reference: initial
initial_state:
  ik:
    position: [0.5, -0.1, 0.3, 0.0, 0.0, 0.0]
    seed: [0.0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0.0]   # tool pointing down
environment:
  wall: null                               # free space: no contact, S = 0
  disturbances:
    - kind: wrench
      frame: tool0                         # at the tool frame's origin
      force: {kind: sine, amplitude: [-49.03325, 0.0, 0.0], frequency: 0.477465, phase: 0.0, start: 0.01}   # [N], world axes
      torque: {kind: constant, value: [0.0, 0.0, 0.0]}                                                   # [N m]
task:
  duration: 10.0
  position:
    kind: constant                         # hold the pose
    position: [0.5, -0.1, 0.3, 0.0, 0.0, 0.0]
impedance:                                 # the outer loop's target (eqs. 4-7, S = 0)
  M_d: [2.5, 2.5, 2.5, 0.1, 0.1, 0.1]
  K_d: [250.0, 250.0, 250.0, 10.0, 10.0, 10.0]
  B_d: critical
simulation:
  dt: 0.001
