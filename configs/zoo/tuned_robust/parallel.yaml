# parallel, tuned by the tuned comparison's protocol B (seed 2, the best of seeds 0-2; J = 0.143463;
# docs/studies.md). From its best.yaml: Best trial 113 of a tune of zoo/parallel: objective 0.143463; controller.KF = 0.00019737, loops.position.omega = 255.268, loops.position.zeta = 1.24991, loops.force.omega = 682.142.
extends: ../../zoo/parallel.yaml
name: tuned_robust_parallel
controller: {kind: parallel, Kp: 65161.97576431717, Kd: 638.1259117341093, KF: 0.00019736963450354188,
  KI: 0.0682141545851456, integral_rule: forward}
