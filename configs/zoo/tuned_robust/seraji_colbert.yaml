# Seraji-Colbert, tuned by the tuned comparison's protocol B (seed 1, the best of seeds 0-2; J = 0.511306;
# docs/studies.md). From its best.yaml: Best trial 187 of a tune of zoo/seraji_colbert: objective 0.511306; loops.position.omega = 627.858, loops.position.zeta = 0.81696, loops.force.omega = 74.5709, loops.force.zeta = 11.7101, loops.force_integral.omega = 312.336.
extends: ../../zoo/seraji_colbert.yaml
name: tuned_robust_seraji_colbert
controller:
  kind: seraji_colbert
  K: [5560.823628652326, 394205.54709911376]
  D: [1746.4720196395897, 1025.8698363712099]
  kp: 0.0
  ki: 0.031233590043534622
  integral_rule: forward
