
# Does any choice we had to make bring back the paper's IAC force advantage (IAC/DAC SSE(f_e)
# 0.81 at 1 ms and 0.82 at 2 ms in Table 1)? DAC and IAC alike, at T_s = 1 and 2 ms, one task
# choice at a time (zip row 0 is ours: F = 50 N, T = 3 s, q0 = (-pi/2, pi/2)): the force
# magnitude F = 12.5 .. 200 N, the duration T = 1.5 .. 6 s, the other elbow branch.
# Row 0 is also the default cell that the other reconstruction_sensitivity_* studies are
# paired with. The conclusion table and the figure: `python -m impedance_lab.studies.reconstruction`.
description: Task reconstruction choices (F, T, elbow branch) vs the IAC/DAC force-SSE ratio at 1 and 2 ms
configs: [paper/dac_1ms, paper/iac_1ms]
grid:
  simulation.dt: [0.001, 0.002]
zip:
  task.force.magnitude: [50.0, 12.5, 25.0, 100.0, 200.0, 50.0, 50.0, 50.0, 50.0, 50.0]
  task.duration: [3.0, 3.0, 3.0, 3.0, 3.0, 1.5, 2.0, 4.0, 6.0, 3.0]
  initial_state.q:
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [-1.5707963267948966, 1.5707963267948966]
  - [0.0, -1.5707963267948966]
