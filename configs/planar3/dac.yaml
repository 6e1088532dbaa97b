# The DAC has no model: its sigma-gain K1 acts like damping on the task-space inertia, whose
# smallest eigenvalue here is only ~0.024 kg (link 3 is light), so K1*T_s must stay below it.
# At the paper's T_s = 1 ms every gain set that holds the orientation diverges; at 0.2 ms the
# paper-like gains work. (The IAC and the baseline use a model and run at 1 ms.)
extends: _base.yaml
name: planar3_dac
controller:
  kind: dac
  K1: [3500.0, 3500.0, 6.0]
  Lambda: 30.0
simulation:
  dt: 0.0002
