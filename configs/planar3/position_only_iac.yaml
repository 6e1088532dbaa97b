# The planar 3-link arm asked only to place its tip: a 2-D task (x, y) for 3 joints, so a 1-D
# null space in which the IAC holds the initial posture (q̇_n = K_n/D_n (q0 - q), damped by
# N^T D_n N). The initial joints are those of planar3/iac.yaml (tool on the wall, link 3 level).
extends: _base.yaml
name: planar3_position_only_iac
robot:
  task_axes: [x, y]
initial_state:
  ik: null
  q: [-1.5345098363898584, 1.8234765819755079, -0.288966745587516]
task:
  position: {kind: cycloidal, start: [0.6, -0.3], goal: [0.6, 0.3]}
  null_space: {stiffness: 20.0, damping: 2.0}   # [N m/rad], [N m s/rad]; posture: the initial q
impedance:
  M_d: [2.5, 2.5]
  K_d: [250.0, 250.0]
controller:
  kind: iac
  parameters: base
  p0_scale: 0.8
  gamma: 0.01
  K_D: [1000.0, 1000.0]
  lambda1: 30.0
  lambda2: 0.15
