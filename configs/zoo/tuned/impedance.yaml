# impedance, tuned by the tuned comparison's protocol A (seed 1, the best of seeds 0-2; J = 16.6824;
# docs/studies.md). From its best.yaml: Best trial 6 of a tune of zoo/impedance: objective 16.6824; loops.position.omega = 114.077, loops.position.zeta = 0.514708, loops.force.omega = 23.4913, loops.force.zeta = 9.75941.
extends: ../../zoo/impedance.yaml
name: tuned_impedance
controller:
  kind: impedance
  K: [551.840385227225, 13013.622158580716]
  D: [458.5221034187978, 117.43296986109647]
  coriolis: true
  force_feedforward: true
