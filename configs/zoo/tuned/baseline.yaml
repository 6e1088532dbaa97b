# exact-model baseline, tuned by 'impedance-lab tune tuned_comparison/baseline'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 128 of a tune of paper/baseline_1ms: objective 0.155373; controller.Kp = 8500.39, controller.Kv = 590.426, impedance.M_d = 0.253882.
extends: ../../paper/baseline_1ms.yaml
name: tuned_baseline
controller: {kind: baseline, Kp: 8500.387602227562, Kv: 590.4263665054557}
impedance:
  M_d: [0.25388190577989833, 0.25388190577989833]
  K_d: [250.0, 250.0]
  B_d: critical
