# IAC, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 0.214569;
# docs/studies.md). From its best.yaml: Best trial 43 of a tune of paper/iac_1ms: objective 0.214569; controller.gamma = 17.1152, loops.position.omega = 850.545, loops.position.zeta = 0.76215, loops.force.omega = 137.002, loops.force_integral.omega = 5.84225.
extends: ../../paper/iac_1ms.yaml
name: tuned_iac
controller:
  kind: iac
  K_D: [1296.4861284264687, 1296.4861284264687]
  gamma: [17.115154313007633, 17.115154313007633, 17.115154313007633, 17.115154313007633,
    17.115154313007633]
  parameters: paper
  p0: [3.0, 1.6, 0.4, 70.0, 12.0]
  p0_scale: null
  lambda1: 557.990046477701
  lambda2: 0.0034131935836733533
  adapt: true
  kd_space: task
  integral_scale: 1.0
  integral_hold_below: 0.0
  integral_leak: 0.0
  integral_rule: forward
  adaptation_rule: forward
impedance:
  M_d: [0.5327814762194443, 0.5327814762194443]
  K_d: [250.0, 250.0]
  B_d: critical
