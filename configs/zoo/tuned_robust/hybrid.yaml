# hybrid, tuned by the tuned comparison's protocol B (seed 1, the best of seeds 0-2; J = 3.54211;
# docs/studies.md). From its best.yaml: Best trial 3 of a tune of zoo/hybrid: objective 3.54211; controller.KF = 0.0052736, loops.position.omega = 58.9901, loops.position.zeta = 2.75424, loops.force.omega = 16.5292, loops.force.zeta = 1.15638.
extends: ../../zoo/hybrid.yaml
name: tuned_robust_hybrid
controller: {kind: hybrid, Kp: 3479.837383496603, Kd: 324.9464793522766, KF: 0.0052736013134718675,
  KI: 16.529200279752065, Kv: 38.22815870625541, integral_rule: forward}
