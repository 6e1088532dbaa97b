# IAC, tuned by 'impedance-lab tune tuned_comparison/iac'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 108 of a tune of paper/iac_1ms: objective 0.261002; controller.K_D = 2440.84, controller.lambda1 = 257.039, impedance.M_d = 0.843582.
extends: ../../paper/iac_1ms.yaml
name: tuned_iac
controller:
  kind: iac
  K_D: [2440.835809954375, 2440.835809954375]
  gamma: [0.02, 0.02, 0.02, 0.002, 0.002]
  parameters: paper
  p0: [3.0, 1.6, 0.4, 70.0, 12.0]
  p0_scale: null
  lambda1: 257.03869112061653
  lambda2: 0.15
  adapt: true
  kd_space: task
  integral_scale: 1.0
  integral_hold_below: 0.0
  integral_leak: 0.0
impedance:
  M_d: [0.8435820689596509, 0.8435820689596509]
  K_d: [250.0, 250.0]
  B_d: critical
