# The paper's IAC (eqs. 15-23) with its outer impedance loop, tuned.
description: IAC
config: paper/iac_1ms
params:
  controller.K_D: {low: 150.0, high: 15000.0, log: true, axes: tied}    # [N s/m]
  controller.lambda1: {low: 3.0, high: 300.0, log: true}                 # [1/s]
  impedance.M_d: {low: 0.25, high: 25.0, log: true, axes: tied}          # target mass [kg]: the force loop's speed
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
