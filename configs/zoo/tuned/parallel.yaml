# parallel, tuned by the tuned comparison's protocol A (seed 1, the best of seeds 0-2; J = 2.93447;
# docs/studies.md). From its best.yaml: Best trial 3 of a tune of zoo/parallel: objective 2.93447; controller.KF = 5.2736e-06, loops.position.omega = 58.9901, loops.position.zeta = 2.75424, loops.force.omega = 33.0584.
extends: ../../zoo/parallel.yaml
name: tuned_parallel
controller: {kind: parallel, Kp: 3479.837383496603, Kd: 324.9464793522766, KF: 5.273601313471868e-06,
  KI: 0.0033058400559504144, integral_rule: forward}
