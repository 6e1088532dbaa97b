# hybrid, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 0.0775913;
# docs/studies.md). From its best.yaml: Best trial 199 of a tune of zoo/hybrid: objective 0.0775913; controller.KF = 3.27095, loops.position.omega = 550.186, loops.position.zeta = 0.307397, loops.force.omega = 1684.01, loops.force.zeta = 0.245947.
extends: ../../zoo/hybrid.yaml
name: tuned_hybrid
controller: {kind: hybrid, Kp: 302705.0596211099, Kd: 338.2510829573451, KF: 3.270945978510225,
  KI: 1684.0111802975061, Kv: 828.3547665980191, integral_rule: forward}
