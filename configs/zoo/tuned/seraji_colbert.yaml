# Seraji-Colbert, tuned by the tuned comparison's protocol A (seed 0, the best of seeds 0-2; J = 0.583621;
# docs/studies.md). From its best.yaml: Best trial 64 of a tune of zoo/seraji_colbert: objective 0.583621; loops.position.omega = 903.368, loops.position.zeta = 2.01246, loops.force.omega = 123.471, loops.force.zeta = 14.2059, loops.force_integral.omega = 171.587.
extends: ../../zoo/seraji_colbert.yaml
name: tuned_seraji_colbert
controller:
  kind: seraji_colbert
  K: [15245.147237716837, 816074.2332731761]
  D: [3508.049508210997, 3635.992624695304]
  kp: 0.0
  ki: 0.017158708410504542
  integral_rule: forward
