# impedance, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 20.5218;
# docs/studies.md). From its best.yaml: Best trial 7 of a tune of zoo/impedance: objective 20.5218; loops.position.omega = 74.3104, loops.position.zeta = 2.00029, loops.force.omega = 14.1969, loops.force.zeta = 0.184732.
extends: ../../zoo/impedance.yaml
name: tuned_robust_impedance
controller:
  kind: impedance
  K: [201.55249964820263, 5522.041057066496]
  D: [5.245245347470432, 297.2853032701053]
  coriolis: true
  force_feedforward: true
