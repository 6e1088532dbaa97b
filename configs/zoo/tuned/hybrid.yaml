# hybrid, tuned by 'impedance-lab tune tuned_comparison/hybrid'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 28 of a tune of zoo/hybrid: objective 0.727023; controller.Kp = 8766.26, controller.Kd = 271.573, controller.KI = 246.955, controller.Kv = 385.61.
extends: ../../zoo/hybrid.yaml
name: tuned_hybrid
controller: {kind: hybrid, Kp: 8766.255568618406, Kd: 271.57280827871216, KF: 0.0,
  KI: 246.9545115735142, Kv: 385.609747166854}
