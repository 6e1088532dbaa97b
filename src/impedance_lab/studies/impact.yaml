# Approach and impact: the paper's arm starts 20 mm from the wall and is commanded a constant
# force from t = 0; in free space the force loop's target (eq. 4) moves at f_d / B_d, so
# f_d = 2.5, 5, 10, 20 N approach at 0.05, 0.1, 0.2, 0.4 m/s (B_d = 50 N s/m). Wall stiffness
# (eq. 24) x 0.5 ... 4, per controller: peak impact force, bounces (contact losses after the
# first touch) and settling time. `description` labels the approach speed.
description: Peak impact force, bounces and settling vs approach speed and wall stiffness
configs: [contact/approach_dac, contact/approach_iac, contact/approach_baseline]
set: [task.duration=2.0, task.position.duration=3.0]
zip:
  description: [0.05 m/s, 0.10 m/s, 0.20 m/s, 0.40 m/s]
  task.force: [{kind: constant, value: 2.5}, {kind: constant, value: 5.0}, {kind: constant, value: 10.0}, {kind: constant, value: 20.0}]
grid:
  environment.stiffness.scale: [0.5, 1, 2, 4]
