# The paper's DAC (eqs. 8-14) with its outer impedance loop, tuned over equal bandwidth.
# Every loop spans the same bandwidth ratio (100x in omega, centred on the one-rule gains;
# zeta 0.1 to 10); the transforms are impedance_lab.tune.bandwidth's (docs/tuning.md).
description: DAC
config: paper/dac_1ms
params:
  controller.alpha0: {low: 1e-05, high: 0.1, log: true}   # adaptation rate alpha_i0 of eq. 12 [1/s]
loops:
  position: {transform: dac_sliding, omega: {low: 32.4, high: 3240}, zeta: {low: 0.1, high: 10.0}}   # K1 = 2 zeta omega M_REF, Lambda = omega/(2 zeta); the paper's 3500, 30 at the centre
  force: {transform: target_mass, omega: {low: 6.32, high: 632}}   # M_d = K_REF/omega^2; the paper's 2.5 kg at the centre
trials: 200
search:                                  # widen a bound the best sits at (x10, twice at most), run
  step: 20                               # in steps until the best improves < 2 % over its last third
  cap: 200
  widen:
    controller.alpha0: [1e-07, 10]
    loops.position.omega: [0.324, 324000]
    loops.position.zeta: [0.001, 1000]
    loops.force.omega: [0.0632, 63200]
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
