# IAC, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 0.526411;
# docs/studies.md). From its best.yaml: Best trial 34 of a tune of paper/iac_1ms: objective 0.526411; controller.gamma = 0.0469055, loops.position.omega = 320.328, loops.position.zeta = 3.20041, loops.force.omega = 64.5991, loops.force_integral.omega = 10.3866.
extends: ../../paper/iac_1ms.yaml
name: tuned_robust_iac
controller:
  kind: iac
  K_D: [2050.362239326625, 2050.362239326625]
  gamma: [0.04690546640307331, 0.04690546640307331, 0.04690546640307331, 0.04690546640307331,
    0.04690546640307331]
  parameters: paper
  p0: [3.0, 1.6, 0.4, 70.0, 12.0]
  p0_scale: null
  lambda1: 50.044865201717826
  lambda2: 0.010788075540900886
  adapt: true
  kd_space: task
  integral_scale: 1.0
  integral_hold_below: 0.0
  integral_leak: 0.0
  integral_rule: forward
  adaptation_rule: forward
impedance:
  M_d: [2.396333892492934, 2.396333892492934]
  K_d: [250.0, 250.0]
  B_d: critical
