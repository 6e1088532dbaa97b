# parallel, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 3.88735;
# docs/studies.md). From its best.yaml: Best trial 5 of a tune of zoo/parallel: objective 3.88735; controller.KF = 0.000144629, loops.position.omega = 169.492, loops.position.zeta = 1.12148, loops.force.omega = 17.0445.
extends: ../../zoo/parallel.yaml
name: tuned_parallel
controller: {kind: parallel, Kp: 28727.55917233128, Kd: 380.16529300089917, KF: 0.00014462858185402443,
  KI: 0.0017044528347826195, integral_rule: forward}
