# Readings of lambda2's unit the paper leaves open (it prints 0.15 without one), each with the
# three rules of the integral of the force error (eq. 20), at T_s = 1 and 2 ms: SI (0.15), lengths
# in mm (1.5e-4), forces in kgf (0.15/9.80665), and the integral as a sum of samples without T_s
# (integral_scale 1/T_s: 1000 at 1 ms, 500 at 2 ms; the study pairs each rate with its own).
# Zip row 0 is ours. `python -m impedance_lab.studies.reconstruction`.
description: Readings of lambda2's unit, with each integral rule, at 1 and 2 ms
configs: [paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
  controller.integral_rule: [forward, backward, trapezoid]
zip:
  controller.lambda2: [0.15, 0.00015, 0.0152957, 0.15, 0.15]
  controller.integral_scale: [1.0, 1.0, 1.0, 1000.0, 500.0]
