# Kinova Jaco2 (example-robot-data's `kinova`, the 6-joint j2s6s200) pressing down on a table
# (plane z = 0.1 m, normal +z) with 10 N while its tool slides 0.3 m along x and holds its
# orientation (pointing down). Joints 1, 4 and 6 are continuous: Pinocchio stores each as
# (cos θ, sin θ) (nq = 9, nv = 6); this file, trajectory.csv and the plots use the angle θ.
# Task: all six tool coordinates; rotations are the rotation vector from "pointing down".
name: kinova_table
robot:
  stock: kinova
  tool_frame: j2s6s200_end_effector
  task_axes: [x, y, z, rx, ry, rz]
  gravity: [0.0, 0.0, -9.81]
  # Rotational coordinates are 0 with the tool's z axis along world -z (roll pi about x):
  # the tool points down at the table.
  orientation_reference: [3.141592653589793, 0.0, 0.0]
initial_state:
  ik:
    # The start on the table, 0.45 m in front of the base (-y) and well inside the reach
    # (about 0.9 m): along the slide the smallest singular value of J stays 0.18-0.21 m/rad
    # (condition number 8.5-10), and joints 2, 3, 5 stay far from their URDF limits
    # (theta_2 = 4.38-4.44 in [0.82, 5.46], theta_3 = 1.28-1.72 in [0.33, 5.95],
    # theta_5 = 1.36-1.57 in [0.52, 5.76] rad).
    position: [0.0, -0.45, 0.1, 0.0, 0.0, 0.0]
    # Elbow up, wrist over the table (one angle per joint, rad); IK converges from here to
    # theta = [0.549, 4.444, 1.720, 2.081, 1.357, 2.780].
    seed: [0.0, 3.6, 1.2, 0.0, 2.2, 0.0]
environment:
  wall: {point: [0.0, 0.0, 0.1], normal: [0.0, 0.0, 1.0]}   # the table top
  stiffness: {kind: constant, value: 10000.0}               # [N/m], as the UR5's table
  damping: 5.0                                              # [N s/m]
task:
  duration: 3.0
  position:
    kind: cycloidal
    start: [0.0, -0.45, 0.1, 0.0, 0.0, 0.0]
    goal: [0.3, -0.45, 0.1, 0.0, 0.0, 0.0]   # joint 1 turns from +0.55 to -0.07 rad on the way
  # 10 N: the Jaco2's shoulder (joint 2, 80 N m) already carries about 13 N m of gravity
  # here; 10 N at 0.45 m adds about 5 N m.
  force: {kind: cycloidal, magnitude: 10.0}
impedance:
  M_d: [2.5, 2.5, 2.5, 0.1, 0.1, 0.1]             # [kg] x3, [kg m^2] x3
  K_d: [250.0, 250.0, 250.0, 10.0, 10.0, 10.0]    # [N/m] x3, [N m/rad] x3
  B_d: critical
simulation:
  dt: 0.001
