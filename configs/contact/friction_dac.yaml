# The paper's task on a wall with Coulomb friction mu = 0.3 (dac, T_s = 1 ms); the controllers
# are not told (the measured force includes the friction).
extends: ../paper/_dac.yaml
name: friction_dac
environment:
  friction: {mu: 0.3, slip_speed: 0.001}
simulation: {dt: 0.001}
