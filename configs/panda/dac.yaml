# DAC with the Moore-Penrose null-space projector (the DAC has no model for J⁺ᴹ). At T_s = 1 ms
# it diverges within 10 ms: it has no model, and the wrist's inertia about its own axis is
# only ~0.005 kg m², so (like planar3/dac) it needs T_s = 0.2 ms.
extends: _base.yaml
name: panda_table_dac
controller:
  kind: dac
  K1: [3500.0, 3500.0, 3500.0, 20.0, 20.0, 20.0]
  Lambda: 30.0
simulation:
  dt: 0.0002
