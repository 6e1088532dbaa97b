# Parallel force/position control (Chiaverini & Sciavicco 1993), tuned.
description: parallel
config: zoo/parallel
params:
  controller.Kp: {low: 90.0, high: 9000.0, log: true}                    # [1/s^2]
  controller.Kd: {low: 6.0, high: 600.0, log: true}                      # [1/s]
  controller.KI: {low: 1.0e-4, high: 1.0e-1, log: true}                  # integral force compliance [m/(N s)]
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
