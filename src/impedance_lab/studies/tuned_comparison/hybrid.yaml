# Hybrid position/force control, explicit PI force (Raibert & Craig 1981), tuned over equal bandwidth.
# Every loop spans the same bandwidth ratio (100x in omega, centred on the one-rule gains;
# zeta 0.1 to 10); the transforms are impedance_lab.tune.bandwidth's (docs/tuning.md).
description: hybrid
config: zoo/hybrid
params:
  controller.KF: {low: 0.001, high: 1, log: true}   # proportional force gain K_F [-]
loops:
  position: {transform: classic_pd, omega: {low: 3, high: 300}, zeta: {low: 0.1, high: 10.0}}   # K_p = omega^2, K_d = 2 zeta omega
  force: {transform: hybrid_force, omega: {low: 0.5, high: 50}, zeta: {low: 0.1, high: 10.0}}   # K_I = omega, K_v = 2 zeta omega [1/s]
trials: 200
search:                                  # widen a bound the best sits at (x10, twice at most), run
  step: 20                               # in steps until the best improves < 2 % over its last third
  cap: 200
  widen:
    controller.KF: [1e-05, 100]
    loops.position.omega: [0.03, 30000]
    loops.position.zeta: [0.001, 1000]
    loops.force.omega: [0.005, 5000]
    loops.force.zeta: [0.001, 1000]
scenarios:                               # every trial is judged on all of them (the first is nominal)
  - {}                                   # the paper's task: wall K_e(t) of eq. 24, T_s = 1 ms
  - {environment.stiffness.scale: 0.5}   # a wall 2x softer than the nominal
  - {environment.stiffness.scale: 4.0}   # a wall 4x stiffer
  - {robot.payload: {mass: 2.0, offset: [0.0, 0.0, 0.0]}}   # 2 kg at the tool, unknown to the controller
  - {simulation.dt: 0.002}               # T_s = 2 ms
# max over the scenarios of max|f_d - f_e| [N] + 1 N/mm x max|y_d - y| [mm] (see the README)
objective: {metric: {max_abs_force_error: 1.0, max_abs_position_error_mm: 1.0}, aggregate: max}
constraints: {ok: true}
sampler: {kind: tpe, seed: 0}
