# The UR5 (ur5/iac.yaml: IAC on its 36 base parameters, 20 % low at start) pressing 20 N on a
# solid ball while its tool slides 0.375 rad over the top in the x-z plane, holding its
# orientation (pointing down). S = d d^T turns with the ball's normal every period.
extends: ../ur5/iac.yaml
name: sphere_iac
description: UR5 pressing 20 N on a sphere (R = 0.2 m) while sliding 0.375 rad over its top
initial_state:
  ik:
    position: [0.5, 0.0, 0.3, 0.0, 0.0, 0.0]   # the top of the ball, tool pointing down
    seed: [0.0, -1.5707963, 1.5707963, -1.5707963, -1.5707963, 0.0]
environment:
  wall: null                             # replaced by the surface below
  surface:
    kind: sphere
    center: [0.5, 0.0, 0.1]              # top at z = 0.3 m, the height of ur5/_base.yaml's table
    radius: 0.2                          # R [m]: S turns by 21 deg along the 0.375 rad arc
  stiffness: {kind: constant, value: 10000.0}   # K_e [N/m], as ur5/_base.yaml's table
  damping: 5.0
task:
  duration: 3.0
  position:
    kind: arc                            # x_d on the great circle y = 0 of the ball
    center: [0.5, 0.0, 0.1, 0.0, 0.0, 0.0]
    radius: 0.2
    plane: [x, z]
    start_angle: 1.5707963267948966      # the top (pi/2 from +x towards +z)
    angular_speed: -0.15                 # [rad/s]: towards +x, 0.03 m/s; 0.15 (3 - 0.5) = 0.375 rad over the run
    ramp: 1.0
  force: {kind: cycloidal, magnitude: 20.0, duration: 1.0}
