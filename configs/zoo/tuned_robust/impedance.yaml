# impedance, tuned by the tuned comparison's protocol B (seed 1, the best of seeds 0-2; J = 15.1068;
# docs/studies.md). From its best.yaml: Best trial 32 of a tune of zoo/impedance: objective 15.1068; loops.position.omega = 443.002, loops.position.zeta = 1.23198, loops.force.omega = 35.2093, loops.force.zeta = 2.67051.
extends: ../../zoo/impedance.yaml
name: tuned_robust_impedance
controller:
  kind: impedance
  K: [1239.6966489513454, 196250.66934566875]
  D: [188.053476018354, 1091.536166483781]
  coriolis: true
  force_feedforward: true
