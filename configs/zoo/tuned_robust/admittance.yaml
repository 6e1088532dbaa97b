# admittance, tuned by the tuned comparison's protocol B (seed 1, the best of seeds 0-2; J = 0.883352;
# docs/studies.md). From its best.yaml: Best trial 3 of a tune of zoo/admittance: objective 0.883352; loops.position.omega = 196.634, loops.force.omega = 208.929, loops.force.zeta = 1.15638.
extends: ../../zoo/admittance.yaml
name: tuned_robust_admittance
controller:
  kind: admittance
  M: [0.22908790901601417, 0.22908790901601417]
  D: [110.69617704645165, 110.69617704645165]
  K: [0.0, 250.0]
  inner_bandwidth: 196.6338216498601
  ik_gain: 50.0
  integral_rule: forward
