# The paper's planar arm (paper/_base.yaml) pressing 20 N on a cylinder while sliding around
# it. The cylinder's axis is along z, perpendicular to the arm's plane, so in the plane it is a
# circle; the outer loop takes S = d d^T from the normal at the tool every period.
# Merged over a controller file of paper/ (see cylinder_dac.yaml); not a run by itself.
# Impedance (M_d = 2.5 kg, K_d = 250 N/m, critical B_d), T_s = 1 ms and the controllers' gains
# are the paper's, unchanged, so that only the surface differs from the paper's runs.
name: cylinder
description: planar 2R arm pressing 20 N on a cylinder (axis z) while sliding 1.4 rad around it
initial_state:
  # The tool on the cylinder where it faces the base, at theta = pi - 0.6 (the arc ends at pi + 0.8):
  # p = c + R (cos 2.5416, sin 2.5416) = (0.42620, 0.08470) m (IK, elbow: 1 = q2 > 0, the paper's branch).
  q: null
  ik:
    position: [0.4261996577635483, 0.08469637100925533]
    elbow: 1
  on_wall: true                          # start on the surface (checked to initial_state.tolerance)
environment:
  wall: null                             # replaced by the surface below
  surface:
    kind: cylinder
    point: [0.55, 0.0, 0.0]              # axis through x = 0.55 m: the arc stays 0.40-0.46 m from the base
    axis: [0.0, 0.0, 1.0]                # perpendicular to the arm's plane (a circle in it)
    radius: 0.15                         # R [m]: curvature 1/R = 6.7 1/m, so S turns by 80 deg along the 1.4 rad arc
  stiffness: {kind: constant, value: 10000.0}   # K_e [N/m]: the paper's wall stiffness at t = 0
  damping: 5.0                           # B_e [N s/m] (paper)
task:
  duration: 4.0                          # T [s]: 1 s ramp, then 3 s of sliding at full speed
  position:
    kind: arc                            # x_d on the circle itself (R = 0.15 m about the axis)
    center: [0.55, 0.0]
    radius: 0.15
    plane: [x, y]
    start_angle: 2.5415926535897931      # pi - 0.6 [rad]
    angular_speed: 0.4                   # [rad/s]: 0.06 m/s along the surface; 0.4 (4 - 0.5) = 1.4 rad over the run
    ramp: 1.0                            # theta-dot rises smoothly from 0 over 1 s (no velocity step)
  force:
    kind: cycloidal                      # 0 -> 20 N over the first second, then held (20 N as on the UR5's table)
    magnitude: 20.0
    duration: 1.0
simulation:
  dt: 0.001                              # T_s [s], the paper's fastest rate
