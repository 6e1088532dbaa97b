# exact-model baseline, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 0.128067;
# docs/studies.md). From its best.yaml: Best trial 38 of a tune of paper/baseline_1ms: objective 0.128067; loops.position.omega = 148.563, loops.position.zeta = 3.21648, loops.force.omega = 195.67.
extends: ../../paper/baseline_1ms.yaml
name: tuned_baseline
controller: {kind: baseline, Kp: 22071.101340088324, Kv: 955.7023566391777}
impedance:
  M_d: [0.261185716595221, 0.261185716595221]
  K_d: [250.0, 250.0]
  B_d: critical
