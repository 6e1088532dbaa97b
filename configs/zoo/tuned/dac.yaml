# DAC, tuned by 'impedance-lab tune tuned_comparison/dac'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 104 of a tune of paper/dac_1ms: objective 0.512561; controller.K1 = 3771.44, controller.Lambda = 216.404, impedance.M_d = 3.48143.
extends: ../../paper/dac_1ms.yaml
name: tuned_dac
controller:
  kind: dac
  K1: [3771.4414847429643, 3771.4414847429643]
  Lambda: 216.40398795300715
  alpha0: 0.001
  alpha1: 0.0
  beta: 1.0
impedance:
  M_d: [3.481427143931357, 3.481427143931357]
  K_d: [250.0, 250.0]
  B_d: critical
