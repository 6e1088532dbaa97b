# Cartesian impedance control (Hogan 1985), tuned.
description: impedance
config: zoo/impedance
params:
  controller.K: {low: 100.0, high: 100000.0, log: true, axes: per_axis} # [N/m]: normal, tangent
  controller.D: {low: 10.0, high: 3000.0, log: true, axes: per_axis}    # [N s/m]: normal, tangent
trials: 150
scenarios:                               # every trial is judged on all five (the first is nominal)
  - {}                                   # the paper's task: wall K_e(t) of eq. 24, T_s = 1 ms
  - {environment.stiffness.scale: 0.5}   # a wall 2x softer than the nominal
  - {environment.stiffness.scale: 4.0}   # a wall 4x stiffer
  - {robot.payload: {mass: 2.0, offset: [0.0, 0.0, 0.0]}}   # 2 kg at the tool, unknown to the controller
  - {simulation.dt: 0.002}               # T_s = 2 ms
# max over the scenarios of max|f_d - f_e| [N] + 1 N/mm x max|y_d - y| [mm] (see the README)
objective: {metric: {max_abs_force_error: 1.0, max_abs_position_error_mm: 1.0}, aggregate: max}
constraints: {ok: true}
sampler: {kind: tpe, seed: 0}
