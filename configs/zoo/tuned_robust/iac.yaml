# IAC, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 1.46124;
# docs/studies.md). From its best.yaml: Best trial 7 of a tune of paper/iac_1ms: objective 1.46124; controller.gamma = 0.0129492, loops.position.omega = 269.757, loops.position.zeta = 2.00029, loops.force.omega = 21.9913, loops.force_integral.omega = 10.8068.
extends: ../../paper/iac_1ms.yaml
name: tuned_robust_iac
controller:
  kind: iac
  K_D: [1079.186374884629, 1079.186374884629]
  gamma: [0.012949233881465893, 0.012949233881465893, 0.012949233881465893, 0.012949233881465893,
    0.012949233881465893]
  parameters: paper
  p0: [3.0, 1.6, 0.4, 70.0, 12.0]
  p0_scale: null
  lambda1: 67.4293860498
  lambda2: 0.01167867513435743
  adapt: true
  kd_space: task
  integral_scale: 1.0
  integral_hold_below: 0.0
  integral_leak: 0.0
  integral_rule: forward
  adaptation_rule: forward
impedance:
  M_d: [20.677497690241694, 20.677497690241694]
  K_d: [250.0, 250.0]
  B_d: critical
