# A 1-DOF slider (1 kg, tests/data/urdf/slider1.urdf) pressing a constant spring-damper wall
# under a PD with zero-order hold: the closed form of tests/test_stability_slider.py.
# Not a shipped config (it is not under configs/, so the golden table does not list it).
# The test sets controller.Kp, controller.Kd, simulation.dt and initial_state.q per case.
name: slider_pd
robot:
  urdf: ../urdf/slider1.urdf
  tool_frame: tool_link
  task_axes: [x]
  gravity: [0.0, 0.0, -9.81]             # orthogonal to the joint (+x): no force on it
initial_state:
  q: [0.0009090909090909091]             # x* = K_p x_d / (K_p + K_e) [m]: static equilibrium, in the wall
  dq: [0.0]
  tolerance: 0.01                        # [m]: the start may lie this deep in the wall (pressing)
environment:
  wall: {point: [0.0, 0.0, 0.0], normal: [-1.0, 0.0, 0.0]}   # x_e = 0; penetration δ = x
  stiffness: {kind: constant, value: 10000.0}                # K_e [N/m]
  damping: 5.0                                               # B_e [N·s/m]
task:
  duration: 0.1                          # T [s]
  position: {kind: constant, position: [0.0]}
  force: {kind: constant, value: 9.090909090909092}   # f_d [N] = K_e x* (read by the outer loop only)
impedance:                               # the outer loop runs, but the PD ignores its target
  M_d: 2.5
  K_d: 250.0
  B_d: critical
controller:
  kind: ./slider_pd.py:SliderPD
  Kp: 1000.0                             # [N/m]
  Kd: 20.0                               # [N·s/m]
  x_d: 0.01                              # [m], 1 cm inside the wall
simulation:
  dt: 0.001                              # T_s [s]
  substeps: 16                           # RK4 steps per period
  engine: python
