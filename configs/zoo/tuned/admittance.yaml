# admittance, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 1.51727;
# docs/studies.md). From its best.yaml: Best trial 7 of a tune of zoo/admittance: objective 1.51727; loops.position.omega = 127.244, loops.force.omega = 21.9913, loops.force.zeta = 0.184732.
extends: ../../zoo/admittance.yaml
name: tuned_admittance
controller:
  kind: admittance
  M: [20.677497690241694, 20.677497690241694]
  D: [168.00441835310974, 168.00441835310974]
  K: [0.0, 250.0]
  inner_bandwidth: 127.24389908707444
  ik_gain: 50.0
  integral_rule: forward
