# The IAC's discretization rules, one at a time, at T_s = 1 and 2 ms (zip row 0 is ours:
# forward for both; every other row changes one key). integral_rule is the sum giving the
# integral of the force error in eq. 20, adaptation_rule the one giving p-hat in eq. 23
# (controllers/rules.py): forward sums the samples before k, backward includes sample k,
# trapezoid averages neighbours. adaptation_rule is paired with the DAC's cell of the same rule
# (`reconstruction_sensitivity_rules_dac`): the rule applied to both laws.
# `python -m impedance_lab.studies.reconstruction`.
description: IAC discretization rules (integral of the force error, adaptation) at 1 and 2 ms
configs: [paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
zip:
  controller.integral_rule: [forward, backward, trapezoid, forward, forward]
  controller.adaptation_rule: [forward, forward, forward, backward, trapezoid]
