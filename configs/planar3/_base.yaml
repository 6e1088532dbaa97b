# A planar 3-link arm (urdf/planar3.urdf) in the vertical plane pressing on a wall while its
# tool slides along it and holds its orientation: task (x, y, theta_z), 3 joints.
name: planar3
robot:
  urdf: ../../urdf/planar3.urdf
  tool_frame: tool
  task_axes: [x, y, rz]
  gravity: [0.0, -9.81, 0.0]
  orientation_reference: identity      # rz is the absolute angle of link 3 [rad]
initial_state:
  ik:
    position: [0.6, -0.3, 0.0]         # touching the wall, link 3 horizontal
    seed: [-1.0, 1.5, -0.5]
environment:
  wall: {point: [0.6, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}
  stiffness: {kind: paper}
  damping: 5.0
task:
  duration: 3.0
  position: {kind: cycloidal, start: [0.6, -0.3, 0.0], goal: [0.6, 0.3, 0.0]}
  force: {kind: cycloidal, magnitude: 30.0}
impedance:
  M_d: [2.5, 2.5, 0.2]                 # [kg, kg, kg m^2]
  K_d: [250.0, 250.0, 20.0]            # [N/m, N/m, N m/rad]
  B_d: critical
simulation:
  dt: 0.001
