# Does any choice we had to make bring back the paper's IAC force advantage (IAC SSE(f_e)
# ~19 % below DAC's in Table 1)? One factor at a time, DAC and IAC alike, T_s = 1 ms:
# force magnitude, trajectory duration, elbow branch, sensor noise with seed repeats.
# Variants (zip columns, in order): default; F = 25 N; F = 75 N; F = 100 N; T = 2 s; T = 4 s; other elbow; noise 0.1 N, seed 1; noise 0.1 N, seed 2; noise 0.1 N, seed 3; noise 0.2 N, seed 1; noise 0.2 N, seed 2; noise 0.2 N, seed 3; noise 0.5 N, seed 1; noise 0.5 N, seed 2; noise 0.5 N, seed 3; noise 1.0 N, seed 1; noise 1.0 N, seed 2; noise 1.0 N, seed 3
description: Reconstruction choices vs the IAC/DAC force-SSE ratio
configs: [paper/dac_1ms, paper/iac_1ms]
zip:
  task.force.magnitude: [50.0, 25.0, 75.0, 100.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0, 50.0]
  task.duration: [3.0, 3.0, 3.0, 3.0, 2.0, 4.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0, 3.0]
  initial_state.q:
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [0.0, -1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  environment.sensor.noise_std: [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.1, 0.1, 0.1, 0.2, 0.2, 0.2, 0.5, 0.5, 0.5, 1.0, 1.0, 1.0]
  environment.sensor.seed: [0, 0, 0, 0, 0, 0, 0, 1, 2, 3, 1, 2, 3, 1, 2, 3, 1, 2, 3]
