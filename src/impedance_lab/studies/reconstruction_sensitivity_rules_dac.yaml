# The DAC's adaptation rule (eqs. 11-14, controllers/rules.py), at T_s = 1 and 2 ms (zip row 0
# is ours: forward). Paired with the IAC's cell of the same rule
# (`reconstruction_sensitivity_rules_iac`). `python -m impedance_lab.studies.reconstruction`.
description: DAC adaptation rule (forward, backward, trapezoid) at 1 and 2 ms
configs: [paper/dac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
zip:
  controller.adaptation_rule: [forward, backward, trapezoid]
