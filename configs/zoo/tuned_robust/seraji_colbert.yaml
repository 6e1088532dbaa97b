# Seraji-Colbert, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 1.76575;
# docs/studies.md). From its best.yaml: Best trial 5 of a tune of zoo/seraji_colbert: objective 1.76575; loops.position.omega = 329.945, loops.position.zeta = 1.12148, loops.force.omega = 69.5417, loops.force.zeta = 2.64717, loops.force_integral.omega = 88.443.
extends: ../../zoo/seraji_colbert.yaml
name: tuned_robust_seraji_colbert
controller:
  kind: seraji_colbert
  K: [4836.044653479754, 108863.40467865116]
  D: [368.17688926681205, 740.0551037084166]
  kp: 0.0
  ki: 0.008844298598204058
  integral_rule: forward
