# exact-model baseline, tuned by the tuned comparison's protocol B (seed 1, the best of seeds 0-2; J = 0.226775;
# docs/studies.md). From its best.yaml: Best trial 3 of a tune of paper/baseline_1ms: objective 0.226775; loops.position.omega = 58.9901, loops.position.zeta = 2.75424, loops.force.omega = 208.929.
extends: ../../paper/baseline_1ms.yaml
name: tuned_robust_baseline
controller: {kind: baseline, Kp: 3479.837383496603, Kv: 324.9464793522766}
impedance:
  M_d: [0.22908790901601417, 0.22908790901601417]
  K_d: [250.0, 250.0]
  B_d: critical
