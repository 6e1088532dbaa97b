# hybrid, tuned by the tuned comparison's protocol B (seed 2, the best of seeds 0-2; J = 0.0576862;
# docs/studies.md). From its best.yaml: Best trial 179 of a tune of zoo/hybrid: objective 0.0576862; controller.KF = 11.0122, loops.position.omega = 605.885, loops.position.zeta = 0.481862, loops.force.omega = 678.367, loops.force.zeta = 0.172866.
extends: ../../zoo/hybrid.yaml
name: tuned_robust_hybrid
controller: {kind: hybrid, Kp: 367096.4905794788, Kd: 583.9063678579631, KF: 11.012178328871451,
  KI: 678.367452004622, Kv: 234.5331610613676, integral_rule: forward}
