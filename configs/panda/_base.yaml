# Franka Panda (example-robot-data), fingers locked: 7 joints for a 6-D task, so a 1-D null
# space. Its flat tool (panda_hand_tcp, pointing down) presses 10 N on a table (plane
# z = 0.4869 m, normal +z) while sliding 0.2 m along y and holding its orientation; the null
# space holds the "ready" posture. Joint limits are the Panda's (simulation.joint_limits: stop).
name: panda_table
robot:
  stock: panda
  tool_frame: panda_hand_tcp
  task_axes: [x, y, z, rx, ry, rz]
  gravity: [0.0, 0.0, -9.81]
  orientation_reference: initial
  locked_joints: {panda_finger_joint1: 0.02, panda_finger_joint2: 0.02}   # [m]
initial_state:
  q: [0.0, -0.7853981633974483, 0.0, -2.356194490192345, 0.0, 1.5707963267948966, 0.7853981633974483]
environment:
  wall: {point: [0.0, 0.0, 0.4869], normal: [0.0, 0.0, 1.0]}   # the table top
  stiffness: {kind: constant, value: 10000.0}
  damping: 5.0
task:
  duration: 3.0
  position:
    kind: cycloidal
    start: [0.3069, 0.0, 0.4869, 0.0, 0.0, 0.0]
    goal: [0.3069, 0.2, 0.4869, 0.0, 0.0, 0.0]
  force: {kind: cycloidal, magnitude: 10.0}
  null_space: {stiffness: 10.0, damping: 2.0}    # [N m/rad], [N m s/rad]; posture: the initial q
impedance:
  M_d: [2.5, 2.5, 2.5, 0.1, 0.1, 0.1]             # [kg] x3, [kg m^2] x3
  K_d: [250.0, 250.0, 250.0, 10.0, 10.0, 10.0]    # [N/m] x3, [N m/rad] x3
  B_d: critical
simulation:
  dt: 0.001
  joint_limits: stop
