# exact-model baseline, tuned by the tuned comparison's protocol B (seed 0, the best of seeds 0-2; J = 0.235079;
# docs/studies.md). From its best.yaml: Best trial 5 of a tune of paper/baseline_1ms: objective 0.235079; loops.position.omega = 169.492, loops.position.zeta = 1.12148, loops.force.omega = 107.721.
extends: ../../paper/baseline_1ms.yaml
name: tuned_robust_baseline
controller: {kind: baseline, Kp: 28727.55917233128, Kv: 380.16529300089917}
impedance:
  M_d: [0.8617789215282304, 0.8617789215282304]
  K_d: [250.0, 250.0]
  B_d: critical
