# admittance, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 0.395811;
# docs/studies.md). From its best.yaml: Best trial 26 of a tune of zoo/admittance: objective 0.395811; loops.position.omega = 267.584, loops.force.omega = 70.1635, loops.force.zeta = 0.153034.
extends: ../../zoo/admittance.yaml
name: tuned_admittance
controller:
  kind: admittance
  M: [2.0313135867726193, 2.0313135867726193]
  D: [43.62210809634621, 43.62210809634621]
  K: [0.0, 250.0]
  inner_bandwidth: 267.58385423684814
  ik_gain: 50.0
  integral_rule: forward
