# hybrid, tuned by the tuned comparison's protocol A (seed 2, the best of seeds 0-2; J = 3.35018;
# docs/studies.md). From its best.yaml: Best trial 11 of a tune of zoo/hybrid: objective 3.35018; controller.KF = 0.0011529, loops.position.omega = 204.732, loops.position.zeta = 0.50094, loops.force.omega = 9.93974, loops.force.zeta = 0.714042.
extends: ../../zoo/hybrid.yaml
name: tuned_hybrid
controller: {kind: hybrid, Kp: 41915.09907358853, Kd: 205.1166016365727, KF: 0.00115290286651145,
  KI: 9.939743181773359, Kv: 14.194786408632995, integral_rule: forward}
