# admittance, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 0.342093;
# docs/studies.md). From its best.yaml: Best trial 164 of a tune of zoo/admittance: objective 0.342093; loops.position.omega = 196.119, loops.force.omega = 43.4469, loops.force.zeta = 0.0507176.
extends: ../../zoo/admittance.yaml
name: tuned_robust_admittance
controller:
  kind: admittance
  M: [5.297629799160695, 5.297629799160695]
  D: [23.34690310079208, 23.34690310079208]
  K: [0.0, 250.0]
  inner_bandwidth: 196.119181484006
  ik_gain: 50.0
  integral_rule: forward
