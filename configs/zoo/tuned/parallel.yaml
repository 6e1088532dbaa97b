# parallel, tuned by the tuned comparison's protocol A (seed 2, the best of seeds 0-2; J = 0.09491;
# docs/studies.md). From its best.yaml: Best trial 185 of a tune of zoo/parallel: objective 0.09491; controller.KF = 0.000366215, loops.position.omega = 283.82, loops.position.zeta = 1.44629, loops.force.omega = 1711.73.
extends: ../../zoo/parallel.yaml
name: tuned_parallel
controller: {kind: parallel, Kp: 80553.77472296974, Kd: 820.9697449738028, KF: 0.0003662152869178582,
  KI: 0.1711728168379423, integral_rule: forward}
