# impedance, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 17.9179;
# docs/studies.md). From its best.yaml: Best trial 10 of a tune of zoo/impedance: objective 17.9179; loops.position.omega = 577.257, loops.position.zeta = 0.355403, loops.force.omega = 9.51172, loops.force.zeta = 5.16238.
extends: ../../zoo/impedance.yaml
name: tuned_impedance
controller:
  kind: impedance
  K: [90.47274031516854, 333225.77411001874]
  D: [98.20609411272453, 410.31740878121946]
  coriolis: true
  force_feedforward: true
