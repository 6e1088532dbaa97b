# Cartesian impedance control (Hogan 1985), tuned over equal bandwidth.
# Every loop spans the same bandwidth ratio (100x in omega, centred on the one-rule gains;
# zeta 0.1 to 10); the transforms are impedance_lab.tune.bandwidth's (docs/tuning.md).
description: impedance
config: zoo/impedance
loops:
  position: {transform: impedance_tangent, omega: {low: 5.84, high: 584}, zeta: {low: 0.1, high: 10.0}}   # tangent axis: K[1] = M_REF omega^2, D[1] = 2 zeta omega M_REF
  force: {transform: impedance_normal, omega: {low: 4.08, high: 408}, zeta: {low: 0.1, high: 10.0}}   # normal axis: K[0] = M_REF omega^2, D[0] = 2 zeta omega M_REF
trials: 200
search:                                  # widen a bound the best sits at (x10, twice at most), run
  step: 20                               # in steps until the best improves < 2 % over its last third
  cap: 200
  widen:
    loops.position.omega: [0.0584, 58400]
    loops.position.zeta: [0.001, 1000]
    loops.force.omega: [0.0408, 40800]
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
