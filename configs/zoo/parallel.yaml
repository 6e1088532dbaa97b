# Parallel force/position control (Chiaverini & Sciavicco 1993): position K_P = 900, K_D = 60;
# force integral K_I = w_n / K0 = 1e-3 m/(N s), K_F = 0 (poles of s^3 + 60 s^2 + 900 s + 9000).
extends: _base.yaml
name: zoo_parallel
controller: {kind: parallel, Kp: 900.0, Kd: 60.0, KF: 0.0, KI: 0.001}
