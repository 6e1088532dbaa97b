# admittance, tuned by 'impedance-lab tune tuned_comparison/admittance'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 148 of a tune of zoo/admittance: objective 0.204226; controller.M = 8.58139, controller.D = 6.44801, controller.inner_bandwidth = 293.704.
extends: ../../zoo/admittance.yaml
name: tuned_admittance
controller:
  kind: admittance
  M: [8.581392827057424, 8.581392827057424]
  D: [6.448008930831153, 6.448008930831153]
  K: [0.0, 250.0]
  inner_bandwidth: 293.704304882546
  ik_gain: 50.0
