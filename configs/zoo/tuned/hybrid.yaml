# hybrid, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 3.79542;
# docs/studies.md). From its best.yaml: Best trial 5 of a tune of zoo/hybrid: objective 3.79542; controller.KF = 0.144629, loops.position.omega = 169.492, loops.position.zeta = 1.12148, loops.force.omega = 8.52226, loops.force.zeta = 2.64717.
extends: ../../zoo/hybrid.yaml
name: tuned_hybrid
controller: {kind: hybrid, Kp: 28727.55917233128, Kd: 380.16529300089917, KF: 0.1446285818540244,
  KI: 8.522264173913094, Kv: 45.11971682191324, integral_rule: forward}
