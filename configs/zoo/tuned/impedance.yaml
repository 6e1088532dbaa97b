# impedance, tuned by 'impedance-lab tune tuned_comparison/impedance'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 128 of a tune of zoo/impedance: objective 14.8273; controller.K[0] = 1444.69, controller.K[1] = 96006.7, controller.D[0] = 188.795, controller.D[1] = 1416.1.
extends: ../../zoo/impedance.yaml
name: tuned_impedance
controller:
  kind: impedance
  K: [1444.6913814822387, 96006.74845429548]
  D: [188.79461166853451, 1416.101752661208]
  coriolis: true
  force_feedforward: true
