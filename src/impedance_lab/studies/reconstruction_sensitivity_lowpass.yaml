# A filtered force sensor (first-order low-pass, exact for a held input), both controllers, at
# T_s = 1 and 2 ms: cutoff 10 .. 200 Hz (below the 250 Hz Nyquist frequency of 2 ms), exact
# readings otherwise. The table: `python -m impedance_lab.studies.reconstruction`.
description: Low-pass force sensor (cutoff 10 .. 200 Hz) vs the IAC/DAC force-SSE ratio at 1 and 2 ms
configs: [paper/dac_1ms, paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
  environment.sensor_faults:
  - [{kind: lowpass, cutoff: 10.0}]
  - [{kind: lowpass, cutoff: 14.0}]
  - [{kind: lowpass, cutoff: 20.0}]
  - [{kind: lowpass, cutoff: 30.0}]
  - [{kind: lowpass, cutoff: 50.0}]
  - [{kind: lowpass, cutoff: 70.0}]
  - [{kind: lowpass, cutoff: 100.0}]
  - [{kind: lowpass, cutoff: 140.0}]
  - [{kind: lowpass, cutoff: 200.0}]
