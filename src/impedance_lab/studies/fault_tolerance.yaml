# Does "the IAC is more robust" still hold with a real force sensor? A sensor delay of 0-5
# samples x white noise of 0-2 N per axis x controller, the paper's task at T_s = 1 ms,
# two noise seeds per cell: stability (status) and SSE(f_e). `description` labels the delay.
description: Stability and force error vs sensor delay and noise
configs: [paper/dac_1ms, paper/iac_1ms, paper/baseline_1ms]
zip:
  description: [delay 0, delay 1, delay 2, delay 3, delay 4, delay 5]
  environment.sensor_faults:
  - []
  - [{kind: delay, samples: 1}]
  - [{kind: delay, samples: 2}]
  - [{kind: delay, samples: 3}]
  - [{kind: delay, samples: 4}]
  - [{kind: delay, samples: 5}]
grid:
  environment.sensor.noise_std: [0.0, 0.5, 1.0, 2.0]
repeats: 2
