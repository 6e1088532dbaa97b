# The IAC's lambda2 finely between 2.5 and 6 m/(N s^2) (= 1/kg), at T_s = 1 and 2 ms: where the coarse
# log sweep of `reconstruction_sensitivity_iac` (2.667, 4.743, ...) finds the IAC/DAC force
# ratio falling towards Table 1's, and where the 2 ms loop stops being well damped.
# Paired with the DAC's default cells of `reconstruction_sensitivity`
# (`python -m impedance_lab.studies.reconstruction`).
description: IAC lambda2 from 2.5 to 6 m/(N s^2) in fine steps, at 1 and 2 ms
configs: [paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
  controller.lambda2: [2.5, 2.75, 3.0, 3.25, 3.5, 3.75, 4.0, 4.25, 4.5, 5.0, 5.5, 6.0]
