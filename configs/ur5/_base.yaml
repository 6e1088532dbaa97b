# UR5 (example-robot-data) pressing down on a table (plane z = 0.3 m, normal +z) with 20 N
# while its tool slides 0.3 m along y and holds its orientation (pointing down).
# Task: all six tool coordinates; rotations are the rotation vector from the initial
# orientation (orientation errors are geodesic).
name: ur5_table
robot:
  stock: ur5
  tool_frame: tool0
  task_axes: [x, y, z, rx, ry, rz]
  gravity: [0.0, 0.0, -9.81]
  orientation_reference: initial       # rotational coordinates are 0 at the IK seed's orientation
initial_state:
  ik:
    position: [0.5, -0.1, 0.3, 0.0, 0.0, 0.0]
    seed: [0.0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0.0]   # tool pointing down
environment:
  wall: {point: [0.0, 0.0, 0.3], normal: [0.0, 0.0, 1.0]}   # the table top
  stiffness: {kind: constant, value: 10000.0}
  damping: 5.0
task:
  duration: 3.0
  position:
    kind: cycloidal
    start: [0.5, -0.1, 0.3, 0.0, 0.0, 0.0]
    goal: [0.5, 0.2, 0.3, 0.0, 0.0, 0.0]
  force: {kind: cycloidal, magnitude: 20.0}
impedance:
  M_d: [2.5, 2.5, 2.5, 0.1, 0.1, 0.1]             # [kg] x3, [kg m^2] x3
  K_d: [250.0, 250.0, 250.0, 10.0, 10.0, 10.0]    # [N/m] x3, [N m/rad] x3
  B_d: critical
simulation:
  dt: 0.001
