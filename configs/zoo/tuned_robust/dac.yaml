# DAC, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 0.50357;
# docs/studies.md). From its best.yaml: Best trial 140 of a tune of paper/dac_1ms: objective 0.50357; controller.alpha0 = 0.000505578, loops.position.omega = 1023.87, loops.position.zeta = 1.09147, loops.force.omega = 54.9891.
extends: ../../paper/dac_1ms.yaml
name: tuned_robust_dac
controller:
  kind: dac
  K1: [2235.0350615090824, 2235.0350615090824]
  Lambda: 469.0335646675583
  alpha0: 0.0005055775692174592
  alpha1: 0.0
  beta: 1.0
  adaptation_rule: forward
impedance:
  M_d: [3.3070923393032294, 3.3070923393032294]
  K_d: [250.0, 250.0]
  B_d: critical
