# The paper's IAC (eqs. 15-23) with its outer impedance loop, tuned over equal bandwidth.
# Every loop spans the same bandwidth ratio (100x in omega, centred on the one-rule gains;
# zeta 0.1 to 10); the transforms are impedance_lab.tune.bandwidth's (docs/tuning.md).
description: IAC
config: paper/iac_1ms
params:
  controller.gamma: {low: 2e-05, high: 0.2, log: true, axes: tied}   # Gamma of eq. 21, every entry [units of p^2 per N m rad]
loops:
  position: {transform: iac_sliding, omega: {low: 21.2, high: 2120}, zeta: {low: 0.1, high: 10.0}}   # K_D = 2 zeta omega M_REF, lambda1 = omega/(2 zeta); the paper's 1500, 30 at the centre
  force: {transform: target_mass, omega: {low: 6.32, high: 632}}   # M_d = K_REF/omega^2
  force_integral: {transform: iac_force_integral, omega: {low: 3.87, high: 387}}   # lambda2 = omega^2/K_REF [1/kg] (eq. 20); the paper's 0.15 at the centre
trials: 200
search:                                  # widen a bound the best sits at (x10, twice at most), run
  step: 20                               # in steps until the best improves < 2 % over its last third
  cap: 200
  widen:
    controller.gamma: [2e-07, 20]
    loops.position.omega: [0.212, 212000]
    loops.position.zeta: [0.001, 1000]
    loops.force.omega: [0.0632, 63200]
    loops.force_integral.omega: [0.0387, 38700]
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
