# exact-model baseline, tuned by the tuned comparison's protocol B (seed 2, the best of seeds 0-2; J = 0.121878;
# docs/studies.md). From its best.yaml: Best trial 59 of a tune of paper/baseline_1ms: objective 0.121878; loops.position.omega = 233.088, loops.position.zeta = 1.4534, loops.force.omega = 205.051.
extends: ../../paper/baseline_1ms.yaml
name: tuned_robust_baseline
controller: {kind: baseline, Kp: 54329.87926302983, Kv: 677.5413283901044}
impedance:
  M_d: [0.23783429558798982, 0.23783429558798982]
  K_d: [250.0, 250.0]
  B_d: critical
