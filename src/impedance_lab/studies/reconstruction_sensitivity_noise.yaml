# White Gaussian noise on the force reading, both controllers, at T_s = 1 and 2 ms:
# sigma = 0.01 x sqrt(2)^k N, k = 0..13 (0.01 .. 0.905 N), and 1 N; 8 seeds per cell (repeats
# offset environment.sensor.seed: 0..7). The sqrt(2) spacing pairs sigma at 1 ms with
# sigma / sqrt(2) at 2 ms: a sensor of fixed noise density sampled at the two rates.
# The table with its confidence intervals: `python -m impedance_lab.studies.reconstruction`.
description: Force-sensor noise sigma 0.01 .. 1 N (8 seeds) vs the IAC/DAC force-SSE ratio at 1 and 2 ms
configs: [paper/dac_1ms, paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
  environment.sensor.noise_std: [0.01, 0.01414, 0.02, 0.02828, 0.04, 0.05657, 0.08, 0.1131, 0.16, 0.2263, 0.32, 0.4525, 0.64, 0.9051, 1.0]
repeats: 8
