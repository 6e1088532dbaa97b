# Hybrid position/force with explicit PI force control (Raibert & Craig 1981): position
# K_P = 900, K_D = 60 in I - S; in S, L s^3 + L K_v s^2 + K0 s + K_I K0 with K_v = 40, K_I = 5
# has its dominant pole at -10 rad/s (and -15 +- 9.6j).
extends: _base.yaml
name: zoo_hybrid
controller: {kind: hybrid, Kp: 900.0, Kd: 60.0, KF: 0.0, KI: 5.0, Kv: 40.0}
