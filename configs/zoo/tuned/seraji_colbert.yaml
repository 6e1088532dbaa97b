# Seraji-Colbert, tuned by 'impedance-lab tune tuned_comparison/seraji_colbert'
# (seed 0; see the docs' tuning page). From its best.yaml: Best trial 134 of a tune of zoo/seraji_colbert: objective 0.562461; controller.K[0] = 2121.09, controller.K[1] = 99415.1, controller.D = 2845.62, controller.ki = 0.110324.
extends: ../../zoo/seraji_colbert.yaml
name: tuned_seraji_colbert
controller:
  kind: seraji_colbert
  K: [2121.092672284889, 99415.09834952562]
  D: [2845.622930733064, 2845.622930733064]
  kp: 0.0
  ki: 0.11032363035844137
